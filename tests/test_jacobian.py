"""The geometric Jacobian (book 3.1): finite differences, batching, frames, sympy, and the slides' closed forms."""

import numpy as np
import pytest
import sympy as sp
from hypothesis import given
from strategies import configurations

from robmod import orientation as ori
from robmod import differential as dk
from robmod import robots, symbolic

ARMS = {name: robots.load(name) for name in robots.names()}


@pytest.mark.parametrize("name", sorted(ARMS))
def test_jacobian_matches_finite_differences(name):
    arm = ARMS[name]
    for q in arm.random_q(10, seed=11):
        assert np.allclose(arm.jacobian(q), dk.numerical_jacobian(arm, q), atol=1e-8)


@pytest.mark.parametrize("name", ["anthropomorphic", "puma560", "stanford"])
def test_jacobian_near_singular_configurations(name):
    """Where J loses rank the formula is still exact (no division anywhere)."""
    arm = ARMS[name]
    for q in arm.random_q(5, seed=3):
        q[2 if name != "stanford" else 4] = 1e-9  # elbow (wrist for Stanford) at the singularity
        assert np.allclose(arm.jacobian(q), dk.numerical_jacobian(arm, q), atol=1e-8)


@pytest.mark.parametrize("name", sorted(ARMS))
def test_batched_equals_looped(name):
    arm = ARMS[name]
    q = arm.random_q((3, 4), seed=2)
    J = arm.jacobian(q)
    assert J.shape == (3, 4, 6, arm.n)
    assert all(np.allclose(J[i, j], arm.jacobian(q[i, j])) for i in range(3) for j in range(4))


@given(configurations(ARMS["anthropomorphic_spherical_wrist"]))
def test_jacobian_in_another_frame(q):
    arm = ARMS["anthropomorphic_spherical_wrist"]
    J, R = arm.jacobian(q), arm.fkine(q)[:3, :3]
    Je = arm.jacobian(q, frame="end_effector")
    assert np.allclose(Je[:3], R.T @ J[:3]) and np.allclose(Je[3:], R.T @ J[3:])
    Ru = ori.rotz(0.4)
    assert np.allclose(arm.jacobian(q, frame=Ru)[3:], Ru.T @ J[3:])


def test_bad_frame_is_refused():
    arm = ARMS["two_link_planar"]
    with pytest.raises(ValueError, match="frame must be one of 'base', 'end_effector'"):
        arm.jacobian([0, 0], frame="world")
    with pytest.raises(ValueError, match="frame must be a rotation matrix"):
        arm.jacobian([0, 0], frame=np.eye(3) * 2)


@pytest.mark.parametrize("name", ["two_link_planar", "anthropomorphic", "spherical", "spherical_wrist", "stanford"])
def test_symbolic_jacobian_equals_numeric(name):
    arm = ARMS[name]
    J = symbolic.jacobian(arm)
    for q in arm.random_q(3, seed=4):
        assert np.allclose(symbolic.numeric(J, arm, q), arm.jacobian(q), atol=1e-12)


# the slides' shorthand: c_1 = cos ϑ1, s_23 = sin(ϑ2 + ϑ3), and the parameters a_1, d_6, ...
c1, s1, c2, s2, c3, s3, c4, s4, c5, s5 = sp.symbols("c_1 s_1 c_2 s_2 c_3 s_3 c_4 s_4 c_5 s_5", real=True)
c12, s12, c23, s23 = sp.symbols("c_12 s_12 c_23 s_23", real=True)
a1, a2, a3, d2, d3, d6 = sp.symbols("a_1 a_2 a_3 d_2 d_3 d_6", real=True)


def test_two_link_planar_jacobian_is_the_slide():
    slide = sp.Matrix([[-a1 * s1 - a2 * s12, -a2 * s12], [a1 * c1 + a2 * c12, a2 * c12],
                       [0, 0], [0, 0], [0, 0], [1, 1]])
    assert symbolic.equal(symbolic.jacobian(ARMS["two_link_planar"]), slide)


def test_spherical_manipulator_jacobian_is_the_slide():
    slide = sp.Matrix([[-d2 * c1 - d3 * s1 * s2, d3 * c1 * c2, c1 * s2],
                       [-d2 * s1 + d3 * c1 * s2, d3 * s1 * c2, s1 * s2],
                       [0, -d3 * s2, c2], [0, -s1, 0], [0, c1, 0], [1, 0, 0]])
    assert symbolic.equal(symbolic.jacobian(ARMS["spherical"]), slide)


def test_spherical_wrist_jacobian_is_the_slide():
    slide = sp.Matrix([[-d6 * s4 * s5, d6 * c4 * c5, 0], [d6 * c4 * s5, d6 * c5 * s4, 0], [0, -d6 * s5, 0],
                       [0, -s4, c4 * s5], [0, c4, s4 * s5], [1, 0, c5]])
    assert symbolic.equal(symbolic.jacobian(ARMS["spherical_wrist"]), slide)


def test_anthropomorphic_position_determinant_is_the_slide():
    J = symbolic.jacobian(ARMS["anthropomorphic"])[:3, :]
    assert symbolic.equal(sp.Matrix([J.det()]), sp.Matrix([-a2 * a3 * s3 * (a2 * c2 + a3 * c23)]))


def test_two_link_determinant_is_a1_a2_s2():
    J = symbolic.jacobian(ARMS["two_link_planar"])[:2, :]
    assert symbolic.equal(sp.Matrix([J.det()]), sp.Matrix([a1 * a2 * s2]))
