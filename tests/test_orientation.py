"""orientation: elementary rotations, S(ω), Euler ZYZ/RPY, angle/axis, unit quaternion (book 2.1–2.6)."""

import warnings

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from strategies import angles, axes, quaternions, rotations

from robmod import orientation as ori
from robmod.errors import RepresentationSingularityWarning

EYE = np.eye(3)


def assert_rot(R, tol=1e-12):
    assert np.allclose(np.swapaxes(R, -1, -2) @ R, EYE, atol=tol)
    assert np.allclose(np.linalg.det(R), 1.0, atol=tol)


@given(angles)
def test_elementary_rotations_match_the_book(a):
    c, s = np.cos(a), np.sin(a)
    assert np.allclose(ori.rotz(a), [[c, -s, 0], [s, c, 0], [0, 0, 1]])
    assert np.allclose(ori.roty(a), [[c, 0, s], [0, 1, 0], [-s, 0, c]])
    assert np.allclose(ori.rotx(a), [[1, 0, 0], [0, c, -s], [0, s, c]])
    for R in (ori.rotx(a), ori.roty(a), ori.rotz(a)):
        assert_rot(R)


def test_elementary_rotations_broadcast():
    a = np.linspace(-3, 3, 12).reshape(3, 4)
    R = ori.rotz(a)
    assert R.shape == (3, 4, 3, 3)
    assert np.allclose(R[2, 1], ori.rotz(a[2, 1]))


@given(axes(), axes())
def test_skew_is_the_cross_product(w, p):
    assert np.allclose(ori.skew(w) @ p, np.cross(w, p))
    assert np.allclose(ori.unskew(ori.skew(w)), w)
    assert np.allclose(ori.skew(w), -ori.skew(w).T)


@given(rotations(), axes())
def test_R_S_Rt_is_S_of_R_w(R, w):
    """R S(ω) Rᵀ = S(R ω), eq. (3.8) of the book."""
    assert np.allclose(R @ ori.skew(w) @ R.T, ori.skew(R @ w))


def test_unskew_refuses_a_non_skew_matrix():
    with pytest.raises(ValueError, match="skew-symmetric"):
        ori.unskew(np.eye(3))


@given(rotations(), rotations())
def test_composition_current_vs_fixed_frame(R1, R2):
    assert np.allclose(ori.compose(R1, R2), R1 @ R2)
    assert np.allclose(ori.compose(R1, R2, frame="fixed"), R2 @ R1)


def test_is_rotation():
    assert ori.is_rotation(ori.rotx(0.3))
    assert not ori.is_rotation(np.diag([1.0, 1.0, -1.0]))  # a reflection
    assert not ori.is_rotation(2 * np.eye(3))
    assert not ori.is_rotation(np.eye(4))
    assert ori.is_rotation(np.stack([EYE, -EYE])).tolist() == [True, False]


@given(st.tuples(angles, st.floats(0.01, np.pi - 0.01), angles).map(np.array))
def test_zyz_matches_the_slide_matrix(phi):
    f, t, p = phi
    cf, sf, ct, st_, cp, sp = np.cos(f), np.sin(f), np.cos(t), np.sin(t), np.cos(p), np.sin(p)
    slide = [[cf * ct * cp - sf * sp, -cf * ct * sp - sf * cp, cf * st_],
             [sf * ct * cp + cf * sp, -sf * ct * sp + cf * cp, sf * st_],
             [-st_ * cp, st_ * sp, ct]]
    assert np.allclose(ori.euler_zyz_to_rot(phi), slide)
    back = ori.rot_to_euler_zyz(ori.euler_zyz_to_rot(phi))
    assert np.allclose(np.angle(np.exp(1j * (back - phi))), 0.0, atol=1e-9)  # equal modulo 2π


@pytest.mark.filterwarnings("ignore::robmod.errors.RepresentationSingularityWarning")  # hypothesis finds R = I
@given(rotations(), st.sampled_from(["positive", "negative"]))
def test_zyz_round_trip_both_branches(R, branch):
    phi = ori.rot_to_euler_zyz(R, branch)
    assert np.allclose(ori.euler_zyz_to_rot(phi), R, atol=1e-12)
    assert (phi[1] >= -1e-12) if branch == "positive" else (phi[1] <= 1e-12)


@pytest.mark.filterwarnings("ignore::robmod.errors.RepresentationSingularityWarning")  # hypothesis finds R = I
@given(rotations(), st.sampled_from(["positive", "negative"]))
def test_rpy_round_trip_both_branches(R, branch):
    phi = ori.rot_to_rpy(R, branch)
    assert np.allclose(ori.rpy_to_rot(phi), R, atol=1e-12)
    assert (np.cos(phi[1]) >= -1e-12) if branch == "positive" else (np.cos(phi[1]) <= 1e-12)


def test_rpy_is_z_y_x():
    assert np.allclose(ori.rpy_to_rot([0.1, 0.2, 0.3]), ori.rotz(0.1) @ ori.roty(0.2) @ ori.rotx(0.3))


NEAR = [0.0, 1e-9, -1e-9, 1e-12, 1e-14, 1e-15, np.pi, np.pi - 1e-9, np.pi - 1e-14]


@pytest.mark.parametrize("theta", NEAR)
@given(f=angles, p=angles)
def test_zyz_near_and_at_the_singularity(theta, f, p):
    R = ori.euler_zyz_to_rot([f, theta, p])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RepresentationSingularityWarning)
        for branch in ("positive", "negative"):
            phi = ori.rot_to_euler_zyz(R, branch)
            assert np.all(np.isfinite(phi))
            assert np.allclose(ori.euler_zyz_to_rot(phi), R, atol=1e-12)


@pytest.mark.parametrize("theta", [np.pi / 2, -np.pi / 2, np.pi / 2 - 1e-9, -np.pi / 2 + 1e-9])
@given(f=angles, p=angles)
def test_rpy_near_and_at_the_singularity(theta, f, p):
    R = ori.rpy_to_rot([f, theta, p])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RepresentationSingularityWarning)
        for branch in ("positive", "negative"):
            phi = ori.rot_to_rpy(R, branch)
            assert np.allclose(ori.rpy_to_rot(phi), R, atol=1e-12)


def test_singular_zyz_warns_and_returns_phi_zero():
    R = ori.euler_zyz_to_rot([0.4, 0.0, 0.3])
    with pytest.warns(RepresentationSingularityWarning, match="φ ± ψ"):
        phi = ori.rot_to_euler_zyz(R)
    assert np.allclose(phi, [0.0, 0.0, 0.7])
    R = ori.euler_zyz_to_rot([0.4, np.pi, 0.3])
    with pytest.warns(RepresentationSingularityWarning):
        phi = ori.rot_to_euler_zyz(R)
    assert phi[0] == 0.0 and np.allclose(ori.euler_zyz_to_rot(phi), R)


def test_singular_rpy_warns_and_returns_psi_zero():
    R = ori.rpy_to_rot([0.4, np.pi / 2, 0.3])
    with pytest.warns(RepresentationSingularityWarning, match="cos ϑ = 0"):
        phi = ori.rot_to_rpy(R)
    assert phi[2] == 0.0 and np.allclose(ori.rpy_to_rot(phi), R)


def test_generic_conversions_do_not_warn():
    R = ori.euler_zyz_to_rot([0.4, 0.5, 0.3])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ori.rot_to_euler_zyz(R)
        ori.rot_to_rpy(R)
        ori.rot_to_angle_axis(R)
        ori.rot_to_quat(R)


def test_singular_warning_can_be_made_an_error():
    with warnings.catch_warnings():
        warnings.simplefilter("error", RepresentationSingularityWarning)
        with pytest.raises(RepresentationSingularityWarning):
            ori.rot_to_euler_zyz(EYE)


@given(st.floats(-np.pi, np.pi), axes())
def test_angle_axis_matches_the_slide_matrix(theta, r):
    c, s, (x, y, z) = np.cos(theta), np.sin(theta), r
    v = 1 - c
    slide = [[x * x * v + c, x * y * v - z * s, x * z * v + y * s],
             [x * y * v + z * s, y * y * v + c, y * z * v - x * s],
             [x * z * v - y * s, y * z * v + x * s, z * z * v + c]]
    assert np.allclose(ori.angle_axis_to_rot(theta, r), slide)


@pytest.mark.filterwarnings("ignore::robmod.errors.RepresentationSingularityWarning")  # hypothesis finds R = I
@given(rotations())
def test_angle_axis_round_trip(R):
    theta, r = ori.rot_to_angle_axis(R)
    assert 0 <= theta <= np.pi
    assert np.isclose(np.linalg.norm(r), 1.0)
    assert np.allclose(ori.angle_axis_to_rot(theta, r), R, atol=1e-12)


@pytest.mark.parametrize("theta", [0.0, 1e-9, 1e-13, np.pi - 1e-9, np.pi - 1e-13, np.pi])
@given(r=axes())
def test_angle_axis_at_and_near_sin_zero(theta, r):
    R = ori.angle_axis_to_rot(theta, r)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RepresentationSingularityWarning)
        t, axis = ori.rot_to_angle_axis(R)
    assert np.isclose(np.linalg.norm(axis), 1.0)
    assert np.allclose(ori.angle_axis_to_rot(t, axis), R, atol=1e-12)
    if 1e-6 < theta < np.pi - 1e-6:
        assert np.allclose(axis, r, atol=1e-6)


def test_angle_axis_warns_at_zero_and_pi():
    with pytest.warns(RepresentationSingularityWarning, match="ϑ = 0"):
        theta, r = ori.rot_to_angle_axis(EYE)
    assert theta == 0 and np.allclose(r, [0, 0, 1])
    with pytest.warns(RepresentationSingularityWarning, match="ϑ = π"):
        theta, r = ori.rot_to_angle_axis(ori.rotx(np.pi))
    assert np.isclose(theta, np.pi) and np.allclose(r, [1, 0, 0])


@given(quaternions())
def test_quaternion_round_trip_and_unit_norm(Q):
    R = ori.quat_to_rot(Q)
    assert_rot(R)
    Q2 = ori.rot_to_quat(R)
    assert np.isclose(np.linalg.norm(Q2), 1.0) and Q2[0] >= 0
    assert np.allclose(Q2, Q, atol=1e-9) or np.isclose(Q[0], 0.0, atol=1e-9)
    assert np.allclose(ori.quat_to_rot(Q2), R, atol=1e-12)


@given(st.floats(-2 * np.pi, 2 * np.pi), axes())
def test_quaternion_of_angle_axis_and_its_opposite(theta, r):
    Q = ori.angle_axis_to_quat(theta, r)
    assert np.allclose(Q, ori.angle_axis_to_quat(-theta, -r))
    assert np.allclose(ori.quat_to_rot(Q), ori.angle_axis_to_rot(theta, r))


@pytest.mark.parametrize("R", [ori.rotx(np.pi), ori.roty(np.pi), ori.rotz(np.pi),
                               ori.angle_axis_to_rot(np.pi, np.array([1.0, 1.0, 0.0]) / np.sqrt(2)),
                               ori.angle_axis_to_rot(np.pi, np.array([1.0, -2.0, 2.0]) / 3)])
def test_quaternion_robust_at_theta_pi(R):
    """The slide's sgn formula loses the signs here (all differences r_ij − r_ji vanish)."""
    Q = ori.rot_to_quat(R)
    assert np.isclose(np.linalg.norm(Q), 1.0)
    assert np.allclose(ori.quat_to_rot(Q), R, atol=1e-12)


@given(quaternions(), quaternions())
def test_quaternion_product_is_the_matrix_product(Q1, Q2):
    R12 = ori.quat_to_rot(ori.quat_mul(Q1, Q2))
    assert np.allclose(R12, ori.quat_to_rot(Q1) @ ori.quat_to_rot(Q2))


@given(quaternions())
def test_quaternion_inverse_is_the_transpose(Q):
    assert np.allclose(ori.quat_to_rot(ori.quat_inv(Q)), ori.quat_to_rot(Q).T)
    assert np.allclose(ori.quat_mul(Q, ori.quat_inv(Q)), [1, 0, 0, 0])


def test_conversions_broadcast_over_stacks():
    rng = np.random.default_rng(0)
    Q = rng.normal(size=(5, 7, 4))
    Q /= np.linalg.norm(Q, axis=-1, keepdims=True)
    R = ori.quat_to_rot(Q)
    assert R.shape == (5, 7, 3, 3)
    for to, back in [(ori.rot_to_euler_zyz, ori.euler_zyz_to_rot), (ori.rot_to_rpy, ori.rpy_to_rot)]:
        phi = to(R)
        assert phi.shape == (5, 7, 3)
        assert np.allclose(back(phi), R)
        assert np.allclose(phi[3, 2], to(R[3, 2]))
    theta, r = ori.rot_to_angle_axis(R)
    assert theta.shape == (5, 7) and r.shape == (5, 7, 3)
    assert np.allclose(ori.rot_to_quat(R)[1, 4], ori.rot_to_quat(R[1, 4]))


@pytest.mark.parametrize("fn", [ori.rot_to_euler_zyz, ori.rot_to_rpy, ori.rot_to_angle_axis, ori.rot_to_quat])
def test_not_a_rotation_is_refused_with_what_came(fn):
    with pytest.raises(ValueError, match=r"rotation matrix .*det R = -1"):
        fn(np.diag([1.0, 1.0, -1.0]))
    with pytest.raises(ValueError, match=r"max\|RᵀR − I\| = 3, det R = 8"):
        fn(2 * EYE)
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 3, 3\); got shape \(3, 4\)"):
        fn(np.zeros((3, 4)))
    with pytest.raises(ValueError, match="inf or nan"):
        fn(np.full((3, 3), np.nan))


def test_bad_vectors_are_refused():
    with pytest.raises(ValueError, match=r"phi must have shape \(\.\.\., 3\); got shape \(2,\)"):
        ori.euler_zyz_to_rot([0.1, 0.2])
    with pytest.raises(ValueError, match="unit vector"):
        ori.angle_axis_to_rot(0.3, [1.0, 1.0, 0.0])
    with pytest.raises(ValueError, match="unit quaternion"):
        ori.quat_to_rot([1.0, 1.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="branch must be one of 'positive', 'negative'; got 'up'"):
        ori.rot_to_euler_zyz(EYE, branch="up")
    with pytest.raises(ValueError, match="frame must be one of 'current', 'fixed'"):
        ori.compose(EYE, EYE, frame="world")


def test_random_rotations_are_rotations_and_seeded():
    R = ori.random_rotations(200, seed=3)
    assert R.shape == (200, 3, 3) and ori.is_rotation(R).all()
    assert np.allclose(R, ori.random_rotations(200, seed=3)) and not np.allclose(R, ori.random_rotations(200, seed=4))
    assert abs(np.mean(R[:, 2, 2])) < 0.15  # uniform over SO(3): E[r33] = 0


# Issue 11: no silent wrong answers.

@pytest.mark.parametrize("fn", [ori.rotx, ori.roty, ori.rotz, ori.wrap])
def test_rotx_of_none_is_refused(fn):
    """Item 8: rotx(None) returned nan (np.asarray(None, float) is nan); now every non-number is refused by name."""
    for bad, error in [(None, TypeError), ("0.3", TypeError), ([0.1, None], TypeError), (True, TypeError),
                       (np.nan, ValueError), (np.inf, ValueError), (0.3 + 0.1j, ValueError)]:
        with pytest.raises(error, match="angle"):
            fn(bad)


@given(axes())
def test_the_warning_at_pi_promises_what_the_axis_has(r):
    """Item 8: at ϑ = π the warning says the axis's largest-magnitude component is positive; it was so only half of
    the time (the sign came from the round-off of the vanishing skew part)."""
    with pytest.warns(RepresentationSingularityWarning, match="largest-magnitude component is positive") as record:
        theta, axis = ori.rot_to_angle_axis(ori.angle_axis_to_rot(np.pi, r))
    if all("ϑ = π" in str(w.message) for w in record):
        assert axis[np.argmax(np.abs(axis))] > 0
        assert np.allclose(axis, r) or np.allclose(axis, -r)
        assert np.allclose(ori.angle_axis_to_rot(theta, axis), ori.angle_axis_to_rot(np.pi, r), atol=1e-12)


def test_unit_axis_message_reports_the_offending_norm():
    """Item 8: the message gave the norm of the first axis of a stack, even when that one was unit."""
    with pytest.raises(ValueError, match=r"got norm 1.41421 at index \(1,\), the first of 2 that are not unit"):
        ori.angle_axis_to_rot(0.3, [[1.0, 0, 0], [1.0, 1, 0], [2.0, 0, 0]])
    with pytest.raises(ValueError, match=r"got norm 2 at index \(2,\)$"):
        ori.angle_axis_to_quat(0.3, [[1.0, 0, 0], [0, 1.0, 0], [2.0, 0, 0]])
    with pytest.raises(ValueError, match=r"Q must be a unit quaternion .*; got norm 0$"):
        ori.quat_to_rot([0.0, 0, 0, 0])


@pytest.mark.filterwarnings("ignore::robmod.errors.RepresentationSingularityWarning")
def test_assume_valid_is_the_same_conversion_without_checks():
    """Issue 12: one function per conversion, ``assume_valid=True`` skipping the checks (and the warning)."""
    R = np.concatenate([ori.random_rotations(20, seed=5), [np.eye(3), ori.rotx(np.pi)]])
    for fn in (ori.rot_to_euler_zyz, ori.rot_to_rpy, ori.rot_to_quat):
        assert np.array_equal(fn(R, assume_valid=True), fn(R))
    assert all(np.array_equal(a, b) for a, b in zip(ori.rot_to_angle_axis(R, assume_valid=True),
                                                     ori.rot_to_angle_axis(R), strict=True))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ori.rot_to_euler_zyz(np.eye(3), assume_valid=True)
    assert not any(hasattr(ori, old) for old in ("zyz_unchecked", "quat_unchecked", "SINGULAR_TOL"))  # one name each


@pytest.mark.parametrize("call, error, message", [
    (lambda: ori.rot_to_euler_zyz(np.eye(3) + 0j), ValueError, "R must be real; got a complex array"),
    (lambda: ori.rot_to_quat("I"), TypeError, "R must be an array of shape"),
    (lambda: ori.rot_to_rpy([[1, 0, 0], [0, 1], [0, 0, 1]]), ValueError, "R must be .*ragged"),
    (lambda: ori.euler_zyz_to_rot(["a", "b", "c"]), TypeError, "phi must be an array of shape .*strings"),
    (lambda: ori.quat_mul([1.0, 0, 0, 0], [[1.0, 0, 0, 0]] * 2 + [[0, 1.0, 0, 0]]), None, None),
    (lambda: ori.quat_mul(np.tile([1.0, 0, 0, 0], (2, 1)), np.tile([1.0, 0, 0, 0], (3, 1))), ValueError,
     r"batch.*Q1 \(2, 4\), Q2 \(3, 4\)"),
    (lambda: ori.angle_axis_to_rot([0.1, 0.2], [[1.0, 0, 0]] * 3), ValueError, "theta .*r"),
    (lambda: ori.angle_axis_to_rot(np.nan, [1.0, 0, 0]), ValueError, "theta must be finite"),
    (lambda: ori.skew([1.0, np.inf, 0]), ValueError, "w must be finite"),
    (lambda: ori.unskew(np.full((3, 3), np.nan)), ValueError, "S must be finite"),
    (lambda: ori.random_rotations(10**9), ValueError, "size asks for 1e.09 samples"),
    (lambda: ori.random_rotations(3, seed="a"), TypeError, "seed must be an int"),
    (lambda: ori.product([]), ValueError, "mats must hold at least one matrix"),
    (lambda: ori.product([np.eye(3), np.eye(4)]), ValueError, r"mats\[1\] must be 3 × 3"),
    (lambda: ori.is_rotation(None), TypeError, "R must be"),
    (lambda: ori.rot_to_euler_zyz(np.eye(3), branch=None), TypeError, "branch must be one of"),
])
def test_conversions_refuse_bad_input_by_name(call, error, message):
    """Items 5 and 8, and the raw numpy messages: each bad input is refused with the argument's name."""
    if error is None:
        assert call().shape == (3, 4)  # a quaternion broadcast against a stack: fine
        return
    with pytest.raises(error, match=message):
        call()


def test_is_rotation_answers_for_anything_real():
    assert not ori.is_rotation(np.full((3, 3), np.inf)) and not ori.is_rotation(np.full((3, 3), np.nan))
    assert ori.is_rotation(np.stack([np.eye(3), np.full((3, 3), np.nan)])).tolist() == [True, False]
