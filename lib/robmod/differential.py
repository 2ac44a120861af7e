"""Differential kinematics (book 3.2–3.6): analytical Jacobian, singularities, redundancy, inverses.

Functions take Jacobians ``(..., m, n)`` and broadcast over leading axes where the answer has a fixed shape
(rank, singular values, manipulability, inverses); bases of the range and null space take one matrix.

>>> from robmod import robots, differential as dk
>>> arm = robots.load("two_link_planar")
>>> J = dk.task_jacobian(arm.jacobian([0.3, 0.5]), "planar_position")
>>> bool(np.isclose(np.linalg.det(J), 1.0 * 1.0 * np.sin(0.5)))   # det J = a1 a2 s2
True
"""

import math
import warnings

import numpy as np
from numpy.typing import ArrayLike

from . import orientation as ori
from ._checks import choice, magnitude, number, real_array, serial_arm, vectors, warn
from .errors import KinematicSingularityWarning, RepresentationSingularityWarning, SingularityError
from .robots import evaluate

#: Rows of the geometric Jacobian [ṗ; ω] that make up each named task space.
TASKS = {
    "pose": (0, 1, 2, 3, 4, 5),
    "position": (0, 1, 2),
    "orientation": (3, 4, 5),
    "planar_position": (0, 1),
    "planar_pose": (0, 1, 5),
    "position_yaw": (0, 1, 2, 5),
}
#: Singular values below RANK_TOL × max(σ_max, 1) count as zero: there J⁻¹ and J† do not exist (SingularityError).
RANK_TOL = 1e-10
#: Below NEAR_SINGULAR_TOL × max(σ_max, 1) the inverse exists but has huge entries (KinematicSingularityWarning).
NEAR_SINGULAR_TOL = 1e-6
_REPRESENTATIONS = ("euler_zyz", "rpy")
_LABELS = {"euler_zyz": "ZYZ Euler angles", "rpy": "RPY angles"}


def jacobian_matrix(J, name="J"):
    """``J`` as a finite real float array of shape (..., m, n); refused before any LAPACK call otherwise."""
    arr = real_array(J, name, "a Jacobian: an array of shape (..., m, n)")
    if arr.ndim < 2 or 0 in arr.shape:
        raise ValueError(f"{name} must be a matrix of shape (..., m, n) with m, n ≥ 1 (and no empty batch); got "
                         f"shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite; it contains inf or nan")
    return magnitude(arr, name)


def conditioning(ratio, what, where="", remedy="use the damped least-squares inverse (scheme='dls', dk.dls) to pass "
                                             "through a singularity"):
    """The one singularity policy: SingularityError where σ_min/σ_max ≤ RANK_TOL, a warning below NEAR_SINGULAR_TOL.

    ``ratio`` is σ_min / max(σ_max, 1) of the matrix inverted (exact, or a lower bound as the CLIK loop computes);
    ``what`` names the inverse ("J⁻¹", "J_A†"), ``where`` the configuration and ``remedy`` the way out.
    """
    ratio = number(ratio, "ratio")
    if ratio < 0:
        raise ValueError(f"ratio must be σ_min / max(σ_max, 1) ≥ 0; got {ratio:g}")
    if not ratio > RANK_TOL:
        raise SingularityError(f"{what} does not exist{where}: the matrix is singular (σ_min/σ_max ≈ {ratio:.2g} "
                               f"≤ {RANK_TOL:g}); {remedy}")
    if ratio < NEAR_SINGULAR_TOL:
        warn(f"{what} is close to a singularity{where} (σ_min/σ_max ≈ {ratio:.2g}): its entries, and the joint "
             f"velocities, are huge; {remedy}", KinematicSingularityWarning)


def task_jacobian(J, task):
    """The rows of J for a named task space (``TASKS``), e.g. ``planar_pose`` → [ẋ, ẏ, ω_z] of a planar arm."""
    choice(task, tuple(TASKS), "task")
    J = jacobian_matrix(J)
    if J.shape[-2] != 6:
        raise ValueError(f"J must be a geometric Jacobian of shape (..., 6, n); got shape {J.shape}")
    return J[..., list(TASKS[task]), :]


def numerical_jacobian(arm, q, h=1e-6):
    """J(q) by central differences of fkine: ∂p_e/∂q_i, and ω from Ṙ Rᵀ = S(ω) — an independent check of J."""
    serial_arm(arm)
    h = number(h, "h", positive=True)
    q = arm.check_q(q)
    if q.ndim != 1:
        raise ValueError(f"numerical_jacobian takes one configuration; got q of shape {q.shape}")
    R = arm.fkine(q)[:3, :3]
    cols = []
    for dq in h * np.eye(arm.n):
        Tp, Tm = arm.fkine(q + dq), arm.fkine(q - dq)
        S = (Tp[:3, :3] - Tm[:3, :3]) / (2 * h) @ R.T
        cols.append(np.r_[(Tp[:3, 3] - Tm[:3, 3]) / (2 * h), ori.unskew(0.5 * (S - S.T))])
    return np.column_stack(cols)


def T_euler(phi, representation="euler_zyz"):
    """T(φ) with ω = T(φ) φ̇, eq. (3.64): ZYZ [[0, −sφ, cφ sϑ], [0, cφ, sφ sϑ], [1, 0, cϑ]], or RPY."""
    choice(representation, _REPRESENTATIONS, "representation")
    phi = vectors(phi, 3, "phi")
    f, t = phi[..., 0], phi[..., 1]
    cf, sf, ct, st = np.cos(f), np.sin(f), np.cos(t), np.sin(t)
    T = np.zeros(phi.shape + (3,))
    T[..., 0, 1], T[..., 1, 1], T[..., 2, 0] = -sf, cf, 1.0
    if representation == "euler_zyz":  # ω = z φ̇ + R_z(φ) y ϑ̇ + R_z(φ) R_y(ϑ) z ψ̇
        T[..., 0, 2], T[..., 1, 2], T[..., 2, 2] = cf * st, sf * st, ct
    else:  # RPY R_z(φ) R_y(ϑ) R_x(ψ): ω = z φ̇ + R_z(φ) y ϑ̇ + R_z(φ) R_y(ϑ) x ψ̇
        T[..., 0, 2], T[..., 1, 2], T[..., 2, 2] = cf * ct, sf * ct, -st
    return T


def T_A(phi, representation="euler_zyz"):
    """T_A(φ) = diag(I, T(φ)), eq. (3.65), so that J = T_A(φ) J_A."""
    T = T_euler(phi, representation)
    out = np.zeros(T.shape[:-2] + (6, 6))
    out[..., :3, :3] = np.eye(3)
    out[..., 3:, 3:] = T
    return out


def euler_angles(R, representation="euler_zyz", branch="positive"):
    """φ_e of R in the chosen representation (ZYZ or RPY), with its branch."""
    choice(representation, _REPRESENTATIONS, "representation")
    convert = ori.rot_to_euler_zyz if representation == "euler_zyz" else ori.rot_to_rpy
    return convert(R, branch)


def analytical_jacobian(arm, q, representation="euler_zyz", branch="positive", warn_below=1e-6):
    """J_A(q) = T_A⁻¹(φ_e) J(q), eq. (3.66): rows [ṗ_e; φ̇_e] for φ_e in ZYZ or RPY angles.

    Near a representation singularity (sin ϑ = 0 for ZYZ, cos ϑ = 0 for RPY) T(φ) is ill-conditioned: a
    RepresentationSingularityWarning is issued where |det T| < ``warn_below``; at the singularity itself
    no J_A exists and SingularityError is raised (the geometric Jacobian is still fine there).
    """
    serial_arm(arm)
    q = arm.check_q(q)
    T = arm.fkine(q)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RepresentationSingularityWarning)
        phi = euler_angles(T[..., :3, :3], representation, branch)
    det = np.abs(np.linalg.det(T_euler(phi, representation)))
    what = "sin ϑ" if representation == "euler_zyz" else "cos ϑ"
    if np.any(det < ori.REPRESENTATION_TOL):
        i = np.unravel_index(np.argmin(det), det.shape) if det.ndim else ()
        raise SingularityError(f"the analytical Jacobian ({_LABELS[representation]}) does not exist at q = "
                               f"{np.round(q[i], 6).tolist()}: {what} = 0 makes T(φ) singular (representation "
                               f"singularity); use the geometric Jacobian or another representation")
    if np.any(det < warn_below):
        warn(f"near a representation singularity ({what} = {float(np.min(det)):.2g}): J_A has entries "
                      f"of order 1/{what}", RepresentationSingularityWarning)
    return np.linalg.solve(T_A(phi, representation), arm.jacobian(q))


def singular_values(J: ArrayLike) -> np.ndarray:
    """Singular values σ₁ ≥ … ≥ σ_min(m,n) of J, batched."""
    return np.linalg.svd(jacobian_matrix(J), compute_uv=False)


def _relative(s):
    """σ / max(σ₁, 1): singular values relative to the largest (absolute when σ₁ < 1)."""
    return s / np.maximum(s[..., :1], 1.0)


def rank(J: ArrayLike, tol: float = RANK_TOL) -> np.ndarray:
    """ϱ(J): the number of singular values above ``tol`` × σ₁ (absolute ``tol`` when σ₁ < 1), batched."""
    return np.sum(_relative(singular_values(J)) > tol, axis=-1)


def _one(J):
    J = jacobian_matrix(J)
    if J.ndim != 2:
        raise ValueError(f"J must be one m × n matrix here; got shape {J.shape}")
    return J


def range_space(J: ArrayLike, tol: float = RANK_TOL) -> np.ndarray:
    """An orthonormal basis of R(J) as columns, shape (m, ϱ); dim R(J) = ϱ(J) (Sec. 3.4)."""
    U, s, _ = np.linalg.svd(_one(J))
    return U[:, : int(np.sum(_relative(s) > tol))]


def null_space(J: ArrayLike, tol: float = RANK_TOL) -> np.ndarray:
    """An orthonormal basis of N(J) as columns, shape (n, n − ϱ); dim R(J) + dim N(J) = n (Sec. 3.4)."""
    _, s, Vt = np.linalg.svd(_one(J))
    return Vt[int(np.sum(_relative(s) > tol)):].T


def manipulability(J: ArrayLike) -> np.ndarray:
    """Manipulability w = √det(J Jᵀ), eq. (3.56): the product of the singular values; 0 at a singularity.

    Parameters
    ----------
    J : array_like, shape (..., m, n)

    Returns
    -------
    ndarray, shape (...)
        w ≥ 0 (0 when m > n: such a task cannot be followed in every direction).
    """
    J = jacobian_matrix(J)
    w = np.prod(singular_values(J), axis=-1)
    return w if J.shape[-2] <= J.shape[-1] else np.zeros_like(w)


def velocity_ellipsoid(J: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Axes of the manipulability ellipsoid vᵀ(J Jᵀ)⁻¹v = 1 (Sec. 3.9): directions U (columns) and lengths σ."""
    U, s, _ = np.linalg.svd(jacobian_matrix(J))
    return U[..., :, : s.shape[-1]], s


def inverse(J: ArrayLike) -> np.ndarray:
    """J⁻¹ of a square Jacobian, eq. (3.47), from the SVD.

    Parameters
    ----------
    J : array_like, shape (..., n, n)

    Returns
    -------
    ndarray, shape (..., n, n)

    Raises
    ------
    SingularityError
        At a singularity (σ_min/max(σ_max, 1) ≤ RANK_TOL); near one a KinematicSingularityWarning.
    ValueError
        For a J that is not square, or not a finite real matrix.
    """
    J = jacobian_matrix(J)
    if J.shape[-1] != J.shape[-2]:
        raise ValueError(f"J must be square for its inverse; got shape {J.shape} (use pinv for m < n)")
    U, s, Vt = np.linalg.svd(J)
    conditioning(_relative(s)[..., -1], "J⁻¹")
    return np.swapaxes(Vt, -1, -2) @ (np.swapaxes(U, -1, -2) / s[..., :, None])


def pinv(J: ArrayLike) -> np.ndarray:
    """Right pseudo-inverse J† = Jᵀ(J Jᵀ)⁻¹, eq. (3.52), for m ≤ n and full row rank; batched.

    Computed from the SVD J = U Σ Vᵀ as V Σ⁻¹ Uᵀ (never through J Jᵀ, which squares the condition number).

    Parameters
    ----------
    J : array_like, shape (..., m, n), m ≤ n
        A (task) Jacobian.

    Returns
    -------
    ndarray, shape (..., n, m)
        J† with J J† = I: the joint velocity of least norm for a task velocity.

    Raises
    ------
    SingularityError
        Where σ_min/max(σ_max, 1) ≤ RANK_TOL (J has lost rank); below NEAR_SINGULAR_TOL a
        KinematicSingularityWarning says the entries are huge (:func:`conditioning`).
    ValueError
        For m > n, or a J that is not a finite real matrix.

    Examples
    --------
    >>> pinv([[1.0, 0.0, 0.0], [0.0, 2.0, 0.0]])
    array([[1. , 0. ],
           [0. , 0.5],
           [0. , 0. ]])
    """
    J = jacobian_matrix(J)
    if J.shape[-2] > J.shape[-1]:
        raise ValueError(f"J must be m × n with m ≤ n for the right pseudo-inverse; got shape {J.shape}")
    U, s, Vt = np.linalg.svd(J, full_matrices=False)
    conditioning(_relative(s)[..., -1], "J†")
    return np.swapaxes(Vt, -1, -2) @ (np.swapaxes(U, -1, -2) / s[..., :, None])


def dls(J: ArrayLike, k: ArrayLike) -> np.ndarray:
    """Damped least-squares inverse J* = Jᵀ(J Jᵀ + k² I)⁻¹, eq. (3.59): defined at every configuration.

    Computed from the SVD as V diag(σ/(σ² + k²)) Uᵀ, so it is exact even where J is singular.

    Parameters
    ----------
    J : array_like, shape (..., m, n)
        A (task) Jacobian.
    k : float or array_like, shape (...)
        The damping factor, k > 0 (in the units of J's singular values).

    Returns
    -------
    ndarray, shape (..., n, m)

    Raises
    ------
    ValueError
        For k ≤ 0, or a J that is not a finite real matrix.
    """
    J = jacobian_matrix(J)
    k = real_array(k, "k", "a positive damping factor")
    if not (np.all(np.isfinite(k)) and np.all(k > 0)):
        raise ValueError(f"the damping factor k must be positive and finite; got {k}")
    U, s, Vt = np.linalg.svd(J, full_matrices=False)
    gain = s / (s**2 + k[..., None] ** 2)
    return np.swapaxes(Vt, -1, -2) @ (np.swapaxes(U, -1, -2) * gain[..., :, None])


def null_projector(J: ArrayLike) -> np.ndarray:
    """P = I − J†J, eq. (3.54): projects joint velocities onto N(J) (internal motions)."""
    J = jacobian_matrix(J)
    return np.eye(J.shape[-1]) - pinv(J) @ J


def singularities(arm, q, tol=1e-6, task=None):
    """The kinds of kinematic singularity at q, as named in the robot file (e.g. ['elbow', 'wrist']).

    The file's ``[singularities]`` table gives each kind as an expression of the joints (q1, q2, … numbered
    as on the slides) that vanishes exactly there; a robot without one gets the rank test of its task
    Jacobian (``task``, default :func:`task_of`): ['rank-deficient (rank r < m)'] or [].
    """
    serial_arm(arm)
    tol = number(tol, "tol", positive=True)
    q = arm.check_q(q)
    if q.ndim != 1:
        raise ValueError(f"singularities takes one configuration; got q of shape {q.shape}")
    table = arm.singularity_expressions
    if table:
        names = {"pi": math.pi, "sin": math.sin, "cos": math.cos, "sqrt": math.sqrt, **arm.parameters}
        names.update({f"q{i + arm.first_joint}": float(v) for i, v in enumerate(q)})
        return [kind for kind, expr in table.items() if abs(evaluate(expr, names)) < tol]
    J = task_jacobian(arm.jacobian(q), task or task_of(arm))
    r, m = int(rank(J, tol)), min(J.shape)
    return [f"rank-deficient (rank {r} < {m})"] if r < m else []


def task_of(arm):
    """The robot file's natural task space (``task = ...``), else 'planar_pose' for a planar arm or 'pose'."""
    serial_arm(arm)
    return arm.task_space
