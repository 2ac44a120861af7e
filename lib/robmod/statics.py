"""Statics (book 3.8–3.9): joint torques balancing an end-effector wrench, kineto-statics duality, force ellipsoid.

>>> from robmod import robots, statics
>>> arm = robots.load("two_link_planar")
>>> statics.joint_torques(arm.jacobian([0.0, np.pi / 2])[:2], [0.0, 1.0]).round(6)   # link 2 along the force
array([1., 0.])
"""

from __future__ import annotations  # signatures show ArrayLike, not numpy's long Union (Shift-Tab help)

import numpy as np
from numpy.typing import ArrayLike

from . import differential as dk
from ._checks import broadcast, magnitude, number, vectors


def _jacobian(J):
    """J as a finite real (..., m, n) array whose entries an SVD can take (checked before any LAPACK call)."""
    return magnitude(dk.jacobian_matrix(J), "J")


def joint_torques(J: ArrayLike, gamma: ArrayLike) -> np.ndarray:
    """τ = Jᵀ(q) γ_e, eq. (3.99): the joint torques that balance the end-effector wrench γ_e; batched.

    Parameters
    ----------
    J : array_like, shape (..., m, n)
        The Jacobian (or the rows of it for the task: e.g. ``J[:2]`` for a planar force).
    gamma : array_like, shape (..., m)
        The wrench γ_e [N, N m] exerted by the end-effector on the environment, in J's rows.

    Returns
    -------
    ndarray, shape (..., n)
        The joint torques τ [N m, N].

    Raises
    ------
    ValueError
        When J or gamma is not finite and real, their shapes do not match, or their batches do not broadcast.
    """
    J = _jacobian(J)
    gamma = vectors(gamma, J.shape[-2], "γ", f"γ must have {J.shape[-2]} components to match J of shape {J.shape}; "
                                            "got shape {shape}")
    broadcast(("J", J[..., 0]), ("γ", gamma))
    return (np.swapaxes(J, -1, -2) @ gamma[..., None])[..., 0]


def unbalanced_forces(J: ArrayLike, tol: float = dk.RANK_TOL) -> np.ndarray:
    """A basis of N(Jᵀ): the end-effector forces that need no balancing joint torque (Sec. 3.8.1).

    Parameters
    ----------
    J : array_like, shape (m, n)
        One Jacobian.
    tol : float
        Singular values below ``tol`` × max(σ₁, 1) count as zero.

    Returns
    -------
    ndarray, shape (m, m − ϱ)
        Orthonormal columns spanning N(Jᵀ) (none when J has full row rank).

    Raises
    ------
    ValueError
        When J is not one finite real matrix, or tol is not positive.
    """
    J = _jacobian(J)
    if J.ndim != 2:
        raise ValueError(f"J must be one matrix of shape (m, n); got shape {J.shape}")
    return dk.null_space(J.T, number(tol, "tol", positive=True))


def force_ellipsoid(J: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Axes of the force ellipsoid γᵀ(J Jᵀ)γ = 1 (Sec. 3.9): the velocity ellipsoid's directions, lengths 1/σ.

    The one force ellipsoid of the library (``plot.velocity_ellipse(..., force=True)`` draws it). Where σ = 0
    (a singular direction) the length is ∞: a force along it costs no torque at all.

    Parameters
    ----------
    J : array_like, shape (..., m, n)
        The Jacobian (its task rows).

    Returns
    -------
    U : ndarray, shape (..., m, min(m, n))
        The directions of the axes, as columns.
    lengths : ndarray, shape (..., min(m, n))
        1/σ_i [N per N m], ∞ where σ_i ≤ RANK_TOL × max(σ₁, 1).

    Raises
    ------
    ValueError
        When J is not finite and real, or has entries beyond 1e150 (checked before any SVD).

    >>> U, lengths = force_ellipsoid(np.diag([2.0, 0.5]))
    >>> lengths
    array([0.5, 2. ])
    """
    U, s = dk.velocity_ellipsoid(_jacobian(J))
    zero = s <= dk.RANK_TOL * np.maximum(s[..., :1], 1.0)  # a singular direction: any force there costs no torque
    return U, np.where(zero, np.inf, 1.0 / np.where(zero, 1.0, s))
