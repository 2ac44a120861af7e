"""statics: τ = Jᵀγ by virtual work, forces in N(Jᵀ), the force ellipsoid dual to the velocity ellipsoid."""

import numpy as np
import pytest
from hypothesis import given
from strategies import configurations

from robmod import differential as dk
from robmod import robots, statics

TWO = robots.load("two_link_planar")
ANTHRO = robots.load("anthropomorphic")


@given(configurations(ANTHRO))
def test_virtual_work_balances(q):
    """δW_τ = τᵀ δq equals δW_γ = γᵀ J δq for every virtual displacement."""
    J = ANTHRO.jacobian(q)
    gamma = np.array([1.0, -2.0, 0.5, 0.1, 0.2, -0.3])
    tau = statics.joint_torques(J, gamma)
    for dq in np.eye(3):
        assert np.isclose(tau @ dq, gamma @ J @ dq)


def test_joint_torques_batched_and_checked():
    q = TWO.random_q(7, seed=1)
    J = TWO.jacobian(q)[:, :2]
    tau = statics.joint_torques(J, [0.0, 1.0])
    assert tau.shape == (7, 2) and np.allclose(tau[3], J[3].T @ [0.0, 1.0])
    with pytest.raises(ValueError, match="γ must have 2 components"):
        statics.joint_torques(J, [1.0, 2.0, 3.0])


def test_forces_needing_no_torque_at_a_singular_posture():
    J = TWO.jacobian([0.3, 0.0])[:2]  # stretched arm
    N = statics.unbalanced_forces(J)
    assert N.shape == (2, 1)
    assert np.allclose(statics.joint_torques(J, N[:, 0]), 0.0)
    assert np.allclose(abs(N[:, 0] @ [np.cos(0.3), np.sin(0.3)]), 1.0)  # along the arm
    assert statics.unbalanced_forces(TWO.jacobian([0.3, 0.8])[:2]).shape == (2, 0)


def test_duality_of_the_spaces():
    """N(J) ≡ R⊥(Jᵀ) and R(J) ≡ N⊥(Jᵀ), on the redundant three-link arm."""
    J = dk.task_jacobian(robots.load("three_link_planar").jacobian([0.2, 0.5, -0.7]), "planar_position")
    assert np.allclose(dk.null_space(J).T @ dk.range_space(J.T), 0.0)
    assert dk.null_space(J.T).shape[1] == 0 and dk.range_space(J).shape[1] == 2


def test_force_ellipsoid_is_the_dual_of_the_velocity_ellipsoid():
    J = TWO.jacobian([0.3, 0.9])[:2]
    Uv, sv = dk.velocity_ellipsoid(J)
    Uf, sf = statics.force_ellipsoid(J)
    assert np.allclose(Uf, Uv) and np.allclose(sf * sv, 1.0)
    assert np.isinf(statics.force_ellipsoid(TWO.jacobian([0.3, 0.0])[:2])[1][-1])


@pytest.mark.parametrize("J, gamma, error, message", [
    (np.eye(2), [np.nan, 1.0], ValueError, "γ must be finite"),
    (np.array([[np.nan, 0.0], [0.0, 1.0]]), [1.0, 1.0], ValueError, "J must be finite"),
    (np.eye(2), [1.0 + 1j, 1.0], ValueError, "γ must be real"),
    (np.eye(2) * 1j, [1.0, 1.0], ValueError, "J must be real"),
    (np.eye(2), "up", TypeError, "γ must be"),
    (None, [1.0, 1.0], TypeError, "J must be"),
    (np.eye(2)[None].repeat(3, 0), np.ones((2, 2)), ValueError, r"batch.*J \(3, 2\), γ \(2, 2\)"),
])
def test_nan_is_refused_by_joint_torques(J, gamma, error, message):
    """Item 8: a nan in γ (or J) passed through to τ; complex values lost their imaginary part."""
    with pytest.raises(error, match=message):
        statics.joint_torques(J, gamma)


@pytest.mark.parametrize("fn", [statics.unbalanced_forces, statics.force_ellipsoid])
def test_an_inf_jacobian_is_refused_before_the_svd(fn):
    """An inf in an SVD can hang LAPACK for good (3 × 6 here does); the check comes first."""
    J = np.ones((3, 6))
    J[0, 1] = np.inf
    with pytest.raises(ValueError, match="J must be finite"):
        fn(J)


def test_plot_draws_the_one_force_ellipsoid(monkeypatch):
    """Issue 12: the force ellipsoid was computed twice (statics and plot); plot now draws statics'."""
    from robmod import plot

    calls = []
    original = statics.force_ellipsoid
    monkeypatch.setattr(statics, "force_ellipsoid", lambda J: calls.append(J) or original(J))
    plot.velocity_ellipse(TWO, [0.3, 0.9], force=True)
    plot.velocity_ellipse(TWO, [0.3, 0.0], force=True)  # a singular direction: drawn to the edge
    plot.velocity_ellipse(TWO, [0.3, 0.9])
    assert len(calls) == 2
