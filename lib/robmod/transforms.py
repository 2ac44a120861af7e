"""Homogeneous transformations (book 2.7): build from (R, p), invert through Rᵀ, apply to points, compose.

>>> import numpy as np
>>> from robmod import orientation as ori, transforms as tf
>>> A = tf.homogeneous(ori.rotz(np.pi / 2), [1, 0, 0])
>>> tf.apply(A, [1, 0, 0]).round(6)
array([1., 1., 0.])
"""

import numpy as np

from ._checks import broadcast, matrices, rotations, vectors
from .orientation import product


def homogeneous(R=None, p=None):
    """A = [[R, p], [0ᵀ, 1]], eq. (2.42); R defaults to I, p to 0; broadcasts ``(..., 3, 3)`` with ``(..., 3)``."""
    R = np.eye(3) if R is None else rotations(R)
    p = np.zeros(3) if p is None else vectors(p, 3, "p")
    batch = broadcast(("R", R[..., 0]), ("p", p))
    A = np.zeros(batch + (4, 4))
    A[..., :3, :3] = R
    A[..., :3, 3] = p
    A[..., 3, 3] = 1.0
    return A


def check(A, name="A"):
    """``A`` as a finite float ``(..., 4, 4)`` homogeneous transformation; a ValueError naming ``name`` if not."""
    A = matrices(A, (4, 4), name)
    bottom = A[..., 3, :]
    if np.any(np.abs(bottom - [0.0, 0.0, 0.0, 1.0]) > 1e-9):
        raise ValueError(f"{name} must be a homogeneous transformation with last row [0, 0, 0, 1]; got "
                         f"{np.reshape(bottom, (-1, 4))[0].tolist()}")
    rotations(A[..., :3, :3], f"the rotation part of {name}")
    return A


def inverse(A):
    """A⁻¹ = [[Rᵀ, −Rᵀp], [0ᵀ, 1]], eq. (2.45): not Aᵀ, and computed without a general inverse."""
    A = check(A)
    Rt = np.swapaxes(A[..., :3, :3], -1, -2)
    return homogeneous(Rt, -(Rt @ A[..., :3, 3:])[..., 0])


def apply(A, points):
    """p⁰ = R p¹ + o, eq. (2.40): transform points ``(..., 3)`` by A ``(..., 4, 4)`` (homogeneous p̃⁰ = A p̃¹)."""
    A = check(A)
    points = vectors(points, 3, "points")
    broadcast(("A", A[..., 0]), ("points", points))
    return (A[..., :3, :3] @ points[..., None])[..., 0] + A[..., :3, 3]


def compose(*As, frame="current"):
    """A₁A₂… (current frame) or …A₂A₁ (fixed frame), the sequence of transformations of eq. (2.46)."""
    if not As:
        raise ValueError("compose needs at least one transformation; got none")
    return product([check(A, f"A{i + 1}") for i, A in enumerate(As)], frame)
