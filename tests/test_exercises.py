"""exercises: each checker accepts the right answer and names the common wrong ones, never crashing."""

import re

import numpy as np
import pytest

from robmod import exercises as ex
from robmod import orientation as ori
from robmod import robots, transforms

R = ori.euler_zyz_to_rot([0.4, 0.7, -0.3])


def test_feedback_reads_well():
    good, bad = ex.Feedback(True, "R: right."), ex.Feedback(False, "R: wrong.")
    assert good and not bad
    assert str(good).startswith("✓") and str(bad).startswith("✗") and "not yet" in bad._repr_markdown_()


@pytest.mark.parametrize("answer, message", [
    (R, "right"),
    (R.T, "transpose"),
    (-R, "wrong sign"),
    (np.eye(3), "wrong; the first is"),
    (np.zeros((3, 2)), r"shape \(3, 3\); your answer has shape \(3, 2\)"),
    ("a matrix", "expected numbers"),
    ([[np.nan] * 3] * 3, "nan or inf"),
    (np.round(R, 3), "close, but not within the tolerance"),
])
def test_matrix(answer, message):
    feedback = ex.matrix(answer, R, "R")
    assert bool(feedback) == (message == "right")
    assert re.search(message, feedback.message)


def test_one_sign_slip_is_located():
    slip = ori.rotz(0.3).copy()
    slip[0, 1] *= -1
    assert "wrong sign of entry (0, 1)" in ex.matrix(slip, ori.rotz(0.3)).message


def test_rotation_matrix():
    assert ex.rotation_matrix(R, R)
    assert "reflection" in ex.rotation_matrix(np.diag([1.0, 1.0, -1.0]), R).message
    assert "inverse rotation" in ex.rotation_matrix(R.T, R).message


def test_elementary_rotation_functions():
    assert ex.elementary_rotation(ori.rotz, "z")
    assert "transpose" in ex.elementary_rotation(lambda a: ori.rotz(a).T, "z").message
    assert "degrees" in ex.elementary_rotation(lambda a: ori.rotz(np.radians(a)), "z").message
    assert "raised ZeroDivisionError" in ex.elementary_rotation(lambda a: 1 / 0, "z").message
    slip = [[1, 1, 1], [-1, 1, 1], [1, 1, 1]]  # −sin written as sin below the diagonal
    feedback = ex.elementary_rotation(lambda a: ori.rotz(a) * slip, "z")
    assert "not a rotation" in feedback.message and "wrong sign of entry (1, 0)" in feedback.message


def test_euler_and_quaternion():
    assert ex.euler_zyz(R, ori.rot_to_euler_zyz(R)) and ex.euler_zyz(R, ori.rot_to_euler_zyz(R, "negative"))
    assert "RPY" in ex.euler_zyz(R, ori.rot_to_rpy(R)).message
    assert "swapped" in ex.euler_zyz(R, [-0.3, 0.7, 0.4]).message
    Q = ori.rot_to_quat(R)
    assert ex.quaternion(R, Q) and ex.quaternion(R, -Q)
    assert "scalar part comes first" in ex.quaternion(R, np.roll(Q, -1)).message
    assert "quaternion of Rᵀ" in ex.quaternion(R, ori.quat_inv(Q)).message
    assert "norm" in ex.quaternion(R, 2 * Q).message


def test_homogeneous_inverse():
    A = transforms.homogeneous(R, [0.3, -0.2, 0.5])
    assert ex.homogeneous_inverse(A, transforms.inverse(A))
    assert "A⁻¹ ≠ Aᵀ" in ex.homogeneous_inverse(A, A.T).message
    wrong = transforms.inverse(A)
    wrong[:3, 3] = -A[:3, 3]
    assert "−Rᵀo, not −o" in ex.homogeneous_inverse(A, wrong).message


def test_dh_table():
    anthro = [(0, np.pi / 2, 0, 0, "R"), (0.5, 0, 0, 0, "R"), (0.5, 0, 0, 0, "R")]
    assert ex.dh_table(anthro, "anthropomorphic")
    assert "row 1 is wrong: look at alpha" in ex.dh_table([(0, -np.pi / 2, 0, 0, "R")] + anthro[1:],
                                                           "anthropomorphic").message
    assert "has 3 links; your table has 2" in ex.dh_table(anthro[:2], "anthropomorphic").message
    assert "the joint is 'P'" in ex.dh_table([(0, -np.pi / 2, 0, 0), (0, np.pi / 2, 0.154, 0), (0, 0, 0, 0)],
                                             "spherical").message
    assert "(a, alpha, d, theta, joint)" in ex.dh_table([(1,)], "two_link_planar").message


def test_joint_torques_and_gain():
    J = robots.load("two_link_planar").jacobian([0.3, 0.8])[:2]
    gamma = np.array([0.0, -10.0])
    assert ex.joint_torques(J.T @ gamma, J, gamma)
    assert "wrong sign" in ex.joint_torques(-J.T @ gamma, J, gamma).message
    assert "transpose of the Jacobian" in ex.joint_torques(J @ gamma, J, gamma).message
    assert ex.clik_gain(np.diag([500, 500, 100]), 3) and ex.clik_gain([500, 500, 100], 3)
    diverging = ex.clik_gain(np.diag([1, -1, 1]), 3)
    assert "your CLIK diverges: the gain matrix must be positive definite" in diverging.message
    assert "symmetric" in ex.clik_gain([[1, 2], [0, 1]], 2).message
