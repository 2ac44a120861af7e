"""Representations of orientation: rotation matrices, Euler angles, angle/axis, unit quaternion (book 2.1–2.6).

Every function broadcasts over leading axes: a stack of angles ``(..., 3)`` gives a stack of rotations
``(..., 3, 3)``. Conventions: ZYZ ``[φ, ϑ, ψ]`` means R_z(φ) R_y'(ϑ) R_z''(ψ); RPY ``[φ, ϑ, ψ]`` means
R_z(φ) R_y(ϑ) R_x(ψ); a unit quaternion is ``[η, ε_x, ε_y, ε_z]``, scalar first.

At a representation singularity a conversion returns one valid solution and warns with
:class:`robmod.errors.RepresentationSingularityWarning`; it never raises and never returns garbage. Input that
is not a rotation (or not finite, or not real) is refused with a ValueError; ``assume_valid=True`` skips that
check (and the warning) for inner loops that already know R is a float array of rotations.
"""

from __future__ import annotations  # signatures show ArrayLike, not numpy's long Union (Shift-Tab help)

import functools

import numpy as np
from numpy.typing import ArrayLike

from ._checks import (ROTATION_TOL, broadcast, choice, describe, matrices, number, numbers, real_array, rotation_defect,
                      rotations, samples, vectors, warn)
from .errors import RepresentationSingularityWarning

#: |sin ϑ| (ZYZ, angle/axis) or |cos ϑ| (RPY) below which a conversion is at its representation singularity.
REPRESENTATION_TOL = 1e-14
#: |‖r‖ − 1| (axis) or |‖Q‖ − 1| (quaternion) beyond which an input is refused as not unit.
UNIT_TOL = 1e-6

_BRANCHES = ("positive", "negative")


def _elementary(a, axis):
    """Elementary rotation about coordinate axis ``axis`` (0, 1, 2) by the float array ``a``, eq. (2.6)–(2.8)."""
    c, s = np.cos(a), np.sin(a)
    R = np.zeros(a.shape + (3, 3))
    i, j = [k for k in range(3) if k != axis]
    R[..., axis, axis] = 1.0
    R[..., i, i] = c
    R[..., j, j] = c
    sign = -1.0 if axis == 1 else 1.0  # R_y has +sin above the diagonal
    R[..., i, j] = -sign * s
    R[..., j, i] = sign * s
    return R


#: The coordinate axes (0 = x, 1 = y, 2 = z) of the three rotations each set of angles [φ, ϑ, ψ] composes:
#: ZYZ Euler angles R_z(φ) R_y'(ϑ) R_z''(ψ), eq. (2.18); Roll–Pitch–Yaw R_z(φ) R_y(ϑ) R_x(ψ), eq. (2.21).
ANGLE_AXES = {"euler_zyz": (2, 1, 2), "rpy": (2, 1, 0)}


def _composed(phi, axes):
    """R_a(φ) R_b(ϑ) R_c(ψ) for angles ``phi`` (..., 3) about the coordinate axes ``axes`` = (a, b, c)."""
    return _elementary(phi[..., 0], axes[0]) @ _elementary(phi[..., 1], axes[1]) @ _elementary(phi[..., 2], axes[2])


def rotx(angle: ArrayLike) -> np.ndarray:
    """R_x(γ), eq. (2.8), for angles of any shape ``(...)`` → ``(..., 3, 3)``; ``rotx(np.pi/2) @ [0, 1, 0]`` is z."""
    return _elementary(numbers(angle, "angle"), 0)


def roty(angle: ArrayLike) -> np.ndarray:
    """R_y(β), eq. (2.7), for angles of any shape ``(...)`` → ``(..., 3, 3)``; ``roty(np.pi/2) @ [0, 0, 1]`` is x."""
    return _elementary(numbers(angle, "angle"), 1)


def rotz(angle: ArrayLike) -> np.ndarray:
    """R_z(α), eq. (2.6), for angles of any shape ``(...)`` → ``(..., 3, 3)``; ``rotz(np.pi/2) @ [1, 0, 0]`` is y."""
    return _elementary(numbers(angle, "angle"), 2)


def random_rotations(size, seed=0) -> np.ndarray:
    """``size`` rotations uniform over SO(3) (normalised Gaussian quaternions): ``(size, 3, 3)``, seeded."""
    shape = samples(size)
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0):
        raise TypeError(f"seed must be an int ≥ 0 (or None); got {describe(seed)}")
    Q = np.random.default_rng(seed).normal(size=shape + (4,))
    return quat_to_rot(Q / np.linalg.norm(Q, axis=-1, keepdims=True))


def skew(w: ArrayLike) -> np.ndarray:
    """Skew-symmetric S(ω) with S(ω) p = ω × p, eq. (3.9); ``(..., 3)`` → ``(..., 3, 3)``."""
    w = vectors(w, 3, "w")
    S = np.zeros(w.shape + (3,))
    S[..., 0, 1], S[..., 0, 2] = -w[..., 2], w[..., 1]
    S[..., 1, 0], S[..., 1, 2] = w[..., 2], -w[..., 0]
    S[..., 2, 0], S[..., 2, 1] = -w[..., 1], w[..., 0]
    return S


def unskew(S: ArrayLike, tol: float = 1e-9) -> np.ndarray:
    """The vector ω of a skew-symmetric S(ω), inverse of :func:`skew`; ``(..., 3, 3)`` → ``(..., 3)``."""
    S = matrices(S, (3, 3), "S")
    tol = number(tol, "tol", positive=True)
    asym = np.abs(S + np.swapaxes(S, -1, -2)).max(initial=0.0)
    if asym > tol:
        raise ValueError(f"S must be skew-symmetric (S + Sᵀ = 0); got max|S + Sᵀ| = {asym:.3g}")
    return np.stack([S[..., 2, 1], S[..., 0, 2], S[..., 1, 0]], axis=-1)


def is_rotation(R: ArrayLike, tol: float = ROTATION_TOL) -> np.ndarray:
    """True where R is a rotation matrix: RᵀR = I and det R = +1 (Sec. 2.2); broadcast over stacks.

    Anything real is asked (a wrong shape, inf or nan is simply not a rotation); a string, None or a complex
    array is refused, since the question does not apply to it.
    """
    R = real_array(R, "R", "an array of shape (..., 3, 3)")
    tol = number(tol, "tol", positive=True)
    if R.ndim < 2 or R.shape[-2:] != (3, 3):
        return np.zeros(R.shape[:-2] if R.ndim >= 2 else (), dtype=bool)
    finite = np.all(np.isfinite(R), axis=(-1, -2))
    defect, det = rotation_defect(np.where(finite[..., None, None], R, 0.0))  # no inf or nan reaches LAPACK
    return finite & (defect <= tol) & (np.abs(det - 1.0) <= tol)


def product(mats, frame: str = "current") -> np.ndarray:
    """Compose a sequence of k × k matrices: ``current`` frame post-multiplies, ``fixed`` frame pre-multiplies."""
    choice(frame, ("current", "fixed"), "frame")
    if isinstance(mats, (str, bytes, dict)) or not hasattr(mats, "__iter__"):
        raise TypeError(f"mats must be a sequence of square matrices; got {describe(mats)}")
    mats = [matrices(M, (None, None), f"mats[{i}]") for i, M in enumerate(mats)]
    if not mats:
        raise ValueError("mats must hold at least one matrix; got none")
    k = mats[0].shape[-1]
    for i, M in enumerate(mats):
        if M.shape[-2:] != (k, k):
            raise ValueError(f"mats[{i}] must be {k} × {k} like mats[0]; got shape {M.shape}")
    broadcast(*((f"mats[{i}]", M) for i, M in enumerate(mats)), core=2)
    mats = mats if frame == "current" else mats[::-1]
    return functools.reduce(np.matmul, mats)


def compose(*Rs: ArrayLike, frame: str = "current") -> np.ndarray:
    """Composition of rotations (Sec. 2.4): R₁R₂… about the current frame, …R₂R₁ about the fixed frame.

    >>> bool(np.allclose(compose(rotz(0.3), rotx(0.2), frame="fixed"), rotx(0.2) @ rotz(0.3)))
    True
    """
    if not Rs:
        raise ValueError("compose needs at least one rotation; got none")
    return product([rotations(R, f"R{i + 1}") for i, R in enumerate(Rs)], frame)


def wrap(angle: ArrayLike) -> np.ndarray:
    """Angles wrapped to (−π, π]: ``wrap(3 * np.pi / 2)`` is −π/2."""
    return np.pi - np.mod(np.pi - numbers(angle, "angle"), 2 * np.pi)


def _warn_singular(mask, what):
    if np.any(mask):
        warn(what, RepresentationSingularityWarning)


def euler_zyz_to_rot(phi: ArrayLike) -> np.ndarray:
    """R(φ) = R_z(φ) R_y'(ϑ) R_z''(ψ) for ZYZ Euler angles ``[φ, ϑ, ψ]``, eq. (2.18).

    Parameters
    ----------
    phi : array_like, shape (..., 3)
        ZYZ Euler angles [φ, ϑ, ψ] [rad].

    Returns
    -------
    ndarray, shape (..., 3, 3)
        The rotation matrices.

    Raises
    ------
    ValueError
        When phi does not have 3 entries in its last axis, or is not finite and real.
    """
    return _composed(vectors(phi, 3, "phi"), ANGLE_AXES["euler_zyz"])


def rot_to_euler_zyz(R: ArrayLike, branch: str = "positive", *, assume_valid: bool = False) -> np.ndarray:
    """ZYZ angles ``[φ, ϑ, ψ]`` of R, eq. (2.19)–(2.20): ϑ ∈ (0, π) (``positive``) or (−π, 0) (``negative``).

    At sin ϑ = 0 only φ ± ψ is determined: returns φ = 0 and warns. Near it, φ + ψ (or φ − ψ) comes from
    the well-conditioned entries, so R is reproduced to round-off.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Rotation matrices.
    branch : {"positive", "negative"}
        The solution with sin ϑ > 0 or the one with sin ϑ < 0.
    assume_valid : bool
        Skip the check that R is a finite float array of rotations, and the warning: for inner loops that
        know R is one and handle the singularity themselves (a CLIK step).

    Returns
    -------
    ndarray, shape (..., 3)
        [φ, ϑ, ψ] [rad], φ and ψ in (−π, π].

    Raises
    ------
    ValueError
        When R is not a rotation matrix (RᵀR = I, det R = +1), or branch is not one of the two.

    Warns
    -----
    RepresentationSingularityWarning
        At sin ϑ = 0.

    >>> rot_to_euler_zyz(euler_zyz_to_rot([0.1, 0.2, 0.3])).round(6)
    array([0.1, 0.2, 0.3])
    """
    choice(branch, _BRANCHES, "branch")
    R = R if assume_valid else rotations(R)
    r = lambda i, j: R[..., i - 1, j - 1]  # noqa: E731 — the book's r_ij
    s = np.hypot(r(1, 3), r(2, 3))
    theta = np.arctan2(s, r(3, 3))
    singular = s < REPRESENTATION_TOL
    phi = np.where(singular, 0.0, np.arctan2(r(2, 3), r(1, 3)))
    plus = np.arctan2(r(2, 1) - r(1, 2), r(1, 1) + r(2, 2))  # φ + ψ: (1 + cos ϑ) factor
    minus = np.arctan2(-(r(2, 1) + r(1, 2)), r(2, 2) - r(1, 1))  # φ − ψ: (1 − cos ϑ) factor
    psi = np.where(r(3, 3) >= 0, plus - phi, phi - minus)
    if branch == "negative":
        shift = np.where(singular, 0.0, np.pi)
        phi, theta, psi = phi + shift, 0.0 - theta, psi + shift
    if not assume_valid:
        _warn_singular(singular, "ZYZ Euler angles at a representation singularity (sin ϑ = 0): only φ ± ψ "
                       "is determined; returning φ = 0")
    return np.stack([_wrapped(phi), theta, _wrapped(psi)], axis=-1)


def _wrapped(angle):
    return np.pi - np.mod(np.pi - angle, 2 * np.pi)  # :func:`wrap` without its check, for computed angles


def rpy_to_rot(phi: ArrayLike) -> np.ndarray:
    """R(φ) = R_z(φ) R_y(ϑ) R_x(ψ) for Roll–Pitch–Yaw angles ``[φ, ϑ, ψ]``, eq. (2.21).

    Parameters
    ----------
    phi : array_like, shape (..., 3)
        RPY angles [φ, ϑ, ψ] [rad]: φ about z, ϑ about y, ψ about x (fixed frame: x first).

    Returns
    -------
    ndarray, shape (..., 3, 3)
        The rotation matrices.

    Raises
    ------
    ValueError
        When phi does not have 3 entries in its last axis, or is not finite and real.
    """
    return _composed(vectors(phi, 3, "phi"), ANGLE_AXES["rpy"])


def rot_to_rpy(R: ArrayLike, branch: str = "positive", *, assume_valid: bool = False) -> np.ndarray:
    """RPY angles ``[φ, ϑ, ψ]`` of R, eq. (2.22)–(2.24): ϑ ∈ (−π/2, π/2) (``positive``) or cos ϑ < 0.

    At cos ϑ = 0 only φ ∓ ψ is determined: returns ψ = 0 and warns.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Rotation matrices.
    branch : {"positive", "negative"}
        The solution with cos ϑ > 0 or the one with cos ϑ < 0.
    assume_valid : bool
        Skip the check that R is a finite float array of rotations, and the warning.

    Returns
    -------
    ndarray, shape (..., 3)
        [φ, ϑ, ψ] [rad], each in (−π, π].

    Raises
    ------
    ValueError
        When R is not a rotation matrix, or branch is not one of the two.

    Warns
    -----
    RepresentationSingularityWarning
        At cos ϑ = 0.

    >>> rot_to_rpy(rpy_to_rot([0.1, 0.2, 0.3])).round(6)
    array([0.1, 0.2, 0.3])
    """
    choice(branch, _BRANCHES, "branch")
    R = R if assume_valid else rotations(R)
    r = lambda i, j: R[..., i - 1, j - 1]  # noqa: E731 — the book's r_ij
    c = np.hypot(r(3, 2), r(3, 3))
    theta = np.arctan2(-r(3, 1), c)
    singular = c < REPRESENTATION_TOL
    psi = np.where(singular, 0.0, np.arctan2(r(3, 2), r(3, 3)))
    minus = np.arctan2(r(1, 2) - r(2, 3), r(2, 2) + r(1, 3))  # ψ − φ: (1 + sin ϑ) factor
    plus = np.arctan2(-(r(1, 2) + r(2, 3)), r(2, 2) - r(1, 3))  # φ + ψ: (1 − sin ϑ) factor
    phi = np.where(-r(3, 1) >= 0, psi - minus, plus - psi)
    if not assume_valid:
        _warn_singular(singular, "RPY angles at a representation singularity (cos ϑ = 0): only φ ∓ ψ is "
                       "determined; returning ψ = 0")
    if branch == "negative":
        shift = np.where(singular, 0.0, np.pi)
        phi, theta, psi = phi + shift, np.where(singular, theta, np.pi - theta), psi + shift
    return np.stack([_wrapped(phi), _wrapped(theta), _wrapped(psi)], axis=-1)


def _unit(x, size, name, what):
    """``x`` as a stack of unit vectors of length ``size``; a ValueError naming the first that is not unit."""
    x = vectors(x, size, name)
    norm = np.linalg.norm(x, axis=-1)
    bad = np.abs(norm - 1.0) > UNIT_TOL
    if np.any(bad):
        i = np.unravel_index(np.argmax(bad), bad.shape) if norm.ndim else ()
        count = int(np.count_nonzero(bad))
        where = f" at index {tuple(int(k) for k in i)}" if norm.ndim else ""
        several = f", the first of {count} that are not unit" if count > 1 else ""
        raise ValueError(f"{name} must be {what}; got norm {float(norm[i]):.6g}{where}{several}")
    return x


def angle_axis_to_rot(theta: ArrayLike, r: ArrayLike) -> np.ndarray:
    """R(ϑ, r) for a rotation by ϑ about the unit axis r, eq. (2.25) (Rodrigues: I + sϑ S + (1 − cϑ) S²).

    Parameters
    ----------
    theta : array_like, shape (...)
        Angles [rad].
    r : array_like, shape (..., 3)
        Unit axes (‖r‖ = 1 within 1e-6), broadcast against theta.

    Returns
    -------
    ndarray, shape (..., 3, 3)
        The rotation matrices.

    Raises
    ------
    ValueError
        When r is not a unit vector, theta or r is not finite and real, or their shapes do not broadcast.
    """
    r = _unit(r, 3, "r", "a unit vector (‖r‖ = 1)")
    theta = numbers(theta, "theta")[..., None]
    broadcast(("theta", theta), ("r", r))
    S = skew(r)
    return np.eye(3) + np.sin(theta[..., None]) * S + (1.0 - np.cos(theta[..., None])) * (S @ S)


def rot_to_angle_axis(R: ArrayLike, *, assume_valid: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """``(ϑ, r)`` of R with ϑ ∈ [0, π] and unit r, eq. (2.27)–(2.28).

    sin ϑ = 0 is handled: at ϑ = 0 any axis will do (returns r = z and warns); at ϑ = π the axis comes
    from R + Rᵀ up to its sign, and the one returned has its largest-magnitude component positive (warns).
    Near π the axis is taken from the symmetric part, not from the vanishing skew part, so it stays accurate.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Rotation matrices.
    assume_valid : bool
        Skip the check that R is a finite float array of rotations, and the warning.

    Returns
    -------
    theta : ndarray, shape (...)
        The angle [rad], in [0, π].
    r : ndarray, shape (..., 3)
        The unit axis.

    Raises
    ------
    ValueError
        When R is not a rotation matrix.

    Warns
    -----
    RepresentationSingularityWarning
        At ϑ = 0 and at ϑ = π.

    >>> theta, r = rot_to_angle_axis(rotz(0.5)); round(float(theta), 6), r
    (0.5, array([0., 0., 1.]))
    """
    R = R if assume_valid else rotations(R)
    v = np.stack([R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0], R[..., 1, 0] - R[..., 0, 1]], -1)
    two_sin = np.linalg.norm(v, axis=-1)
    two_cos = np.trace(R, axis1=-2, axis2=-1) - 1.0
    theta = np.arctan2(two_sin, two_cos)
    with np.errstate(invalid="ignore", divide="ignore"):
        from_skew = v / two_sin[..., None]
        # symmetric part: (R + Rᵀ)/2 − cos ϑ I = (1 − cos ϑ) r rᵀ; its largest column is ∝ r
        B = 0.5 * (R + np.swapaxes(R, -1, -2)) - (0.5 * two_cos)[..., None, None] * np.eye(3)
        k = np.argmax(np.diagonal(B, axis1=-2, axis2=-1), axis=-1)
        col = np.take_along_axis(B, k[..., None, None], axis=-1)[..., 0]
        from_sym = col / np.linalg.norm(col, axis=-1, keepdims=True)
    at_zero = (two_sin < 2 * REPRESENTATION_TOL) & (two_cos > 0)
    at_pi = (two_sin < 2 * REPRESENTATION_TOL) & (two_cos <= 0)
    big = np.argmax(np.abs(from_sym), axis=-1)[..., None]
    largest_positive = np.sign(np.take_along_axis(from_sym, big, -1))  # the convention at ϑ = π
    dot = np.sum(from_sym * v, axis=-1, keepdims=True)  # the sign of r from the skew part, where it has one
    sign = np.where(at_pi[..., None] | (dot == 0), largest_positive, np.sign(dot))
    r = np.where((two_cos >= 0)[..., None], from_skew, sign * from_sym)
    r = np.where(at_zero[..., None], np.array([0.0, 0.0, 1.0]), r)
    if not assume_valid:
        _warn_singular(at_zero, "angle/axis at ϑ = 0 (sin ϑ = 0): the axis is undetermined; returning r = z")
        _warn_singular(at_pi, "angle/axis at ϑ = π (sin ϑ = 0): (π, r) and (π, −r) are the same rotation; "
                       "returning the r whose largest-magnitude component is positive")
    return theta, r


def angle_axis_to_quat(theta: ArrayLike, r: ArrayLike) -> np.ndarray:
    """Unit quaternion [η, ε] = [cos(ϑ/2), sin(ϑ/2) r], eq. (2.30)–(2.31).

    Parameters
    ----------
    theta : array_like, shape (...)
        Angles [rad].
    r : array_like, shape (..., 3)
        Unit axes, broadcast against theta.

    Returns
    -------
    ndarray, shape (..., 4)
        [η, ε_x, ε_y, ε_z].

    Raises
    ------
    ValueError
        When r is not a unit vector, theta or r is not finite and real, or their shapes do not broadcast.
    """
    r = _unit(r, 3, "r", "a unit vector (‖r‖ = 1)")
    half = numbers(theta, "theta")[..., None] / 2.0
    batch = broadcast(("theta", half), ("r", r))
    eta, eps = np.broadcast_to(np.cos(half), batch + (1,)), np.broadcast_to(np.sin(half) * r, batch + (3,))
    return np.concatenate([eta, eps], axis=-1)


def _unit_quat(Q, name="Q"):
    return _unit(Q, 4, name, "a unit quaternion [η, ε_x, ε_y, ε_z] with η² + εᵀε = 1")


def quat_to_rot(Q: ArrayLike) -> np.ndarray:
    """R(η, ε) of a unit quaternion ``[η, ε_x, ε_y, ε_z]``, eq. (2.33).

    Parameters
    ----------
    Q : array_like, shape (..., 4)
        Unit quaternions [η, ε_x, ε_y, ε_z] (norm 1 within 1e-6), scalar first.

    Returns
    -------
    ndarray, shape (..., 3, 3)
        The rotation matrices.

    Raises
    ------
    ValueError
        When Q is not a unit quaternion, or not finite and real.
    """
    Q = _unit_quat(Q)
    eta, e = Q[..., 0], Q[..., 1:]
    S = skew(e)
    return ((2 * eta**2 - 1)[..., None, None] * np.eye(3) + 2 * e[..., :, None] * e[..., None, :]
            + 2 * eta[..., None, None] * S)


def rot_to_quat(R: ArrayLike, *, assume_valid: bool = False) -> np.ndarray:
    """Unit quaternion ``[η, ε_x, ε_y, ε_z]`` of R with η ≥ 0, eq. (2.34)–(2.35), robust for every R.

    The slide's formula takes the signs of ε from sgn(r32 − r23), …, which vanish at ϑ = π and give a
    zero ε there; this computes the largest of |η|, |ε_i| from the diagonal and the rest from the
    off-diagonal sums and differences (Shepperd), so it agrees with the slide where the slide is defined.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Rotation matrices.
    assume_valid : bool
        Skip the check that R is a finite float array of rotations (for inner loops that know it is).

    Returns
    -------
    ndarray, shape (..., 4)
        [η, ε_x, ε_y, ε_z] with η ≥ 0.

    Raises
    ------
    ValueError
        When R is not a rotation matrix.

    >>> rot_to_quat(rotx(np.pi)).round(6)
    array([0., 1., 0., 0.])
    """
    R = R if assume_valid else rotations(R)
    r = lambda i, j: R[..., i - 1, j - 1]  # noqa: E731 — the book's r_ij
    tr = r(1, 1) + r(2, 2) + r(3, 3)
    squares = np.stack([1 + tr, 1 + 2 * r(1, 1) - tr, 1 + 2 * r(2, 2) - tr, 1 + 2 * r(3, 3) - tr], -1)
    d32, d13, d21 = r(3, 2) - r(2, 3), r(1, 3) - r(3, 1), r(2, 1) - r(1, 2)
    s12, s13, s23 = r(1, 2) + r(2, 1), r(1, 3) + r(3, 1), r(2, 3) + r(3, 2)
    # row k: 4·q_k·q, computed from the entries that stay well-conditioned when q_k is the largest
    rows = np.stack([
        np.stack([squares[..., 0], d32, d13, d21], -1),
        np.stack([d32, squares[..., 1], s12, s13], -1),
        np.stack([d13, s12, squares[..., 2], s23], -1),
        np.stack([d21, s13, s23, squares[..., 3]], -1),
    ], -2)
    k = np.argmax(squares, axis=-1)
    Q = np.take_along_axis(rows, k[..., None, None], axis=-2)[..., 0, :]
    Q = Q / np.linalg.norm(Q, axis=-1, keepdims=True)
    return np.where(Q[..., :1] < 0, -Q, Q)


def quat_mul(Q1: ArrayLike, Q2: ArrayLike) -> np.ndarray:
    """Quaternion product Q₁ ∗ Q₂ = {η₁η₂ − ε₁ᵀε₂, η₁ε₂ + η₂ε₁ + ε₁ × ε₂}, eq. (2.37); R(Q₁∗Q₂) = R₁R₂.

    Parameters
    ----------
    Q1, Q2 : array_like, shape (..., 4)
        Unit quaternions [η, ε], broadcast against each other.

    Returns
    -------
    ndarray, shape (..., 4)
        The unit quaternion of R₁R₂.

    Raises
    ------
    ValueError
        When Q1 or Q2 is not a unit quaternion, or their shapes do not broadcast.
    """
    Q1, Q2 = _unit_quat(Q1, "Q1"), _unit_quat(Q2, "Q2")
    broadcast(("Q1", Q1), ("Q2", Q2))
    eta1, e1, eta2, e2 = Q1[..., :1], Q1[..., 1:], Q2[..., :1], Q2[..., 1:]
    eta = eta1 * eta2 - np.sum(e1 * e2, axis=-1, keepdims=True)
    return np.concatenate([eta, eta1 * e2 + eta2 * e1 + np.cross(e1, e2)], axis=-1)


def quat_inv(Q: ArrayLike) -> np.ndarray:
    """Inverse (conjugate) of a unit quaternion, Q⁻¹ = {η, −ε}, eq. (2.36): the quaternion of Rᵀ.

    Parameters
    ----------
    Q : array_like, shape (..., 4)
        Unit quaternions [η, ε].

    Returns
    -------
    ndarray, shape (..., 4)
        [η, −ε].

    Raises
    ------
    ValueError
        When Q is not a unit quaternion.
    """
    Q = _unit_quat(Q)
    return Q * np.array([1.0, -1.0, -1.0, -1.0])
