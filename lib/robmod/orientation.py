"""Representations of orientation: rotation matrices, Euler angles, angle/axis, unit quaternion (book 2.1–2.6).

Every function broadcasts over leading axes: a stack of angles ``(..., 3)`` gives a stack of rotations
``(..., 3, 3)``. Conventions: ZYZ ``[φ, ϑ, ψ]`` means R_z(φ) R_y'(ϑ) R_z''(ψ); RPY ``[φ, ϑ, ψ]`` means
R_z(φ) R_y(ϑ) R_x(ψ); a unit quaternion is ``[η, ε_x, ε_y, ε_z]``, scalar first.

At a representation singularity a conversion returns one valid solution and warns with
:class:`robmod.errors.RepresentationSingularityWarning`; it never raises and never returns garbage.
"""

import functools

import numpy as np

from ._checks import ROTATION_TOL, choice, matrices, rotation_defect, rotations, vectors, warn
from .errors import RepresentationSingularityWarning

#: |sin ϑ| (ZYZ, angle/axis) or |cos ϑ| (RPY) below which a conversion is treated as singular.
SINGULAR_TOL = 1e-14

_BRANCHES = ("positive", "negative")


def _elementary(angle, axis):
    """Elementary rotation about coordinate axis ``axis`` (0, 1, 2) by ``angle``, broadcast (eq. 2.6–2.8)."""
    a = np.asarray(angle, dtype=float)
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


def rotx(angle):
    """R_x(γ), eq. (2.8); ``rotx(np.pi/2) @ [0, 1, 0]`` gives ``[0, 0, 1]``."""
    return _elementary(angle, 0)


def roty(angle):
    """R_y(β), eq. (2.7); ``roty(np.pi/2) @ [0, 0, 1]`` gives ``[1, 0, 0]``."""
    return _elementary(angle, 1)


def rotz(angle):
    """R_z(α), eq. (2.6); ``rotz(np.pi/2) @ [1, 0, 0]`` gives ``[0, 1, 0]``."""
    return _elementary(angle, 2)


def random_rotations(size, seed=0):
    """``size`` rotations uniform over SO(3) (normalised Gaussian quaternions): ``(size, 3, 3)``, seeded."""
    Q = np.random.default_rng(seed).normal(size=tuple(np.atleast_1d(size)) + (4,))
    return quat_to_rot(Q / np.linalg.norm(Q, axis=-1, keepdims=True))


def skew(w):
    """Skew-symmetric S(ω) with S(ω) p = ω × p, eq. (3.9); ``(..., 3)`` → ``(..., 3, 3)``."""
    w = vectors(w, 3, "w")
    S = np.zeros(w.shape + (3,))
    S[..., 0, 1], S[..., 0, 2] = -w[..., 2], w[..., 1]
    S[..., 1, 0], S[..., 1, 2] = w[..., 2], -w[..., 0]
    S[..., 2, 0], S[..., 2, 1] = -w[..., 1], w[..., 0]
    return S


def unskew(S, tol=1e-9):
    """The vector ω of a skew-symmetric S(ω), inverse of :func:`skew`; ``(..., 3, 3)`` → ``(..., 3)``."""
    S = matrices(S, (3, 3), "S")
    asym = np.abs(S + np.swapaxes(S, -1, -2)).max()
    if asym > tol:
        raise ValueError(f"S must be skew-symmetric (S + Sᵀ = 0); got max|S + Sᵀ| = {asym:.3g}")
    return np.stack([S[..., 2, 1], S[..., 0, 2], S[..., 1, 0]], axis=-1)


def is_rotation(R, tol=ROTATION_TOL):
    """True where R is a rotation matrix: RᵀR = I and det R = +1 (Sec. 2.2); broadcast over stacks."""
    R = np.asarray(R, dtype=float)
    if R.ndim < 2 or R.shape[-2:] != (3, 3):
        return np.zeros(R.shape[:-2] if R.ndim >= 2 else (), dtype=bool)
    defect, det = rotation_defect(R)
    return (defect <= tol) & (np.abs(det - 1.0) <= tol)


def product(mats, frame="current"):
    """Compose a sequence of matrices: ``current`` frame post-multiplies, ``fixed`` frame pre-multiplies."""
    choice(frame, ("current", "fixed"), "frame")
    mats = list(mats) if frame == "current" else list(mats)[::-1]
    return functools.reduce(np.matmul, mats)


def compose(*Rs, frame="current"):
    """Composition of rotations (Sec. 2.4): R₁R₂… about the current frame, …R₂R₁ about the fixed frame.

    >>> bool(np.allclose(compose(rotz(0.3), rotx(0.2), frame="fixed"), rotx(0.2) @ rotz(0.3)))
    True
    """
    if not Rs:
        raise ValueError("compose needs at least one rotation; got none")
    return product([rotations(R, f"R{i + 1}") for i, R in enumerate(Rs)], frame)


def wrap(angle):
    """Angles wrapped to (−π, π]: ``wrap(3 * np.pi / 2)`` is −π/2."""
    return np.pi - np.mod(np.pi - np.asarray(angle, dtype=float), 2 * np.pi)


def _warn_singular(mask, what):
    if np.any(mask):
        warn(what, RepresentationSingularityWarning)


def euler_zyz_to_rot(phi):
    """R(φ) = R_z(φ) R_y'(ϑ) R_z''(ψ) for ZYZ Euler angles ``[φ, ϑ, ψ]``, eq. (2.18)."""
    phi = vectors(phi, 3, "phi")
    return rotz(phi[..., 0]) @ roty(phi[..., 1]) @ rotz(phi[..., 2])


def rot_to_euler_zyz(R, branch="positive"):
    """ZYZ angles ``[φ, ϑ, ψ]`` of R, eq. (2.19)–(2.20): ϑ ∈ (0, π) (``positive``) or (−π, 0) (``negative``).

    At sin ϑ = 0 only φ ± ψ is determined: returns φ = 0 and warns. Near it, φ + ψ (or φ − ψ) comes from
    the well-conditioned entries, so R is reproduced to round-off.

    >>> rot_to_euler_zyz(euler_zyz_to_rot([0.1, 0.2, 0.3])).round(6)
    array([0.1, 0.2, 0.3])
    """
    R = rotations(R)
    choice(branch, _BRANCHES, "branch")
    phi, singular = zyz_unchecked(R, branch)
    _warn_singular(singular, "ZYZ Euler angles at a representation singularity (sin ϑ = 0): only φ ± ψ "
                   "is determined; returning φ = 0")
    return phi


def zyz_unchecked(R, branch="positive"):
    """The computation of :func:`rot_to_euler_zyz` without input checks or warnings: (angles, singular mask).

    For inner loops that already know R is a rotation (a CLIK step); everything else uses rot_to_euler_zyz.
    """
    r = lambda i, j: R[..., i - 1, j - 1]  # noqa: E731 — the book's r_ij
    s = np.hypot(r(1, 3), r(2, 3))
    theta = np.arctan2(s, r(3, 3))
    singular = s < SINGULAR_TOL
    phi = np.where(singular, 0.0, np.arctan2(r(2, 3), r(1, 3)))
    plus = np.arctan2(r(2, 1) - r(1, 2), r(1, 1) + r(2, 2))  # φ + ψ: (1 + cos ϑ) factor
    minus = np.arctan2(-(r(2, 1) + r(1, 2)), r(2, 2) - r(1, 1))  # φ − ψ: (1 − cos ϑ) factor
    psi = np.where(r(3, 3) >= 0, plus - phi, phi - minus)
    if branch == "negative":
        shift = np.where(singular, 0.0, np.pi)
        phi, theta, psi = phi + shift, 0.0 - theta, psi + shift
    return np.stack([wrap(phi), theta, wrap(psi)], axis=-1), singular


def rpy_to_rot(phi):
    """R(φ) = R_z(φ) R_y(ϑ) R_x(ψ) for Roll–Pitch–Yaw angles ``[φ, ϑ, ψ]``, eq. (2.21)."""
    phi = vectors(phi, 3, "phi")
    return rotz(phi[..., 0]) @ roty(phi[..., 1]) @ rotx(phi[..., 2])


def rot_to_rpy(R, branch="positive"):
    """RPY angles ``[φ, ϑ, ψ]`` of R, eq. (2.22)–(2.24): ϑ ∈ (−π/2, π/2) (``positive``) or cos ϑ < 0.

    At cos ϑ = 0 only φ ∓ ψ is determined: returns ψ = 0 and warns.

    >>> rot_to_rpy(rpy_to_rot([0.1, 0.2, 0.3])).round(6)
    array([0.1, 0.2, 0.3])
    """
    R = rotations(R)
    choice(branch, _BRANCHES, "branch")
    r = lambda i, j: R[..., i - 1, j - 1]  # noqa: E731 — the book's r_ij
    c = np.hypot(r(3, 2), r(3, 3))
    theta = np.arctan2(-r(3, 1), c)
    singular = c < SINGULAR_TOL
    psi = np.where(singular, 0.0, np.arctan2(r(3, 2), r(3, 3)))
    minus = np.arctan2(r(1, 2) - r(2, 3), r(2, 2) + r(1, 3))  # ψ − φ: (1 + sin ϑ) factor
    plus = np.arctan2(-(r(1, 2) + r(2, 3)), r(2, 2) - r(1, 3))  # φ + ψ: (1 − sin ϑ) factor
    phi = np.where(-r(3, 1) >= 0, psi - minus, plus - psi)
    _warn_singular(singular, "RPY angles at a representation singularity (cos ϑ = 0): only φ ∓ ψ is "
                   "determined; returning ψ = 0")
    if branch == "negative":
        shift = np.where(singular, 0.0, np.pi)
        phi, theta, psi = phi + shift, np.where(singular, theta, np.pi - theta), psi + shift
    return np.stack([wrap(phi), wrap(theta), wrap(psi)], axis=-1)


def _unit_axis(r):
    r = vectors(r, 3, "r")
    norm = np.linalg.norm(r, axis=-1)
    if np.any(np.abs(norm - 1.0) > 1e-6):
        raise ValueError(f"r must be a unit vector (‖r‖ = 1); got ‖r‖ = {np.ravel(norm)[0]:.6g}"
                         + (" (first of several)" if norm.ndim else ""))
    return r


def angle_axis_to_rot(theta, r):
    """R(ϑ, r) for a rotation by ϑ about the unit axis r, eq. (2.25) (Rodrigues: I + sϑ S + (1 − cϑ) S²)."""
    r = _unit_axis(r)
    theta = np.asarray(theta, dtype=float)[..., None, None]
    S = skew(r)
    return np.eye(3) + np.sin(theta) * S + (1.0 - np.cos(theta)) * (S @ S)


def rot_to_angle_axis(R):
    """``(ϑ, r)`` of R with ϑ ∈ [0, π] and unit r, eq. (2.27)–(2.28).

    sin ϑ = 0 is handled: at ϑ = 0 any axis will do (returns r = z and warns); at ϑ = π the axis comes
    from R + Rᵀ up to its sign (warns). Near π the axis is taken from the symmetric part, not from the
    vanishing skew part, so it stays accurate.

    >>> theta, r = rot_to_angle_axis(rotz(0.5)); round(float(theta), 6), r
    (0.5, array([0., 0., 1.]))
    """
    R = rotations(R)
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
    dot = np.sum(from_sym * v, axis=-1, keepdims=True)
    big = np.argmax(np.abs(from_sym), axis=-1)[..., None]
    sign = np.where(np.abs(dot) > 0, np.sign(dot), np.sign(np.take_along_axis(from_sym, big, -1)))
    at_zero = (two_sin < 2 * SINGULAR_TOL) & (two_cos > 0)
    at_pi = (two_sin < 2 * SINGULAR_TOL) & (two_cos <= 0)
    r = np.where((two_cos >= 0)[..., None], from_skew, sign * from_sym)
    r = np.where(at_zero[..., None], np.array([0.0, 0.0, 1.0]), r)
    _warn_singular(at_zero, "angle/axis at ϑ = 0 (sin ϑ = 0): the axis is undetermined; returning r = z")
    _warn_singular(at_pi, "angle/axis at ϑ = π (sin ϑ = 0): (π, r) and (π, −r) are the same rotation; "
                   "returning the r whose largest component is positive")
    return theta, r


def angle_axis_to_quat(theta, r):
    """Unit quaternion [η, ε] = [cos(ϑ/2), sin(ϑ/2) r], eq. (2.30)–(2.31)."""
    r = _unit_axis(r)
    half = np.asarray(theta, dtype=float)[..., None] / 2.0
    return np.concatenate([np.cos(half), np.sin(half) * r], axis=-1)


def _unit_quat(Q, name="Q"):
    Q = vectors(Q, 4, name)
    norm = np.linalg.norm(Q, axis=-1)
    if np.any(np.abs(norm - 1.0) > 1e-6):
        raise ValueError(f"{name} must be a unit quaternion [η, ε_x, ε_y, ε_z] with η² + εᵀε = 1; "
                         f"got norm {np.ravel(norm)[np.argmax(np.abs(np.ravel(norm) - 1))]:.6g}")
    return Q


def quat_to_rot(Q):
    """R(η, ε) of a unit quaternion ``[η, ε_x, ε_y, ε_z]``, eq. (2.33)."""
    Q = _unit_quat(Q)
    eta, e = Q[..., 0], Q[..., 1:]
    S = skew(e)
    return ((2 * eta**2 - 1)[..., None, None] * np.eye(3) + 2 * e[..., :, None] * e[..., None, :]
            + 2 * eta[..., None, None] * S)


def rot_to_quat(R):
    """Unit quaternion ``[η, ε_x, ε_y, ε_z]`` of R with η ≥ 0, eq. (2.34)–(2.35), robust for every R.

    The slide's formula takes the signs of ε from sgn(r32 − r23), …, which vanish at ϑ = π and give a
    zero ε there; this computes the largest of |η|, |ε_i| from the diagonal and the rest from the
    off-diagonal sums and differences (Shepperd), so it agrees with the slide where the slide is defined.

    >>> rot_to_quat(rotx(np.pi)).round(6)
    array([0., 1., 0., 0.])
    """
    return quat_unchecked(rotations(R))


def quat_unchecked(R):
    """The computation of :func:`rot_to_quat` without input checks, for inner loops that know R is a rotation."""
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


def quat_mul(Q1, Q2):
    """Quaternion product Q₁ ∗ Q₂ = {η₁η₂ − ε₁ᵀε₂, η₁ε₂ + η₂ε₁ + ε₁ × ε₂}, eq. (2.37); R(Q₁∗Q₂) = R₁R₂."""
    Q1, Q2 = _unit_quat(Q1, "Q1"), _unit_quat(Q2, "Q2")
    eta1, e1, eta2, e2 = Q1[..., :1], Q1[..., 1:], Q2[..., :1], Q2[..., 1:]
    eta = eta1 * eta2 - np.sum(e1 * e2, axis=-1, keepdims=True)
    return np.concatenate([eta, eta1 * e2 + eta2 * e1 + np.cross(e1, e2)], axis=-1)


def quat_inv(Q):
    """Inverse (conjugate) of a unit quaternion, Q⁻¹ = {η, −ε}, eq. (2.36): the quaternion of Rᵀ."""
    Q = _unit_quat(Q)
    return Q * np.array([1.0, -1.0, -1.0, -1.0])
