"""Statics (book 3.8–3.9): joint torques balancing an end-effector wrench, kineto-statics duality, force ellipsoid.

>>> from robmod import robots, statics
>>> arm = robots.load("two_link_planar")
>>> statics.joint_torques(arm.jacobian([0.0, np.pi / 2])[:2], [0.0, 1.0]).round(6)   # link 2 along the force
array([1., 0.])
"""

import numpy as np

from . import differential as dk


def joint_torques(J, gamma):
    """τ = Jᵀ(q) γ_e, eq. (3.99): the joint torques that balance the end-effector wrench γ_e; batched."""
    J = np.asarray(J, dtype=float)
    gamma = np.asarray(gamma, dtype=float)
    if gamma.shape[-1] != J.shape[-2]:
        raise ValueError(f"γ must have {J.shape[-2]} components to match J of shape {J.shape}; got {gamma.shape}")
    return (np.swapaxes(J, -1, -2) @ gamma[..., None])[..., 0]


def unbalanced_forces(J, tol=dk.RANK_TOL):
    """A basis of N(Jᵀ): the end-effector forces that need no balancing joint torque (Sec. 3.8.1)."""
    return dk.null_space(np.swapaxes(np.asarray(J, dtype=float), -1, -2), tol)


def force_ellipsoid(J):
    """Axes of the force ellipsoid γᵀ(J Jᵀ)γ = 1 (Sec. 3.9): the velocity ellipsoid axes, lengths 1/σ (∞ at σ = 0)."""
    U, s = dk.velocity_ellipsoid(J)
    zero = s <= dk.RANK_TOL * np.maximum(s[..., :1], 1.0)  # a singular direction: any force there costs no torque
    return U, np.where(zero, np.inf, 1.0 / np.where(zero, 1.0, s))
