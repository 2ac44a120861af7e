"""clik: each scheme on small cases with known behaviour, the slides' comparison, and clear errors."""

import subprocess
import sys

import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st
from strategies import configurations

from robmod import clik, ik, objectives, robots
from robmod import orientation as ori
from robmod import trajectory as traj
from robmod.errors import ConvergenceWarning, DivergenceError, KinematicSingularityWarning, SingularityError

PI = np.pi
THREE = robots.load("three_link_planar")
Q0 = np.array([PI, -PI / 2, -PI / 2])


def slide_reference(position_only=False):
    """The comparison's p_d(t) = [0.25(1 − cos πt), 0.25(2 + sin πt)], φ_d(t) = sin(πt/24)."""
    x = lambda t: np.stack([0.25 * (1 - np.cos(PI * t)), 0.25 * (2 + np.sin(PI * t)), np.sin(PI * t / 24)], -1)  # noqa: E731
    xd = lambda t: np.stack([0.25 * PI * np.sin(PI * t), 0.25 * PI * np.cos(PI * t),  # noqa: E731
                             PI / 24 * np.cos(PI * t / 24)], -1)
    xdd = lambda t: np.stack([0.25 * PI**2 * np.cos(PI * t), -0.25 * PI**2 * np.sin(PI * t),  # noqa: E731
                              -(PI / 24) ** 2 * np.sin(PI * t / 24)], -1)
    if position_only:
        return traj.Reference(x=lambda t: x(t)[..., :2], xdot=lambda t: xd(t)[..., :2], xddot=lambda t: xdd(t)[..., :2])
    return traj.Reference(x=x, xdot=xd, xddot=xdd)


def test_the_initial_configuration_is_on_the_path():
    T = THREE.fkine(Q0)
    assert np.allclose(T[:2, 3], [0.0, 0.5]) and np.isclose(np.arctan2(T[1, 0], T[0, 0]), 0.0)
    assert np.allclose(slide_reference().x(0.0), [0.0, 0.5, 0.0])


def test_closed_loop_is_orders_of_magnitude_better_than_open_loop():
    K = np.diag([500, 500, 100])
    closed = clik.simulate(THREE, slide_reference(), Q0, "inverse", "planar_pose", K, T=4.0, dt=1e-3)
    opened = clik.simulate(THREE, slide_reference(), Q0, "open_loop", "planar_pose", K, T=4.0, dt=1e-3)
    assert closed.t.shape == (4001,) and np.isclose(closed.t[-1], 4.0)
    assert closed.position_error.max() < 1e-4 and opened.position_error.max() > 1e-3
    assert opened.position_error.max() > 100 * closed.position_error.max()
    assert opened.position_error[-1] > opened.position_error[1000]  # the open loop drifts


def test_fast_and_generic_kinematics_give_the_same_run():
    a = clik.simulate(THREE, slide_reference(), Q0, "inverse", "planar_pose", np.diag([500, 500, 100]), T=0.5)
    b = clik.simulate(THREE, slide_reference(), Q0, "inverse", "planar_pose", np.diag([500, 500, 100]), T=0.5,
                      fast=False)
    assert np.allclose(a.q, b.q, atol=1e-12) and np.allclose(a.e, b.e, atol=1e-12)


@pytest.mark.parametrize("k", [5.0, 20.0])
def test_inverse_scheme_error_decays_like_exp_minus_K_t(k):
    """With ẋ_d = 0, ė = −K e: after Euler steps e_k = (1 − k Δt)^k e_0 (to first order in e)."""
    x0 = THREE.fkine(Q0)
    target = [x0[0, 3] + 1e-4, x0[1, 3] - 1e-4, 2e-4]
    res = clik.simulate(THREE, traj.constant(target), Q0, "inverse", "planar_pose", k, T=0.5, dt=1e-3)
    expected = (1 - k * 1e-3) ** np.arange(501)
    assert np.allclose(res.e / res.e[0], expected[:, None], atol=1e-3)


def test_transpose_decreases_the_lyapunov_function():
    K = np.diag([50.0, 50.0])
    res = clik.simulate(THREE, traj.constant([0.4, 0.6]), Q0, "transpose", "planar_position", K, T=2.0, dt=1e-3)
    V = 0.5 * np.einsum("ki,ij,kj->k", res.e, K, res.e)
    assert np.all(np.diff(V) <= 1e-15) and V[-1] < 1e-3 * V[0]


def test_null_space_motion_leaves_the_task_unchanged_and_raises_w():
    w = objectives.sines_squared(THREE)
    q0 = np.array([0.3, 0.4, -0.5])
    p = THREE.fkine(q0)[:2, 3]
    res = clik.simulate(THREE, traj.constant(p), q0, "pseudo_inverse", "planar_position", 500, T=1.0,
                        secondary=w, k0=50.0)
    assert res.position_error.max() < 1e-5  # Euler steps leave N(J) at second order only
    assert np.all(np.diff(res.w) >= -1e-12) and res.w[-1] > res.w[0] + 1e-3


def test_redundancy_raises_the_slides_manipulability_and_respects_joint_limits():
    ref, K = slide_reference(position_only=True), np.diag([500, 500])
    free = clik.simulate(THREE, ref, Q0, "pseudo_inverse", "planar_position", K)
    with_w = clik.simulate(THREE, ref, Q0, "pseudo_inverse", "planar_position", K,
                           secondary=objectives.sines_squared(THREE), k0=50)
    w = objectives.sines_squared(THREE).value
    assert w(with_w.q).min() > w(free.q).min() + 0.03 and w(with_w.q[-1]) > w(free.q[-1]) + 0.05
    limits = clik.simulate(THREE, ref, Q0, "pseudo_inverse", "planar_position", K,
                           secondary=objectives.joint_limits(THREE), k0=250)
    lim = THREE.qlim
    assert np.all(limits.q >= lim[:, 0] - 1e-3) and np.all(limits.q <= lim[:, 1] + 1e-3)
    assert not np.all((free.q >= lim[:, 0]) & (free.q <= lim[:, 1]))  # without the constraint they are violated
    assert limits.position_error.max() < 1e-3


@pytest.mark.parametrize("error", ["euler_zyz", "angle_axis", "quaternion"])
def test_orientation_errors_converge_on_the_six_dof_arm(error):
    arm = robots.load("anthropomorphic_spherical_wrist")
    q0 = np.array([0.2, 0.5, -0.3, 0.4, 0.8, 0.1])
    from robmod import differential as dk

    T0 = arm.fkine(q0)
    phi0 = dk.euler_angles(T0[:3, :3])
    target = np.r_[T0[:3, 3] + [0.02, -0.01, 0.03], phi0 + [0.05, -0.04, 0.06]]
    res = clik.simulate(arm, traj.constant(target), q0, "inverse", "pose", np.diag([50.0] * 6), T=0.5,
                        orientation_error=error)
    assert res.position_error[-1] < 1e-4 * res.position_error[0]
    assert res.orientation_error_norm[-1] < 1e-4 * res.orientation_error_norm[0]
    assert np.allclose(arm.fkine(res.q[-1])[:3, 3], target[:3], atol=1e-6)


def test_second_order_tracks_the_slide_path():
    res = clik.simulate(THREE, slide_reference(), Q0, "second_order", "planar_pose", K=np.diag([2500.0] * 3),
                        KD=np.diag([100.0] * 3))
    assert res.position_error.max() < 1e-3 and res.position_error[-1] < 1e-4


def test_inverse_refuses_a_singularity_warns_near_one_and_dls_passes_through():
    arm = robots.load("two_link_planar")
    q0 = np.array([0.3, 0.0])  # stretched: det J = a1 a2 s2 = 0
    p0 = arm.fkine(q0)[:2, 3]
    ref = traj.segment(p0, [1.0, 1.0], traj.sinusoidal(1.0, 1.0))
    message = r"J_A⁻¹ does not exist at t = 0\.0000 s, q = \[0\.3, 0\.0\] \(elbow singularity\)"
    with pytest.raises(SingularityError, match=message):
        clik.simulate(arm, ref, q0, "inverse", "planar_position", 50, T=1.0)
    with pytest.warns(KinematicSingularityWarning, match="close to a singularity"), \
            pytest.raises(DivergenceError, match="ϑ1 would move by") as stopped:
        clik.simulate(arm, ref, [0.3, 1e-9], "inverse", "planar_position", 50, T=0.01)
    assert stopped.value.result.q.shape == (1, 2)  # what it computed, up to the last good step
    res = clik.simulate(arm, ref, q0, "dls", "planar_position", 50, T=1.0, damping=0.05)
    assert np.all(np.isfinite(res.q)) and res.position_error[-1] < 1e-2


def test_transpose_is_stuck_at_the_shoulder_singularity_for_a_path_normal_to_the_arm_plane():
    arm = robots.load("anthropomorphic")
    q0 = np.array([0.0, PI / 4, PI / 2])  # a2 c2 + a3 c23 = 0: the wrist on the z0 axis
    p0 = arm.fkine(q0)[:3, 3]
    normal = traj.segment(p0, p0 + [0.0, 0.1, 0.0], traj.sinusoidal(1.0, 1.0))  # ν_x = 0 for ϑ1 = 0
    stuck = clik.simulate(arm, normal, q0, "transpose", "position", 500, T=1.0)
    assert np.allclose(stuck.q, q0) and stuck.position_error[-1] > 0.099
    oblique = traj.segment(p0, p0 + [0.05, 0.1, 0.0], traj.sinusoidal(1.0, 1.0))
    moving = clik.simulate(arm, oblique, q0, "transpose", "position", 500, T=1.0)
    assert moving.position_error[-1] < 0.5 * stuck.position_error[-1] and not np.allclose(moving.q, q0)


def test_summary_row():
    res = clik.simulate(THREE, slide_reference(), Q0, "inverse", "planar_pose", np.diag([500, 500, 100]), T=0.1)
    row = res.summary()
    assert set(row) == {"scheme", "task", "max |e_P|", "max |e_O|", "final |e_P|", "final q"}
    assert row["final q"].shape == (3,)


@pytest.mark.parametrize("kwargs, message", [
    (dict(scheme="invers"), "scheme must be one of 'open_loop', 'inverse', 'pseudo_inverse'.*got 'invers'"),
    (dict(K=np.eye(2)), r"K must be a scalar, a vector of 3 gains or an 3 × 3 matrix; got shape \(2, 2\)"),
    (dict(K=-np.eye(3)), "K must be symmetric positive definite.*diverge"),
    (dict(q0=[0.0, 0.1]), r"q0 must have 3 joint values"),
    (dict(scheme="pseudo_inverse", task="planar_position"),
     "the reference gives 3 components; task 'planar_position' needs 2"),
    (dict(task="xyz"), "task must be one of"),
    (dict(scheme="inverse", task="planar_position", ref=slide_reference(True)), "needs a square J_A"),
    (dict(secondary=objectives.sines_squared(THREE), k0=50), "secondary objective needs scheme='pseudo_inverse'"),
    (dict(dt=0.0), "dt must be a positive, finite number"),
    (dict(T=np.inf), "T must be a positive, finite number"),
    (dict(K=np.nan), "K must be finite"),
    (dict(K=3000.0), r"Euler step is unstable for this gain.*λ_max\(K\) Δt < 2"),
    (dict(dt=0.03), r"T must be a whole number of steps dt: T/dt = 3.33333; choose dt = T/3"),
])
def test_bad_input_gets_a_clear_error(kwargs, message):
    args = dict(arm=THREE, ref=slide_reference(), q0=Q0, scheme="inverse", task="planar_pose", K=100.0, T=0.1)
    args.update(kwargs)
    with pytest.raises(ValueError, match=message):
        clik.simulate(**args)


def test_a_diverging_run_is_stopped_with_the_reason():
    arm = robots.load("scara")
    q0 = np.array([0.3, 0.5, 0.5, 0.0])
    target = np.r_[arm.fkine(q0)[:3, 3] + [0.05, 0.05, 0.1], 0.3]
    with np.errstate(all="ignore"), pytest.raises(ValueError, match="the CLIK diverged at t = .*too high for Δt"):
        clik.simulate(arm, traj.constant(target), q0, "transpose", "position_yaw", 5e4, T=1.0, dt=1e-2)


def test_second_order_on_a_moving_pose_uses_the_derivative_of_T_A():
    """J̇_A q̇ must include d/dt T_A⁻¹(φ_e): the orientation error stays small on a moving 6-D reference."""
    arm = robots.load("anthropomorphic_spherical_wrist")
    from robmod import differential as dk

    q0 = np.array([0.2, 0.5, -0.3, 0.4, 0.8, 0.1])
    x0 = np.r_[arm.fkine(q0)[:3, 3], dk.euler_angles(arm.fkine(q0)[:3, :3])]
    dx = np.array([0.05, -0.03, 0.04, 0.3, -0.2, 0.4])
    ref = traj.segment(x0, x0 + dx, traj.quintic(1.0, 1.0))
    res = clik.simulate(arm, ref, q0, "second_order", "pose", K=np.diag([100.0] * 6), KD=np.diag([20.0] * 6), T=1.0)
    assert res.orientation_error_norm.max() < 1e-3 and res.position_error.max() < 1e-3


def test_a_representation_singularity_is_named_as_such():
    arm = robots.load("puma560")
    q0 = np.array([0.0, -0.5, 0.0, 0.0, 0.5, 0.0])  # a_e vertical: ZYZ ϑ = 0, the arm itself is regular
    from robmod import differential as dk

    assert dk.singularities(arm, q0) == []
    T0 = arm.fkine(q0)
    target = np.r_[T0[:3, 3], 0.1, 0.2, 0.3]
    with pytest.raises(SingularityError, match="representation singularity at t = 0.0000 s.*'quaternion'"):
        clik.simulate(arm, traj.constant(target), q0, "inverse", "pose", 10.0, T=0.01)
    res = clik.simulate(arm, traj.constant(target), q0, "inverse", "pose", 10.0, T=0.01, orientation_error="quaternion")
    assert np.all(np.isfinite(res.q))


# --- issue 11: no silent wrong answers from the CLIK ----------------------------------------------------------

def test_angle_axis_past_half_a_turn_reports_the_true_angle_and_warns():
    """Item 1: the angle/axis CLIK ended 180° off and reported zero error (e_O = r sin ϑ vanishes at ϑ = π)."""
    arm = robots.load("anthropomorphic_spherical_wrist")
    q0 = np.array([.3, -.5, .4, .2, .6, .1])
    T0 = arm.fkine(q0)
    Rd = T0[:3, :3] @ ori.angle_axis_to_rot(2.0, np.array([1., 1, 0]) / np.sqrt(2))
    ref = traj.constant(np.r_[T0[:3, 3], ori.rot_to_euler_zyz(Rd)])
    with pytest.warns(ConvergenceWarning, match="exceeds π/2.*'quaternion'"), \
            pytest.raises(SingularityError, match=r"L⁻¹ of the angle/axis error does not exist.*ϑ = 3\.14.*'quaternion'"
                          ) as stopped:
        clik.simulate(arm, ref, q0, task="pose", K=50, T=3.0, orientation_error="angle_axis")
    res = stopped.value.result  # the run up to there: its error is the true angle, about π, not r sin ϑ ≈ 0
    R_end = arm.fkine(res.q[-1])[:3, :3]
    true_angle = ori.rot_to_angle_axis(R_end @ Rd.T)[0]
    assert np.isclose(res.orientation_error_norm[-1], true_angle, atol=1e-9) and true_angle > 3.14
    assert np.isclose(res.orientation_error_norm[0], 2.0) and np.linalg.norm(res.e[-1, 3:]) < 1e-6
    good = clik.simulate(arm, ref, q0, task="pose", K=50, T=3.0, orientation_error="quaternion")
    assert good.orientation_error_norm[-1] < 1e-6


def test_a_path_that_leaves_the_workspace_is_refused_before_the_run():
    """Item 2: the two-link arm ran on with joints spinning at 1.5e5 rad/s, ending at q ≈ [75, −151] rad."""
    arm = robots.load("two_link_planar")
    ref = traj.segment([1.5, 0], [2.5, 0], traj.sinusoidal(1.0, 2.0))
    with pytest.raises(ValueError, match=r"leaves the reach of two_link_planar at t = 1\.\d+ s.*2 m"):
        clik.simulate(arm, ref, ik.two_link_planar(arm, [1.5, 0]).q[0], task="planar_position", K=50, T=2.0)


def test_an_unstable_transpose_gain_warns_and_a_blown_up_run_stops_with_its_result():
    """Item 3: K = 2010 on the two-link arm returned |e_P| = 3.3 m and |q̇| = 5.4e3 rad/s without a word."""
    arm = robots.load("two_link_planar")
    ref = traj.segment([1.2, 0.3], [0.8, 0.9], traj.sinusoidal(1.0, 1.0))
    q0 = ik.two_link_planar(arm, [1.2, 0.3]).q[0]
    with pytest.warns(ConvergenceWarning, match=r"transpose scheme is unstable.*Δt λ_max\(J Jᵀ K\)"), \
            pytest.raises(DivergenceError, match="diverged") as stopped:
        clik.simulate(arm, ref, q0, "transpose", "planar_position", 2010, T=1.0)
    partial = stopped.value.result
    assert 0 < len(partial.t) < 1001 and np.all(np.isfinite(partial.q))
    assert np.abs(partial.qdot).max() * 1e-3 <= clik.MAX_STEP  # up to the last good step


def test_the_time_grid_ends_at_T():
    """Item 8: Δt = 0.6 gave t = [0, 0.6, 1.2] for T = 1."""
    with pytest.raises(ValueError, match="whole number of steps"):
        clik.simulate(THREE, slide_reference(), Q0, "inverse", "planar_pose", 10.0, T=1.0, dt=0.6)
    res = clik.simulate(THREE, slide_reference(), Q0, "inverse", "planar_pose", 10.0, T=0.3, dt=0.1)
    assert res.t[-1] == 0.3 and len(res.t) == 4


def test_a_nan_in_the_reference_is_named_as_such():
    """Was reported as 'CLIK diverged … lower K or Δt'."""
    bad = traj.Reference(x=lambda t: np.where(np.asarray(t)[..., None] > 0.05, np.nan, 0.5) * np.ones(3),
                         xdot=lambda t: np.zeros(np.shape(t) + (3,)))
    with pytest.raises(ValueError, match=r"finite.*at t = 0\.05"):
        clik.simulate(THREE, bad, Q0, "inverse", "planar_pose", 10.0, T=0.1)


@pytest.mark.parametrize("kwargs, error, message", [
    (dict(T=float("inf")), ValueError, "T must be a positive, finite number"),
    (dict(K=float("nan")), ValueError, "K must be finite"),
    (dict(K="500"), TypeError, "K must be"),
    (dict(K=[[500, 0], [0]]), ValueError, "K must be"),
    (dict(K=np.eye(3) * (1 + 1j)), ValueError, "K must be real"),
    (dict(q0=[0.1, np.nan, 0.2]), ValueError, "q0 must be finite"),
    (dict(T=True), TypeError, "T must be a number"),
])
def test_bad_numbers_get_their_own_message(kwargs, error, message):
    args = dict(arm=THREE, ref=slide_reference(), q0=Q0, scheme="inverse", task="planar_pose", K=100.0, T=0.1)
    args.update(kwargs)
    with pytest.raises(error, match=message):
        clik.simulate(**args)


def test_without_sympy_the_fast_path_says_fast_false_avoids_it():
    code = ("import sys; sys.modules['sympy'] = None\n"
            "import numpy as np\nfrom robmod import robots, clik, trajectory as traj\n"
            "arm = robots.load('two_link_planar')\nref = traj.constant([1.0, 1.0])\n"
            "try:\n    clik.simulate(arm, ref, [0.2, 1.2], task='planar_position', K=10, T=0.01)\n"
            "except ImportError as e:\n    print('ImportError:', e)\n"
            "print(clik.simulate(arm, ref, [0.2, 1.2], task='planar_position', K=10, T=0.01, fast=False).q.shape)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert "fast=False" in out and "(11, 2)" in out


def test_the_public_orientation_errors_match_the_books_formulas():
    rng = np.random.default_rng(5)
    for R_e, R_d in zip(ori.random_rotations(20, seed=1), ori.random_rotations(20, seed=2), strict=True):
        e, L = clik.angle_axis_error(R_e, R_d)
        n_e, n_d = R_e.T, R_d.T  # columns n, s, a as rows
        assert np.allclose(e, 0.5 * sum(np.cross(a, b) for a, b in zip(n_e, n_d, strict=True)))
        assert np.allclose(L, -0.5 * sum(ori.skew(b) @ ori.skew(a) for a, b in zip(n_e, n_d, strict=True)))
        Q_e, Q_d = ori.rot_to_quat(R_e), ori.rot_to_quat(R_d)
        Q_e = Q_e if Q_e @ Q_d >= 0 else -Q_e
        expected = Q_e[0] * Q_d[1:] - Q_d[0] * Q_e[1:] - np.cross(Q_d[1:], Q_e[1:])
        assert np.allclose(clik.quaternion_error(R_e, R_d), expected, atol=1e-12)
    assert rng is not None
    half = ori.rotx(np.pi - 1e-9)  # near a half turn: the robust branch
    assert np.isclose(np.linalg.norm(clik.quaternion_error(np.eye(3), half)), 1.0)


def _six_dof_segment():
    """The 6-D path of chapter 05: a segment in [p; φ_ZYZ] that starts away from the initial pose."""
    from robmod import differential as dk

    arm = robots.load("anthropomorphic_spherical_wrist")
    q0 = np.array([0.2, 0.5, -0.3, 0.4, 0.8, 0.1])
    T0 = arm.fkine(q0)
    x0 = np.r_[T0[:3, 3], dk.euler_angles(T0[:3, :3])]
    ref = traj.segment(x0 + [0.02, -0.01, 0.03, 0.2, -0.2, 0.2], x0 + [0.1, 0.1, -0.1, 0.5, -0.4, 0.5],
                       traj.sinusoidal(1.0, 2.0))
    return arm, ref, q0


def test_decoupled_tracks_the_same_pose_as_the_full_six_dimensional_scheme():
    arm, ref, q0 = _six_dof_segment()
    dec = clik.decoupled(arm, ref, q0, K=500.0, T=2.0)
    full = clik.simulate(arm, ref, q0, "inverse", "pose", np.diag([500.0] * 3 + [100.0] * 3), T=2.0,
                         orientation_error="angle_axis")
    assert dec.scheme == "decoupled" and dec.q.shape == full.q.shape == (2001, 6)
    assert dec.orientation_error_norm.max() < 1e-12                     # the wrist's closed form: exact
    assert np.allclose(dec.q[:, :3][0], q0[:3]) and dec.position_error[-1] < 1e-6
    wrist_error = dec.position_error[:9]                                 # at first the wrist point's error alone:
    assert np.allclose(wrist_error[1:] / wrist_error[:-1], 1 - 500 * 1e-3, atol=2e-3)   # e_(k+1) = (1 − KΔt) e_k
    assert np.allclose(dec.q[200:], full.q[200:], atol=1e-5)           # the same joint path once both converged
    assert np.allclose(arm.fkine(dec.q[-1]), arm.fkine(full.q[-1]), atol=1e-6)


def test_decoupled_refuses_an_arm_without_a_spherical_wrist_and_a_bad_gain():
    _, ref, _ = _six_dof_segment()
    with pytest.raises(ValueError, match="spherical wrist"):
        clik.decoupled(THREE, ref, Q0, T=0.1)
    arm, ref, q0 = _six_dof_segment()
    with pytest.raises(ValueError, match="Euler step is unstable"):
        clik.decoupled(arm, ref, q0, K=3000.0, T=0.1)
    with pytest.raises(ValueError, match="q0 must be one configuration of 6 joints"):
        clik.decoupled(arm, ref, np.zeros((2, 6)), T=0.1)


def test_second_order_converges_on_a_six_dimensional_pose_from_an_offset_start():
    """ë + K_D ė + K_P e = 0 on the 6-D segment that starts away from the pose: critically damped convergence."""
    arm, ref, q0 = _six_dof_segment()
    res = clik.simulate(arm, ref, q0, "second_order", "pose", K=2500.0, KD=100.0, T=2.0)
    assert res.position_error[0] > 0.03 and res.orientation_error_norm[0] > 0.28
    assert res.position_error[200] < 1e-2 * res.position_error[0]
    assert res.orientation_error_norm[200] < 1e-2 * res.orientation_error_norm[0]
    assert res.position_error[-1] < 1e-5 and res.orientation_error_norm[-1] < 1e-4


# --- the generated loop (clik._fused_loop) is the step loop, faster --------------------------------------------

def _reachable_reference(arm, task, seed):
    """A short, reachable path of ``task`` near a random configuration q0 of ``arm``: (ref, q0)."""
    q0, q1 = arm.random_q(2, seed=seed)
    q1 = q0 + 0.1 * (q1 - q0)
    T0, T1 = arm.fkine(q0), arm.fkine(q1)
    if task == "pose":
        x0, x1 = (np.r_[T[:3, 3], ori.rot_to_euler_zyz(T[:3, :3])] for T in (T0, T1))
    elif task == "planar_pose":
        x0, x1 = (np.r_[T[:2, 3], np.arctan2(T[1, 0], T[0, 0])] for T in (T0, T1))
    else:
        rows = {"planar_position": 2, "position": 3}[task]
        x0, x1 = T0[:rows, 3], T1[:rows, 3]
    return traj.segment(x0, x1, traj.quintic(1.0, 0.3)), q0


CASES = [(name, task, scheme, error) for name, task in (("two_link_planar", "planar_position"),
                                                        ("three_link_planar", "planar_pose"),
                                                        ("anthropomorphic", "position"), ("cylindrical", "position"),
                                                        ("spherical", "position"), ("puma560", "pose"),
                                                        ("anthropomorphic_spherical_wrist", "pose"),
                                                        ("stanford", "pose"))
         for scheme in ("inverse", "open_loop") for error in (("quaternion",) if task == "pose" else (None,))]


@pytest.mark.parametrize("name, task, scheme, error", CASES, ids=["-".join(filter(None, c)) for c in CASES])
def test_the_generated_loop_runs_the_same_as_the_readable_numpy_path(name, task, scheme, error):
    arm = robots.load(name)
    ref, q0 = _reachable_reference(arm, task, seed=3)
    kw = dict(T=0.3, dt=1e-3) | ({"orientation_error": error} if error else {})
    fast = clik.simulate(arm, ref, q0, scheme, task, 20.0, **kw)
    plain = clik.simulate(arm, ref, q0, scheme, task, 20.0, fast=False, **kw)
    for field in ("q", "qdot", "x", "e"):
        assert np.allclose(getattr(fast, field), getattr(plain, field), rtol=0, atol=1e-9), field
    if task == "pose":
        assert np.allclose(fast.orientation_error_norm, plain.orientation_error_norm, atol=1e-9)


def test_near_a_singularity_the_generated_loop_leaves_the_run_to_the_step_loop_which_warns():
    arm = robots.load("two_link_planar")
    ref = traj.segment(arm.fkine([0.3, 1e-9])[:2, 3], [1.0, 1.0], traj.sinusoidal(1.0, 1.0))
    for fast in (True, False):
        with pytest.warns(KinematicSingularityWarning, match="close to a singularity"), \
                pytest.raises(DivergenceError, match="ϑ1 would move by"):
            clik.simulate(arm, ref, [0.3, 1e-9], "inverse", "planar_position", 50, T=0.01, fast=fast)


def test_a_run_leaves_the_garbage_collector_as_it_found_it():
    import gc
    ref = slide_reference()
    for enabled in (False, True):
        (gc.enable if enabled else gc.disable)()
        clik.simulate(THREE, ref, Q0, "inverse", "planar_pose", np.diag([500, 500, 100]), T=0.05)
        assert gc.isenabled() is enabled
    gc.enable()


# --- the generated loop's LU solve (clik._lu_lines, accepted by clik._accepted) -----------------------------------

TOL = clik.dk.NEAR_SINGULAR_TOL
ARMS_6 = {name: robots.load(name) for name in ("anthropomorphic_spherical_wrist", "puma560", "stanford")}
ARM6, Q6 = ARMS_6["anthropomorphic_spherical_wrist"], np.array([0.2, 0.5, -0.3, 0.4, 0.8, 0.1])


def lu_solver(codes, order):
    """The LU code the generated loop inlines, as f(A, b) → (x, Σ l², accepted): entries of ``codes`` that are
    numbers stay constants of the code (as J's structural 0 and 1 do), the others are read from A."""
    def entry(i, j):
        try:
            return repr(float(codes[i][j]))
        except ValueError:
            return f"A[{i}][{j}]"
    n = len(codes)
    lines = clik._lu_lines([[entry(i, j) for j in range(n)] for i in range(n)], [f"b[{i}]" for i in range(n)], order)
    source = "\n".join(["def solve(A, b, tol2):", *("    " + line for line in lines),
                        f"    return [{', '.join(f'qd{i}' for i in range(n))}], L2, {clik._accepted(n)}"])
    namespace = {}
    exec(compile(source, "<lu>", "exec"), namespace)
    return lambda A, b: namespace["solve"](np.asarray(A).tolist(), np.asarray(b).tolist(), TOL**2)


def check_lu(A, b, order, codes=None):
    """An accepted LU solve is as accurate as numpy's and A is not near-singular; (accepted, Σ l²). ``codes``: J's
    code, whose constants the LU code keeps (default: every entry read from A)."""
    ratio = clik._ratio(A.tolist())
    try:
        x, L2, accepted = lu_solver([["A"] * len(A)] * len(A) if codes is None else codes, order)(A, b)
    except ZeroDivisionError:  # an exactly zero pivot: the loop hands the step to numpy, which says singular
        return False, np.inf
    if accepted:
        assert ratio >= TOL
        x_np = np.linalg.solve(A, b)
        assert np.linalg.norm(x - x_np) <= 1e-14 * np.linalg.cond(A) * np.linalg.norm(x_np)
    return accepted, L2


matrices = st.integers(1, 6).flatmap(lambda n: st.tuples(
    st.lists(st.lists(st.floats(-10, 10), min_size=n, max_size=n), min_size=n, max_size=n).map(np.array),
    st.lists(st.floats(-10, 10), min_size=n, max_size=n).map(np.array)))


@given(matrices)
@example((1.2e-205 * np.array([[0.0, 1.0], [1.0, 0.0]]), np.zeros(2)))  # det² and ‖A‖_F² both underflow to 0
def test_the_generated_lu_with_partial_pivoting_matches_numpy(Ab):
    A, b = Ab
    accepted, L2 = check_lu(A, b, clik._pivot_order(A))
    assert not np.isfinite(L2) or L2 <= len(A) * (len(A) - 1) / 2  # partial pivoting: every |l| ≤ 1 (1 / 5e-324 = inf)
    if clik._ratio(A.tolist()) < TOL:
        assert not accepted


@pytest.mark.parametrize("n", [3, 6])
def test_solve_refuses_a_matrix_so_small_that_its_determinant_underflows(n):
    x, ratio = clik._solve((1e-110 * np.eye(n)).tolist(), [1.0] * n)
    assert ratio < TOL


@given(st.integers(2, 6), st.integers(0, 2**32 - 1), st.floats(-12, 0), st.floats(-1, 1))
def test_the_generated_lu_refuses_a_near_singular_matrix_and_solves_the_others(n, seed, log_s, log_scale):
    rng = np.random.default_rng(seed)
    U, V = (np.linalg.qr(rng.normal(size=(n, n)))[0] for _ in range(2))
    s = 10.0**log_scale * np.r_[np.logspace(0, -1, n - 1), 10.0**log_s]
    A, b = U @ np.diag(s) @ V.T, rng.normal(size=n)
    accepted, _ = check_lu(A, b, clik._pivot_order(A))
    if clik._ratio(A.tolist()) < TOL:
        assert not accepted
    if log_s > -3 and abs(log_scale) < 0.5:  # the bound is not vacuous: a well-conditioned matrix passes
        assert accepted


@pytest.mark.parametrize("name", ["anthropomorphic_spherical_wrist", "puma560", "stanford"])
@given(data=st.data())
def test_the_generated_lu_on_the_arms_jacobian_is_accurate_in_any_pivot_order_it_accepts(name, data):
    arm = ARMS_6[name]
    kin = arm.compiled()
    q, q_other = (data.draw(configurations(arm)) for _ in range(2))
    J = np.array(kin.flat(*q.tolist())[1])
    b = data.draw(st.lists(st.floats(-10, 10), min_size=6, max_size=6).map(np.array))
    accepted, _ = check_lu(J, b, clik._pivot_order(J), kin.J_code)
    assert accepted or clik._ratio(J.tolist()) < 1e-2  # partial pivoting at q itself: refused only near a singularity
    # the loop pivots in the order of the run's q_0, which may be far from q
    check_lu(J, b, clik._pivot_order(np.array(kin.flat(*q_other.tolist())[1])), kin.J_code)


def test_a_step_whose_lu_is_refused_is_solved_by_numpy_inside_the_generated_loop(monkeypatch):
    arm = robots.load("anthropomorphic_spherical_wrist")  # a fresh arm: its loop is generated with the spy below
    stale = (5, 3, 1, 4, 0, 2)  # a pivot order that partial pivoting takes elsewhere: multipliers > 10 here
    J = np.array(arm.compiled().flat(*Q6.tolist())[1])
    assert not check_lu(J, np.ones(6), stale, arm.compiled().J_code)[0]
    target = np.r_[arm.fkine(Q6)[:3, 3], 0.0, 0.8, 0.0]
    calls, numpy_solve = [], clik._solve

    def solve(G, b):
        calls.append(1)
        return numpy_solve(G, b)

    def step_loop(run, q):
        raise AssertionError("the generated loop handed the run to the step loop")
    with monkeypatch.context() as mp:
        mp.setattr(clik, "_pivot_order", lambda A: stale)
        mp.setattr(clik, "_solve", solve)
        mp.setattr(clik, "_steps", step_loop)
        fast = clik.simulate(arm, traj.constant(target), Q6, "inverse", "pose", 10.0, T=0.2,
                             orientation_error="quaternion")
    plain = clik.simulate(arm, traj.constant(target), Q6, "inverse", "pose", 10.0, T=0.2,
                          orientation_error="quaternion", fast=False)
    assert len(calls) > 0
    for field in ("q", "qdot", "x", "e"):
        assert np.allclose(getattr(fast, field), getattr(plain, field), rtol=0, atol=1e-9), field


def test_the_six_dof_generated_loop_stops_where_j_a_turns_near_singular_and_the_step_loop_warns():
    q0 = Q6.copy()
    q0[4] = 0.05  # the run drives ϑ5 to 0: the wrist singularity
    T = ARM6.fkine(np.r_[q0[:4], 0.0, q0[5]])
    ref = traj.constant(np.r_[T[:3, 3], ori.rot_to_euler_zyz(T[:3, :3])])
    args = (ARM6, ref, q0, "inverse", "pose", 50.0, 0.5, 1e-3, None, 0.0, "quaternion", None, 0.1, True)
    run, q = clik._setup(*args)
    k = clik._fused_loop(run, q)([], q, len(run.t) - 1, run.dt, run.x_d, run.xdot_d, run.R_d, run.w_d,
                                 run.K_diagonal, run.min_step, TOL)
    assert 0 < k < len(run.t) - 1
    runs = []
    for fast in (True, False):
        with pytest.warns(KinematicSingularityWarning, match=f"close to a singularity at t = {run.t[k]:.4f} s"):
            runs.append(clik.simulate(*args[:6], T=0.5, orientation_error="quaternion", fast=fast))
    assert np.allclose(runs[0].q, runs[1].q, rtol=0, atol=1e-9)
