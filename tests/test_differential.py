"""differential: T(φ), the analytical Jacobian, rank and spaces, inverses, manipulability, singularities."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from strategies import configurations

from robmod import differential as dk
from robmod import orientation as ori
from robmod import robots
from robmod.errors import KinematicSingularityWarning, RepresentationSingularityWarning, SingularityError

ARMS = {name: robots.load(name) for name in robots.names()}
euler = st.tuples(st.floats(-3, 3), st.floats(0.1, 3.0), st.floats(-3, 3)).map(np.array)


@pytest.mark.parametrize("representation, to_rot", [("euler_zyz", ori.euler_zyz_to_rot), ("rpy", ori.rpy_to_rot)])
@given(phi=euler, rate=st.tuples(*[st.floats(-2, 2)] * 3).map(np.array))
def test_T_maps_angle_rates_to_omega(representation, to_rot, phi, rate):
    """ω from Ṙ Rᵀ by central differences equals T(φ) φ̇."""
    h = 1e-6
    Rdot = (to_rot(phi + h * rate) - to_rot(phi - h * rate)) / (2 * h)
    omega = ori.unskew(0.5 * (Rdot @ to_rot(phi).T - (Rdot @ to_rot(phi).T).T))
    assert np.allclose(dk.T_euler(phi, representation) @ rate, omega, atol=1e-7)


@pytest.mark.parametrize("name", ["anthropomorphic_spherical_wrist", "stanford", "puma560"])
def test_J_is_T_A_times_J_A(name):
    arm = ARMS[name]
    for q in arm.random_q(5, seed=9):
        for rep in ("euler_zyz", "rpy"):
            JA = dk.analytical_jacobian(arm, q, rep)
            phi = dk.euler_angles(arm.fkine(q)[:3, :3], rep)
            assert np.allclose(dk.T_A(phi, rep) @ JA, arm.jacobian(q))


def test_analytical_jacobian_is_the_derivative_of_the_euler_angles():
    arm, h = ARMS["anthropomorphic_spherical_wrist"], 1e-6
    q, qd = np.array([0.3, 0.5, -0.4, 0.6, 0.9, -0.2]), np.array([0.2, -0.1, 0.3, 0.5, -0.4, 0.1])
    phi = lambda q: ori.rot_to_euler_zyz(arm.fkine(q)[:3, :3])  # noqa: E731
    rate = (phi(q + h * qd) - phi(q - h * qd)) / (2 * h)
    assert np.allclose(dk.analytical_jacobian(arm, q)[3:] @ qd, rate, atol=1e-7)


def test_analytical_jacobian_at_and_near_a_representation_singularity():
    arm = ARMS["spherical_wrist"]  # R_6^3 is ZYZ(ϑ4, ϑ5, ϑ6): ϑ5 = 0 is both kinds of singularity
    with pytest.warns(RepresentationSingularityWarning, match="near a representation singularity"):
        dk.analytical_jacobian(arm, [0.2, 1e-8, 0.1])
    with pytest.raises(SingularityError, match=r"does not exist at q = \[0.2, 0.0, 0.1\].*sin ϑ = 0"):
        dk.analytical_jacobian(arm, [0.2, 0.0, 0.1])


def test_rank_range_and_null_space_dimensions():
    arm = ARMS["three_link_planar"]
    J = dk.task_jacobian(arm.jacobian([0.3, 0.6, -0.9]), "planar_position")  # 2 × 3: redundant
    assert dk.rank(J) == 2
    R, N = dk.range_space(J), dk.null_space(J)
    assert R.shape == (2, 2) and N.shape == (3, 1)
    assert np.allclose(J @ N, 0) and np.allclose(N.T @ N, np.eye(1))
    Js = dk.task_jacobian(ARMS["two_link_planar"].jacobian([0.3, 0.0]), "planar_position")  # elbow stretched
    assert dk.rank(Js) == 1 and dk.null_space(Js).shape == (2, 1) and dk.range_space(Js).shape == (2, 1)


@given(configurations(ARMS["three_link_planar"]))
def test_pinv_dls_and_projector(q):
    arm = ARMS["three_link_planar"]
    J = dk.task_jacobian(arm.jacobian(q), "planar_position")
    if dk.singular_values(J)[-1] < 1e-3:
        return
    Jp = dk.pinv(J)
    assert np.allclose(J @ Jp, np.eye(2)) and np.allclose(Jp, np.linalg.pinv(J))
    P = dk.null_projector(J)
    assert np.allclose(J @ P, 0) and np.allclose(P @ P, P)
    assert np.allclose(dk.dls(J, 1e-9), Jp, atol=1e-6)
    assert np.isclose(dk.manipulability(J), np.sqrt(np.linalg.det(J @ J.T)))


def test_inverses_at_a_singularity():
    J = dk.task_jacobian(ARMS["two_link_planar"].jacobian([0.3, 0.0]), "planar_position")
    with pytest.raises(SingularityError, match="J⁻¹ does not exist.*damped least-squares"):
        dk.inverse(J)
    with pytest.raises(SingularityError, match="J† does not exist"):
        dk.pinv(J)
    assert np.all(np.isfinite(dk.dls(J, 0.1)))
    with pytest.warns(KinematicSingularityWarning, match="close to a singularity"):
        dk.inverse(dk.task_jacobian(ARMS["two_link_planar"].jacobian([0.3, 1e-8]), "planar_position"))
    with pytest.raises(ValueError, match="square"):
        dk.inverse(np.zeros((2, 3)))
    with pytest.raises(ValueError, match="damping factor k must be positive"):
        dk.dls(J, 0.0)


def test_manipulability_of_the_two_link_arm_is_a1_a2_abs_s2():
    arm = ARMS["two_link_planar"]
    q2 = np.linspace(-3, 3, 25)
    q = np.column_stack([np.full_like(q2, 0.4), q2])
    w = dk.manipulability(dk.task_jacobian(arm.jacobian(q), "planar_position"))
    assert np.allclose(w, np.abs(np.sin(q2)))


def test_velocity_ellipsoid_axes_are_singular_directions():
    J = dk.task_jacobian(ARMS["three_link_planar"].jacobian([0.2, 0.7, -1.1]), "planar_position")
    U, s = dk.velocity_ellipsoid(J)
    assert np.allclose(J @ J.T @ U, U * s**2)


SINGULAR = {  # (robot, configuration at that kind of singularity, kind)
    "two_link_planar": ([0.3, np.pi], "elbow"),
    "anthropomorphic": ([0.3, 0.4, 0.0], "elbow"),
    "anthropomorphic_spherical_wrist": ([0.3, 0.4, np.pi / 2, 0.2, 0.5, 0.1], "elbow"),
    "puma560": ([0.3, 0.4, np.arctan2(0.4318, 0.0203), 0.2, 0.5, 0.1], "elbow"),
    "spherical_wrist": ([0.3, 0.0, 0.2], "wrist"),
    "stanford": ([0.3, 0.0, 0.5, 0.2, 0.5, 0.1], "shoulder"),
    "scara": ([0.3, 0.0, 0.5, 0.2], "elbow"),
}


@pytest.mark.parametrize("name", sorted(SINGULAR))
def test_named_singularity_is_a_rank_drop(name):
    arm = ARMS[name]
    q, kind = SINGULAR[name]
    J = dk.task_jacobian(arm.jacobian(q), dk.task_of(arm))
    assert kind in dk.singularities(arm, q)
    assert dk.rank(J, tol=1e-9) < min(J.shape)


def test_shoulder_singularity_of_the_anthropomorphic_arm():
    arm = ARMS["anthropomorphic"]
    q = [0.3, np.pi / 4, np.pi / 2]  # a2 c2 + a3 c23 = 0: the wrist on z0
    assert dk.singularities(arm, q) == ["shoulder"]
    assert np.allclose(arm.fkine(q)[:2, 3], 0)


@pytest.mark.parametrize("name", sorted(ARMS))
def test_every_named_kind_is_a_rank_drop_and_random_q_is_regular(name):
    """Each expression of the robot file vanishes only where the task Jacobian loses rank."""
    arm = ARMS[name]
    J = dk.task_jacobian(arm.jacobian(arm.random_q(20, seed=1)), dk.task_of(arm))
    for q, Jq in zip(arm.random_q(20, seed=1), J, strict=True):
        kinds = dk.singularities(arm, q, tol=1e-3)
        assert (dk.rank(Jq, tol=1e-6) < min(Jq.shape)) == bool(kinds)


def test_singularities_without_a_table_uses_the_rank():
    from robmod.arm import Link, SerialArm

    arm = SerialArm([Link(a=1.0), Link(a=1.0)])
    assert dk.task_of(arm) == "planar_pose"
    assert dk.singularities(arm, [0.2, 0.0], task="planar_position") == ["rank-deficient (rank 1 < 2)"]
    assert dk.singularities(arm, [0.2, 0.5], task="planar_position") == []


def test_bad_arguments():
    with pytest.raises(ValueError, match="task must be one of 'pose', 'position'"):
        dk.task_jacobian(np.zeros((6, 2)), "xy")
    with pytest.raises(ValueError, match=r"J must be a geometric Jacobian of shape \(\.\.\., 6, n\)"):
        dk.task_jacobian(np.zeros((3, 2)), "position")
    with pytest.raises(ValueError, match="representation must be one of 'euler_zyz', 'rpy'"):
        dk.T_euler([0, 1, 0], "xyz")


def test_manipulability_is_zero_when_m_exceeds_n():
    J = ARMS["anthropomorphic"].jacobian([0.3, 0.5, -0.8])  # 6 × 3: √det(J Jᵀ) = 0
    assert dk.manipulability(J) == 0.0 and dk.manipulability(J[:3]) > 0


def test_pinv_near_a_singularity_is_exact_or_refused():
    """Issue 11 item 4: J(JJᵀ)⁻¹ squared the condition number (|J J† − I| = 0.29 at q2 = 3e-8; LinAlgError at 1e-9)."""
    arm = ARMS["two_link_planar"]
    for q2 in (3e-8, 1e-7, 1e-6):
        J = dk.task_jacobian(arm.jacobian([0.4, q2]), "planar_position")
        with pytest.warns(KinematicSingularityWarning):
            Jp = dk.pinv(J)
        s = np.linalg.svd(J, compute_uv=False)
        assert np.abs(J @ Jp - np.eye(2)).max() < 10 * np.finfo(float).eps * s[0] / s[-1], q2  # backward stable
    with pytest.raises(SingularityError):
        dk.pinv(dk.task_jacobian(arm.jacobian([0.4, 1e-11]), "planar_position"))
    three = ARMS["three_link_planar"]
    J = dk.task_jacobian(three.jacobian([0.2, 1e-8, 0.0]), "planar_position")
    with pytest.warns(KinematicSingularityWarning):
        assert np.abs(J @ dk.pinv(J) - np.eye(2)).max() < 1e-7  # was 0.09 through J(JJᵀ)⁻¹


@pytest.mark.parametrize("f", [dk.velocity_ellipsoid, dk.range_space, dk.null_space, dk.rank, dk.singular_values,
                               dk.manipulability, dk.inverse, dk.pinv, dk.null_projector, lambda J: dk.dls(J, 0.1)])
def test_a_non_finite_jacobian_is_refused_before_lapack(f):
    """Issue 11: one inf hung velocity_ellipsoid, range_space and null_space for good, and made rank return 0."""
    J = np.array([[1.0, np.inf], [0.0, 1.0]])
    with pytest.raises(ValueError, match="J must be finite"):
        f(J)
    with pytest.raises(ValueError, match="must be real"):
        f(np.eye(2) * 1j)
