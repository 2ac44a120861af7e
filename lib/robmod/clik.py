"""Closed-loop inverse kinematics algorithms (book 3.7; slides 002 "Comparison among inverse kinematics algorithms").

``simulate`` runs one scheme on a time grid t_k = k Δt, k = 0 … N: at step k the error uses x_d(t_k), the
scheme gives q̇_k, then Euler q_{k+1} = q_k + q̇_k Δt, as on the slides::

    >>> import numpy as np
    >>> from robmod import robots, clik, trajectory as traj
    >>> arm = robots.load("three_link_planar")
    >>> ref = traj.Reference(x=lambda t: np.stack([0.25 * (1 - np.cos(np.pi * t)), 0.25 * (2 + np.sin(np.pi * t)),
    ...                                            np.sin(np.pi * t / 24)], -1),
    ...                      xdot=lambda t: np.stack([0.25 * np.pi * np.sin(np.pi * t),
    ...                                               0.25 * np.pi * np.cos(np.pi * t),
    ...                                               np.pi / 24 * np.cos(np.pi * t / 24)], -1))
    >>> res = clik.simulate(arm, ref, [np.pi, -np.pi / 2, -np.pi / 2], scheme="inverse", task="planar_pose",
    ...                     K=np.diag([500, 500, 100]), T=4.0, dt=1e-3)
    >>> res.q.shape, bool(res.position_error.max() < 1e-5)
    ((4001, 3), True)

Schemes (``scheme=``), each one small step function returning q̇: ``open_loop`` q̇ = J_A⁻¹ ẋ_d; ``inverse``
q̇ = J_A⁻¹(ẋ_d + K e); ``pseudo_inverse`` q̇ = J_A†(ẋ_d + K e) + (I − J_A†J_A) k₀ (∂w/∂q)ᵀ; ``transpose``
q̇ = J_Aᵀ K e; ``dls`` q̇ = J_A*(ẋ_d + K e) with J* = Jᵀ(J Jᵀ + k² I)⁻¹; ``second_order``
q̈ = J_A⁻¹(ẍ_d + K_D ė + K_P e − J̇_A q̇). For a 6-D pose the orientation error (``orientation_error=``) is by
ZYZ Euler angles, by angle/axis (with L) or by unit quaternion: :func:`angle_axis_error`, :func:`quaternion_error`.
For an arm with a spherical wrist, :func:`decoupled` splits the pose: the wrist point by the first three
joints (closed-loop inverse Jacobian), the orientation by the wrist's ZYZ angles of R_3ᵀ R_d.

The loop works on Python floats and the arm's generated kinematics (``arm.compiled()``), which is what makes
a 4000-step run take tens of milliseconds; ``fast=False`` uses the numpy DH chain (``arm.fkine``,
``arm.jacobian``) instead, with the same steps.
"""

import contextlib
import functools
import gc
import math
import operator
import warnings
import weakref
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from . import differential as dk
from . import orientation as ori
from ._checks import broadcast, choice, describe, real_array, serial_arm, vectors
from .errors import ConvergenceWarning, DivergenceError, SingularityError

SCHEMES = ("open_loop", "inverse", "pseudo_inverse", "transpose", "second_order", "dls")
ORIENTATION_ERRORS = ("euler_zyz", "angle_axis", "quaternion")
#: A run stops (DivergenceError) when one Euler step would turn a joint by more than this [rad] (or move a
#: prismatic joint by more than the arm's reach): the step no longer approximates the motion.
MAX_STEP = math.pi
#: Past this error angle [rad] the angle/axis error r sin ϑ shrinks again as ϑ grows: a ConvergenceWarning says so.
ANGLE_AXIS_RANGE = math.pi / 2
#: h of the directional difference J̇_A q̇ ≈ (J_A(q + h q̇) − J_A(q − h q̇)) q̇ / 2h of the second-order scheme.
DIRECTIONAL_STEP = 1e-6
#: |sin ϑ| of the ZYZ angles of R_e below which J_A = T_A⁻¹(φ_e) J does not exist (SingularityError).
EULER_SINGULAR_TOL = 1e-10


# --- orientation errors (book 3.7.3), for one pair R_e, R_d given as 3 × 3 arrays or nested lists ----------------

def _relative_rotation(R_e, R_d):
    """M = R_e R_dᵀ as rows of floats (the rotation that takes R_d to R_e), from which every error below follows:
    M_ij is row i of R_e dotted with row j of R_d."""
    (a0, a1, a2), (b0, b1, b2), (c0, c1, c2) = R_e
    (d0, d1, d2), (e0, e1, e2), (f0, f1, f2) = R_d
    return [[a0 * d0 + a1 * d1 + a2 * d2, a0 * e0 + a1 * e1 + a2 * e2, a0 * f0 + a1 * f1 + a2 * f2],
            [b0 * d0 + b1 * d1 + b2 * d2, b0 * e0 + b1 * e1 + b2 * e2, b0 * f0 + b1 * f1 + b2 * f2],
            [c0 * d0 + c1 * d1 + c2 * d2, c0 * e0 + c1 * e1 + c2 * e2, c0 * f0 + c1 * f1 + c2 * f2]]


def _vex2(M):
    """v = vex(Mᵀ − M) = Σ_c n_e × n_d over the columns of R_e, R_d: 2 r sin ϑ for the error rotation."""
    return [M[1][2] - M[2][1], M[2][0] - M[0][2], M[0][1] - M[1][0]]


def _error_angle(M, v):
    """The angle ϑ ∈ [0, π] between R_e and R_d, accurate at 0 and at π (atan2 of sin ϑ and cos ϑ)."""
    return math.atan2(0.5 * math.sqrt(v[0] ** 2 + v[1] ** 2 + v[2] ** 2), 0.5 * (M[0][0] + M[1][1] + M[2][2] - 1))


def _angle_axis(M, v):
    """e_O = ½ Σ n_e × n_d and L = −½ Σ S(n_d) S(n_e) = ½ (tr M I − M), eq. (3.85)–(3.87), from M and v."""
    tr = M[0][0] + M[1][1] + M[2][2]
    L = [[0.5 * ((tr if i == j else 0.0) - M[i][j]) for j in range(3)] for i in range(3)]
    return [0.5 * x for x in v], L


def _quaternion(M, v):
    """e_O = η_e ε_d − η_d ε_e − S(ε_d) ε_e, eq. (3.91): the vector part of Q_d ∗ Q_e⁻¹, with Q_e's sign chosen
    so that Q_dᵀ Q_e ≥ 0; that quaternion is the one of Mᵀ = R_d R_eᵀ, so e_O = v / (4 η) with η = ½ √(1 + tr M)."""
    eta = 0.5 * math.sqrt(max(1.0 + M[0][0] + M[1][1] + M[2][2], 0.0))
    if eta > 1e-3:  # the error of v / (4 η) is about 1e-16 / η: 1e-13 at most here
        s = 0.25 / eta
        return [v[0] * s, v[1] * s, v[2] * s]
    Q = ori.rot_to_quat(np.array(M).T, assume_valid=True)  # near a half turn v/η is 0/0: the robust conversion
    return Q[1:].tolist()


def angle_axis_error(R_e: ArrayLike, R_d: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """The angle/axis orientation error e_O = ½ (n_e × n_d + s_e × s_d + a_e × a_d) = r sin ϑ and L, eq. (3.85)–(3.87).

    Parameters
    ----------
    R_e, R_d : array_like, shape (3, 3)
        The end-effector's and the desired orientation.

    Returns
    -------
    e_O : ndarray, shape (3,)
        r sin ϑ for the rotation R_d R_eᵀ = R(ϑ, r); it vanishes at ϑ = 0 and again at ϑ = π.
    L : ndarray, shape (3, 3)
        −½ (S(n_d) S(n_e) + S(s_d) S(s_e) + S(a_d) S(a_e)), with ė_O = Lᵀ ω_d − L ω_e.

    Examples
    --------
    >>> e, L = angle_axis_error(np.eye(3), ori.rotz(0.5))
    >>> e.round(6), round(float(np.sin(0.5)), 6)
    (array([0.      , 0.      , 0.479426]), 0.479426)
    """
    M = _relative_rotation(*_pair(R_e, R_d))
    e, L = _angle_axis(M, _vex2(M))
    return np.array(e), np.array(L)


def quaternion_error(R_e: ArrayLike, R_d: ArrayLike) -> np.ndarray:
    """The unit-quaternion orientation error e_O = η_e ε_d − η_d ε_e − S(ε_d) ε_e, eq. (3.91), with Q_dᵀQ_e ≥ 0.

    Parameters
    ----------
    R_e, R_d : array_like, shape (3, 3)
        The end-effector's and the desired orientation (their quaternions Q_e, Q_d are taken with Q_dᵀQ_e ≥ 0).

    Returns
    -------
    ndarray, shape (3,)
        sin(ϑ/2) r for R_d R_eᵀ = R(ϑ, r): zero only where R_e = R_d.

    Examples
    --------
    >>> quaternion_error(np.eye(3), ori.rotz(0.5)).round(6), round(float(np.sin(0.25)), 6)
    (array([0.      , 0.      , 0.247404]), 0.247404)
    """
    M = _relative_rotation(*_pair(R_e, R_d))
    return np.array(_quaternion(M, _vex2(M)))


def _pair(R_e, R_d):
    """R_e and R_d checked: each one 3 × 3 rotation."""
    out = []
    for name, R in (("R_e", R_e), ("R_d", R_d)):
        R = ori.rotations(R, name)
        if R.shape != (3, 3):
            raise ValueError(f"{name} must be one 3 × 3 rotation; got shape {R.shape}")
        out.append(R)
    return out


def nearest_euler_zyz(R, phi_ref):
    """The ZYZ angles of R (either branch, any 2π shift) nearest to ``phi_ref``: a continuous φ_e(t); batched."""
    R, phi_ref = ori.rotations(R, "R"), vectors(phi_ref, 3, "phi_ref")
    batch = broadcast(("R", R), ("phi_ref", phi_ref[..., None]), core=2)
    R, phi_ref = np.broadcast_to(R, batch + (3, 3)), np.broadcast_to(phi_ref, batch + (3,))
    cands = np.stack([ori.rot_to_euler_zyz(R, b, assume_valid=True) for b in ("positive", "negative")])
    cands = phi_ref + ori.wrap(cands - phi_ref)
    pick = np.argmin(np.abs(cands - phi_ref).sum(axis=-1), axis=0)
    return np.take_along_axis(cands, np.asarray(pick)[None, ..., None], axis=0)[0]


# --- small linear algebra on Python floats (a list of rows is a matrix) -----------------------------------------

def _add_scaled(a, g, b):
    return a + g * b


def _matvec(A, x):
    return [sum(map(operator.mul, row, x)) for row in A]


def _tmatvec(A, y):
    """Aᵀ y."""
    out = [0.0] * len(A[0])
    for row, yi in zip(A, y, strict=True):
        for j, a in enumerate(row):
            out[j] += a * yi
    return out


def _gram(A, damping2=0.0):
    """A Aᵀ + damping² I."""
    return [[sum(map(operator.mul, r, s)) + (damping2 if i == j else 0.0) for j, s in enumerate(A)]
            for i, r in enumerate(A)]


def _solve(G, b):
    """(G⁻¹ b, σ_min / max(σ_max, 1) of G): the ratio exact (SVD) only where its cheap lower bound
    |det G| / (‖G‖_F^(n−1) max(‖G‖_F, 1)) falls below NEAR_SINGULAR_TOL, i.e. near a singularity."""
    n = len(G)
    if n == 1:
        det, x = G[0][0], ([b[0] / G[0][0]] if G[0][0] else None)
    elif n == 2:
        (a, c), (d, e) = G
        det = a * e - c * d
        x = [(e * b[0] - c * b[1]) / det, (a * b[1] - d * b[0]) / det] if det else None
    elif n == 3:
        (a, c, f), (d, e, g), (h, i, j) = G
        A, B, C = e * j - g * i, g * h - d * j, d * i - e * h  # first column of the adjugate's transpose
        det = a * A + c * B + f * C
        F2 = a * a + c * c + f * f + d * d + e * e + g * g + h * h + i * i + j * j
        if det * det > dk.NEAR_SINGULAR_TOL ** 2 * F2 * F2 * max(F2, 1.0):  # |det| > tol ‖G‖_F² max(‖G‖_F, 1)
            return [(A * b[0] + (f * i - c * j) * b[1] + (c * g - f * e) * b[2]) / det,
                    (B * b[0] + (a * j - f * h) * b[1] + (f * d - a * g) * b[2]) / det,
                    (C * b[0] + (c * h - a * i) * b[1] + (a * e - c * d) * b[2]) / det], 1.0
        x = None if not det else [
            (A * b[0] + (f * i - c * j) * b[1] + (c * g - f * e) * b[2]) / det,
            (B * b[0] + (a * j - f * h) * b[1] + (f * d - a * g) * b[2]) / det,
            (C * b[0] + (c * h - a * i) * b[1] + (a * e - c * d) * b[2]) / det]
    else:  # numpy's LU, and the bound from ‖G⁻¹‖_F instead: σ_min ≥ 1/‖G⁻¹‖_F
        try:
            Ginv = np.linalg.inv(G)
        except np.linalg.LinAlgError:
            return None, 0.0
        F, F_inv = math.hypot(*[math.hypot(*row) for row in G]), math.hypot(*Ginv.ravel().tolist())
        return (Ginv @ b).tolist(), (1.0 if F_inv * max(F, 1.0) * dk.NEAR_SINGULAR_TOL <= 1.0 else _ratio(G))
    F = math.hypot(*[math.hypot(*row) for row in G])
    if det and abs(det) >= dk.NEAR_SINGULAR_TOL * F ** (n - 1) * max(F, 1.0):
        return x, 1.0
    return x, _ratio(G)


def _ratio(G):
    """σ_min / max(σ_max, 1) of G, from its singular values."""
    s = np.linalg.svd(np.array(G), compute_uv=False)
    return float(s[-1] / max(s[0], 1.0))


# --- the task space, and one run's data --------------------------------------------------------------------------

@dataclass(frozen=True)
class Task:
    """A task space: the rows of the geometric Jacobian it uses and, for a 6-D pose, the orientation error.

    ``x`` holds positions (``position`` indices), then angles (``orientation``): a planar arm's yaw φ, or the
    ZYZ angles of a 6-D pose (recorded for every orientation error; the angle/axis and quaternion schemes use
    R_e and R_d themselves).
    """

    name: str
    orientation_error: str | None = None

    def __post_init__(self):
        if not isinstance(self.name, str):
            raise TypeError(f"name (the task space) must be one of {', '.join(map(repr, dk.TASKS))}; got "
                            f"{describe(self.name)}")
        choice(self.name, tuple(dk.TASKS), "name (the task space)")
        if self.name == "pose":
            choice(self.orientation_error, ORIENTATION_ERRORS, "orientation_error")
        else:
            object.__setattr__(self, "orientation_error", None)

    @functools.cached_property
    def rows(self):
        """Rows of J ([ṗ; ω]) in the task's order."""
        return list(dk.TASKS[self.name])

    @functools.cached_property
    def m(self):
        """Dimension of the task space."""
        return len(self.rows)

    @functools.cached_property
    def position(self):
        """Indices of x that are positions."""
        return [i for i, r in enumerate(self.rows) if r < 3]

    @functools.cached_property
    def orientation(self):
        """Indices of x that are angles."""
        return [i for i, r in enumerate(self.rows) if r >= 3]

    @functools.cached_property
    def translation(self):
        """Indices of the position entries in T_e flattened row-major (3 × 4): p_x → 3, p_y → 7, p_z → 11."""
        return [4 * r + 3 for r in self.rows if r < 3]

    @functools.cached_property
    def yaw(self):
        """Index of the planar angle φ in x (planar_pose, position_yaw), else None."""
        return {"planar_pose": 2, "position_yaw": 3}.get(self.name)


@dataclass
class Result:
    """A CLIK run on the grid t (N+1,): q, q̇ (N+1, n); x, x_d, e (N+1, m); w (N+1,) with a secondary objective.

    ``orientation_error_norm`` is the angle between R_e and R_d for a 6-D pose (the true size of the
    orientation error, whatever e_O the scheme used), |φ_d − φ_e| for a planar pose.
    """

    t: np.ndarray
    q: np.ndarray
    qdot: np.ndarray
    x: np.ndarray
    x_d: np.ndarray
    e: np.ndarray
    scheme: str
    task: str
    orientation_error_kind: str | None = None
    w: np.ndarray | None = None
    position: list = field(default_factory=list)
    orientation: list = field(default_factory=list)
    angle: np.ndarray | None = None

    @property
    def position_error(self):
        """‖e_P(t)‖, the norm of the position error [m]."""
        return np.linalg.norm(self.e[:, self.position], axis=1)

    @property
    def orientation_error_norm(self):
        """The size of the orientation error [rad]: the angle between R_e and R_d (6-D pose), |e_φ| (planar)."""
        if self.angle is not None:
            return self.angle
        if not self.orientation:
            return np.zeros(len(self.t))
        return np.linalg.norm(self.e[:, self.orientation], axis=1)

    def summary(self):
        """max ‖e_P‖, max |e_O|, the final error and the final q: one row of the slides' comparison table."""
        return {"scheme": self.scheme, "task": self.task, "max |e_P|": float(self.position_error.max()),
                "max |e_O|": float(self.orientation_error_norm.max()),
                "final |e_P|": float(self.position_error[-1]), "final q": self.q[-1].copy()}


def _gain(K, m, name):
    """K as an m × m symmetric positive definite matrix (a scalar or a vector of gains allowed)."""
    K = real_array(K, name, f"a scalar, a vector of {m} gains or an {m} × {m} matrix")
    if K.ndim == 0:
        K = np.diag(np.full(m, float(K)))  # not K * I: an inf gain stays inf, without NaN off the diagonal
    elif K.ndim == 1 and K.shape == (m,):
        K = np.diag(K)
    if K.shape != (m, m):
        raise ValueError(f"{name} must be a scalar, a vector of {m} gains or an {m} × {m} matrix; got shape {K.shape}")
    if not np.all(np.isfinite(K)):
        raise ValueError(f"{name} must be finite; got {K.tolist()}")
    scale = float(np.abs(K).max())  # eigenvalues of K / scale: no overflow for a huge K
    if not np.allclose(K, K.T) or scale == 0 or np.min(np.linalg.eigvalsh(0.5 * (K / scale + K.T / scale))) <= 0:
        raise ValueError(f"{name} must be symmetric positive definite, or the error does not converge "
                         f"(your CLIK would diverge); got eigenvalues {np.round(np.linalg.eigvals(K), 4).tolist()}")
    return K


@dataclass
class _Run:
    """One run's data: the arm's kinematics, the task, the gains and the reference sampled on the grid."""

    arm: object
    task: Task
    scheme: str
    kin: object
    K: list
    KD: list | None
    dt: float
    t: np.ndarray
    x_d: list
    xdot_d: list
    xddot_d: list | None
    R_d: list | None
    w_d: list | None
    secondary: object
    k0: float
    damping: float
    q: list = field(default_factory=list)  # the configuration of the step under way, for messages
    R_e: list = field(default_factory=list)  # R_e at every step of a 6-D pose run with angle/axis or quaternion errors
    #                                          (an (N+1, 3, 3) array once the generated loop's table is read)

    def __post_init__(self):
        reach = self.arm.reach()
        self.max_step = [MAX_STEP if r else reach for r in self.arm.revolute.tolist()]
        self.min_step = min(self.max_step)
        K = np.array(self.K)
        self.K_diagonal = np.diag(K).tolist() if np.array_equal(K, np.diag(np.diag(K))) else None

    def pose(self, q):
        """(T_e as 12 floats, row-major 3 × 4; J as 6 rows of n floats) at q."""
        return self.kin(*q)

    def measure(self, k, Tf, J, feedback=True):
        """At step k: x_e, e = x_d − x_e, the Jacobian the scheme inverts, u (q̇ = J⁻¹ u) and the error angle."""
        task, xd = self.task, self.x_d[k]
        if task.name != "pose":
            x = [Tf[i] for i in task.translation]
            if task.yaw is not None:
                ref = xd[task.yaw]
                x.append(ref + (math.atan2(Tf[4], Tf[0]) - ref + math.pi) % (2 * math.pi) - math.pi)
            e = [a - b for a, b in zip(xd, x, strict=True)]
            return x, e, [J[r] for r in task.rows], self._command(k, e, feedback), None
        R_e = [Tf[0:3], Tf[4:7], Tf[8:11]]
        M = _relative_rotation(R_e, self.R_d[k])
        v = _vex2(M)
        angle = _error_angle(M, v)
        p = [Tf[3], Tf[7], Tf[11]]
        e_p = [xd[i] - p[i] for i in range(3)]
        if task.orientation_error == "euler_zyz":
            phi = nearest_euler_zyz(np.array(R_e), np.array(xd[3:])).tolist()
            if abs(math.sin(phi[1])) < EULER_SINGULAR_TOL:
                raise SingularityError(f"representation singularity at t = {self.t[k]:.4f} s, q = "
                                       f"{np.round(self.q, 4).tolist()}: the ZYZ "
                                       "angles of R_e have sin ϑ = 0, so J_A = T_A⁻¹ J does not exist (the arm itself "
                                       "may be fine); use orientation_error='angle_axis' or 'quaternion'")
            x = p + phi
            e = e_p + [xd[i] - phi[i - 3] for i in range(3, 6)]
            Tinv = np.linalg.inv(dk.T_euler(np.array(phi)))
            JA = J[:3] + (Tinv @ np.array(J[3:])).tolist()  # J_A = T_A⁻¹(φ_e) J, eq. (3.66)
            return x, e, JA, self._command(k, e, feedback), angle
        self.R_e.append(R_e)  # φ_e is recorded after the run, from these, in one batched conversion
        if task.orientation_error == "angle_axis":
            e_o, L = _angle_axis(M, v)
        else:
            e_o, L = _quaternion(M, v), None
        e = e_p + e_o
        if not feedback:
            Ke = [0.0] * 6
        elif self.K_diagonal is not None:
            Ke = [g * b for g, b in zip(self.K_diagonal, e, strict=True)]
        else:
            Ke = _matvec(self.K, e)
        w_o = self.w_d[k]
        if L is None:
            u_o = [w + c for w, c in zip(w_o, Ke[3:], strict=True)]
        else:  # ω = L⁻¹(Lᵀ ω_d + K_O e_O), eq. (3.88); L has the eigenvalue cos ϑ along r: singular at ϑ = π/2
            u_o = self.inverse(k, L, [a + c for a, c in zip(_tmatvec(L, w_o), Ke[3:], strict=True)],
                               "L⁻¹ of the angle/axis error", f"the orientation error is ϑ = {angle:.4f} rad, and L "
                               "loses rank at ϑ = π/2 (its eigenvalue cos ϑ along r) and at ϑ = π (½(1 + cos ϑ) "
                               "across r): use orientation_error='quaternion'")
        u = [self.xdot_d[k][i] + Ke[i] for i in range(3)] + u_o
        return p + list(xd[3:]), e, J, u, angle

    def _command(self, k, e, feedback):
        """u = ẋ_d + K e (ẋ_d alone without feedback)."""
        if not feedback:
            return list(self.xdot_d[k])
        if self.K_diagonal is not None:
            return list(map(_add_scaled, self.xdot_d[k], self.K_diagonal, e))
        return [a + b for a, b in zip(self.xdot_d[k], _matvec(self.K, e), strict=True)]

    def inverse(self, k, G, b, what, remedy=None):
        """G⁻¹ b under the one singularity policy (:func:`robmod.differential.conditioning`)."""
        x, ratio = _solve(G, b)
        if ratio < dk.NEAR_SINGULAR_TOL:
            dk.conditioning(ratio, what, self._where(k), *([remedy] if remedy else []))
        return x

    def _where(self, k):
        kinds = dk.singularities(self.arm, self.q, tol=1e-6) if self.arm.singularity_expressions else []
        named = f" ({', '.join(kinds)} singularity)" if kinds else ""
        return f" at t = {self.t[k]:.4f} s, q = {np.round(self.q, 4).tolist()}{named}"


# --- the schemes: one step each, q̇ from (J_A, e, u) ----------------------------------------------------------

def _open_loop(run, k, q, qdot, JA, e, u):
    """q̇ = J_A⁻¹ ẋ_d, eq. (3.70) (u is ẋ_d: no feedback)."""
    return run.inverse(k, JA, u, "J_A⁻¹"), None


def _inverse(run, k, q, qdot, JA, e, u):
    """q̇ = J_A⁻¹ (ẋ_d + K e), eq. (3.72)."""
    return run.inverse(k, JA, u, "J_A⁻¹"), None


def _pseudo_inverse(run, k, q, qdot, JA, e, u):
    """q̇ = J_A† (ẋ_d + K e) + (I − J_A† J_A) k₀ (∂w/∂q)ᵀ, eq. (3.54) with (3.72); J† from the SVD."""
    Jp = dk.pinv(np.array(JA))
    qd = Jp @ np.array(u)
    if run.secondary is not None:
        g = run.k0 * run.secondary.gradient(np.array(q))
        qd = qd + g - Jp @ (np.array(JA) @ g)
    return qd.tolist(), None


def _transpose(run, k, q, qdot, JA, e, u):
    """q̇ = J_Aᵀ K e, eq. (3.79): stable for Δt λ_max(J_A J_Aᵀ K) < 2 (a ConvergenceWarning where it is not)."""
    Ke = _matvec(run.K, e)
    G = np.array(_gram(JA)) @ np.array(run.K)
    if run.dt * np.trace(G) >= 2:  # the trace bounds λ_max: look closer only then
        lam = float(np.max(np.linalg.eigvals(G).real))
        if run.dt * lam > 2:
            warnings.warn(f"the transpose scheme is unstable at t = {run.t[k]:.4f} s: Δt λ_max(J Jᵀ K) = "
                          f"{run.dt * lam:.4f} > 2 (the error grows there): lower K or Δt", ConvergenceWarning,
                          stacklevel=2)
    return _tmatvec(JA, Ke), None


def _dls(run, k, q, qdot, JA, e, u):
    """q̇ = J_Aᵀ (J_A J_Aᵀ + k² I)⁻¹ (ẋ_d + K e), eq. (3.59): defined at every configuration."""
    y, _ = _solve(_gram(JA, run.damping**2), u)
    return _tmatvec(JA, y), None


def _second_order(run, k, q, qdot, JA, e, u):
    """q̈ = J_A⁻¹ (ẍ_d + K_D ė + K_P e − J̇_A q̇), eq. (3.96), ė = ẋ_d − J_A q̇; J̇_A q̇ by a directional difference."""
    h = DIRECTIONAL_STEP
    Jp, Jm = (run.measure(k, *run.pose([a + s * h * b for a, b in zip(q, qdot, strict=True)]), False)[2]
              for s in (1, -1))
    Jdot_qdot = [(a - b) / (2 * h) for a, b in zip(_matvec(Jp, qdot), _matvec(Jm, qdot), strict=True)]
    edot = [a - b for a, b in zip(run.xdot_d[k], _matvec(JA, qdot), strict=True)]
    rhs = [a + b + c - d for a, b, c, d in zip(run.xddot_d[k], _matvec(run.KD, edot), _matvec(run.K, e), Jdot_qdot,
                                                strict=True)]
    return qdot, run.inverse(k, JA, rhs, "J_A⁻¹")


_STEPS = {"open_loop": _open_loop, "inverse": _inverse, "pseudo_inverse": _pseudo_inverse, "transpose": _transpose,
          "dls": _dls, "second_order": _second_order}


# --- the same loop as one generated function, for the plain runs (speed for live gain sliders) ----------------

#: Schemes whose loop :func:`_fused_loop` generates (on a task without Euler angles, with a diagonal gain).
FUSED_SCHEMES = ("inverse", "open_loop")


def _fused_loop(run, q):
    """The run's loop as one generated Python function with the arm's kinematics tape inlined, or None.

    Only for the plain case: the inverse or open-loop scheme, a diagonal gain, and a task without Euler angles.
    The generated loop does what :func:`simulate`'s loop does with the same orientation-error functions, in the
    same order, and solves J_A q̇ = u by straight-line LU (:func:`_lu_lines`) in the pivot order that partial
    pivoting takes at q_0, with ``_solve`` (numpy's LU, the SVD) for a step whose LU is not accepted
    (:func:`_accepted`), so that the two loops agree to round-off (tested). It appends each step to a flat table
    (:func:`_table_result`) and returns the number of steps it took; it stops early, without raising, wherever the
    step loop would warn or stop (a near-singular J_A, a large step): the step loop then runs the whole run again
    and says why.
    """
    task = run.task
    if run.scheme not in FUSED_SCHEMES or run.K_diagonal is None \
            or task.orientation_error in ("euler_zyz", "angle_axis"):
        return None
    kin, J = run.arm.compiled(), run.pose(q)[1]
    order = _pivot_order([J[r] for r in task.rows])
    cached = _LOOPS.setdefault(kin, {})
    if (task, run.scheme, order) not in cached:
        cached[task, run.scheme, order] = _generate_loop(kin, task, run.scheme, order, run.arm.label)
    return cached[task, run.scheme, order]


#: The generated loops of each arm's compiled kinematics (dropped with it), by (task, scheme, pivot order).
_LOOPS = weakref.WeakKeyDictionary()


def _pivot_order(A):
    """The rows in which Gaussian elimination with partial pivoting finds its pivots (the largest |entry| left in
    column k is in row order[k]) on the square matrix A: a tuple."""
    A = np.array(A, dtype=float)
    rest, order = list(range(len(A))), []
    for k in range(len(A)):
        r = max(rest, key=lambda i: abs(A[i, k]))
        rest.remove(r)
        order.append(r)
        if A[r, k]:
            A[rest] -= np.outer(A[rest, k] / A[r, k], A[r])
    return tuple(order)


def _operand(code):
    """A Python expression as an operand of generated code: None for a constant 0, "1" for a constant 1."""
    try:
        value = float(code)
    except ValueError:
        return code if code.isidentifier() else f"({code})"
    return None if value == 0 else "1" if value == 1 else f"({value!r})"


def _times(a, b):
    """The product of two operands of generated code, without a factor 1."""
    return b if a == "1" else a if b == "1" else f"{a} * {b}"


def _minus(a, b):
    """a − b in generated code, for an operand a that may be None (a constant 0)."""
    return f"{a} - {b}" if a else f"-{b}"


def _lu_lines(A, b, order):
    """Straight-line code for qd = A⁻¹ b by Gaussian elimination (LU), row ``order[k]`` pivoting column k.

    A (n × n) and b (n) are Python expressions; a constant 0 entry drops its terms and a constant 1 pivot its
    division (the structure of J, known when the code is made). The lines set qd0 … qd{n−1}, F2 = ‖A‖_F²,
    det = ± det A (the product of the pivots) and L2 = Σ l_ik² over the multipliers; a zero pivot raises
    ZeroDivisionError.
    """
    n = len(A)
    a = {(i, j): _operand(A[i][j]) for i in range(n) for j in range(n)}
    y = [_operand(c) for c in b]
    lines = [f"F2 = {' + '.join(_times(c, c) for c in a.values() if c is not None) or '0.0'}"]
    pivots, squares, rest = [], [], list(range(n))
    for k, r in enumerate(order):
        rest.remove(r)
        if a[r, k] != "1":
            pivots.append(a[r, k] or "0.0")
            lines.append(f"i{k} = 1.0 / {a[r, k] or '0.0'}")
        for i in [i for i in rest if a[i, k] is not None]:
            mult = a[i, k] if a[r, k] == "1" else f"l{i}{k}"
            lines += [f"{mult} = {a[i, k]} * i{k}"] if mult != a[i, k] else []
            squares.append(_times(mult, mult))
            for j in [j for j in range(k + 1, n) if a[r, j] is not None]:
                lines.append(f"a{i}{j} = {_minus(a[i, j], _times(mult, a[r, j]))}")
                a[i, j] = f"a{i}{j}"
            if y[r] is not None:
                lines.append(f"y{i} = {_minus(y[i], _times(mult, y[r]))}")
                y[i] = f"y{i}"
    for k in reversed(range(n)):  # back substitution, U qd = y
        r = order[k]
        s = " - ".join([y[r] or "0.0", *(_times(a[r, j], f"qd{j}") for j in range(k + 1, n) if a[r, j] is not None)])
        lines.append(f"qd{k} = {s}" if a[r, k] == "1" else f"qd{k} = ({s}) * i{k}")
    return lines + [f"det = {' * '.join(pivots) or '1.0'}", f"L2 = {' + '.join(squares) or '0.0'}"]


def _accepted(n):
    """The test (an expression of :func:`_lu_lines`' names and tol2 = tol²) that accepts the LU's q̇ and
    σ_min / max(σ_max, 1) ≥ tol without an SVD: small multipliers, Σ l² ≤ 100, so each |l| ≤ 10 (every pivot at
    least 0.1 of its column: threshold partial pivoting), and the bound σ_min ≥ |det| (n−1)^((n−1)/2) / ‖A‖_F^(n−1)
    (AM–GM on σ_1² … σ_(n−1)², whose sum is at most ‖A‖_F²) with σ_max ≤ ‖A‖_F; strict, so that both sides
    underflowing to 0 refuses."""
    powers = " * ".join(["F2"] * (n - 1)) or "1.0"
    return f"L2 <= 100.0 and det * det * {float((n - 1) ** (n - 1))!r} > tol2 * {powers} * (F2 if F2 > 1.0 else 1.0)"


def _generate_loop(kin, task, scheme, order, label):
    """The source of :func:`_fused_loop`'s function, compiled."""
    n, m = kin.n, task.m
    q, qd, e, u = ([f"{s}{i}" for i in range(k)] for s, k in (("q", n), ("qd", n), ("e", m), ("u", m)))
    targets, error, x, ref, record = _measure_lines(kin, task)
    body = [*(line.strip() for line in kin.body), *error,
            *(f"u{i} = {r} + K{i} * e{i}" if scheme != "open_loop" else f"u{i} = {r}" for i, r in enumerate(ref)),
            *_solve_lines([[kin.J_code[r][c] for c in range(n)] for r in task.rows], u, order),
            f"if not ({' and '.join(f'abs({v}) * dt <= min_step' for v in qd)}):", "    return k",
            f"table += ({', '.join(q + qd + x + e + record)},)",
            *(f"{a} += {b} * dt" for a, b in zip(q, qd, strict=True))]
    source = "\n".join([
        "def loop(table, q, N, dt, XD, XDOT, RD, WD, K, min_step, tol):",
        f"    {', '.join(q)}, = q", f"    {', '.join(f'K{i}' for i in range(m))}, = K", "    tol2 = tol * tol",
        f"    for {', '.join(targets)} in zip(range(N + 1), XD, XDOT{', RD, WD' if task.name == 'pose' else ''}):",
        *("        " + line for line in body), "    return N + 1"])
    namespace = {"math": math, "_solve": _solve, "_relative_rotation": _relative_rotation, "_vex2": _vex2,
                 "_error_angle": _error_angle, "_quaternion": _quaternion}
    exec(compile(source, f"<robmod generated CLIK loop of {label}>", "exec"), namespace)  # noqa: S102
    return namespace["loop"]


def _measure_lines(kin, task):
    """The generated loop's x_e and e = x_d − x_e (for a 6-D pose e_O by the quaternion, eq. (3.91)): its loop
    targets, the lines, x_e, ẋ_d (ω_d for e_O) row by row, and what the table records after q, q̇, x, e."""
    m = task.m
    xd, xdot = [f"xd{i}" for i in range(m)], [f"xdot{i}" for i in range(m)]
    t = [_operand(c) or "0.0" for c in kin.T_code]
    targets = ["k", f"({', '.join(xd)})", f"({', '.join(xdot)})"]
    if task.name == "pose":
        R_e = [t[0], t[1], t[2], t[4], t[5], t[6], t[8], t[9], t[10]]
        lines = [f"R_e = (({', '.join(R_e[:3])}), ({', '.join(R_e[3:6])}), ({', '.join(R_e[6:])}))",
                 "M = _relative_rotation(R_e, R_d)", "v = _vex2(M)", "angle = _error_angle(M, v)",
                 *(f"e{i} = xd{i} - {t[j]}" for i, j in enumerate((3, 7, 11))), "e3, e4, e5 = _quaternion(M, v)"]
        return ([*targets, "R_d", "(wd0, wd1, wd2)"], lines, [t[3], t[7], t[11], *xd[3:]],
                [*xdot[:3], "wd0", "wd1", "wd2"], ["angle", *R_e])
    lines = [*(f"xe{i} = {t[j]}" for i, j in enumerate(task.translation)),
             *([f"xe{task.yaw} = xd{task.yaw} + (math.atan2({t[4]}, {t[0]}) - xd{task.yaw} + math.pi) "
                "% (2 * math.pi) - math.pi"] if task.yaw is not None else []),
             *(f"e{i} = xd{i} - xe{i}" for i in range(m))]
    return targets, lines, [f"xe{i}" for i in range(m)], xdot, []


def _solve_lines(J, u, order):
    """The generated loop's q̇ = J_A⁻¹ u, eq. (3.72): the LU of :func:`_lu_lines` where :func:`_accepted` accepts it,
    else ``_solve`` (numpy's LU, the SVD near a singularity); the loop returns where J_A is near-singular."""
    n = len(J)
    return ["try:", *("    " + line for line in _lu_lines(J, u, order)), f"    accepted = {_accepted(n)}",
            "except ZeroDivisionError:", "    accepted = False",
            "if not accepted:",
            f"    qd, ratio = _solve([{', '.join('[' + ', '.join(row) + ']' for row in J)}], [{', '.join(u)}])",
            "    if qd is None or ratio < tol:", "        return k",
            f"    {', '.join(f'qd{i}' for i in range(n))}, = qd"]


def _table_result(run, table):
    """The Result of a generated loop from its flat table: per step q (n), q̇ (n), x (m), e (m) and, for a 6-D pose,
    the error angle and R_e (9, row-major)."""
    n, m = run.arm.n, run.task.m
    T = np.array(table).reshape(len(run.t), -1)
    Q, QD, X, E = np.split(T[:, :2 * (n + m)], np.cumsum([n, n, m]), axis=1)
    A = None
    if run.task.name == "pose":
        A, run.R_e = T[:, 2 * (n + m)], T[:, 2 * (n + m) + 1:].reshape(-1, 3, 3)
    return _result(run, Q, QD, X, E, A)


# --- the run ------------------------------------------------------------------------------------------------------

def _grid(T, dt):
    """t_k = k Δt, k = 0 … N with N Δt = T (a whole number of steps)."""
    for name, value in (("T", T), ("dt", dt)):
        if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
            raise TypeError(f"{name} must be a number of seconds; got {value!r}")
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"{name} must be a positive, finite number of seconds; got {value}")
    if dt > T:
        raise ValueError(f"need dt ≤ T; got T = {T}, dt = {dt}")
    steps = T / dt
    N = round(steps)
    if abs(steps - N) > 1e-9 * max(steps, 1.0):
        raise ValueError(f"T must be a whole number of steps dt: T/dt = {steps:.6g}; choose dt = T/{N} = {T / N:.6g} "
                         "(or another T)")
    return np.arange(N + 1) * (T / N)


def _reference(ref, t, task, arm):
    """x_d, ẋ_d, ẍ_d on the grid (finite: Reference.sample checks), of the task's width and within the arm's reach."""
    x_d, xdot_d, xddot_d = ref.sample(t)
    if x_d.shape[1] != task.m:
        raise ValueError(f"the reference gives {x_d.shape[1]} components; task '{task.name}' needs {task.m}")
    p = x_d[:, task.position]
    if p.shape[1]:
        o = arm.base[: p.shape[1], 3]
        dist = np.linalg.norm(p - o, axis=1)
        reach = arm.reach()
        if np.any(dist > reach * (1 + 1e-9)):
            k = int(np.argmax(dist > reach * (1 + 1e-9)))
            raise ValueError(f"the reference leaves the reach of {arm.label} at t = {t[k]:.4f} s: its position "
                             f"{np.round(p[k], 4).tolist()} is {dist[k]:.4g} m from the base, beyond the longest "
                             f"stretch of the arm ({reach:.4g} m); no scheme can follow it")
    return x_d, xdot_d, xddot_d


def _kinematics(arm, fast):
    """f(q0, …, q_{n-1}) → (T_e as 12 floats, J as 6 rows): the arm's generated code, or the numpy DH chain."""
    if not fast:
        def generic(*q):
            return arm.fkine(q)[:3].ravel().tolist(), arm.jacobian(q).tolist()
        return generic
    try:
        compiled = arm.compiled()
    except ImportError as exc:
        raise ImportError(f"clik.simulate(fast=True) generates the arm's kinematics code with sympy, which failed to "
                          f"import ({exc}): install sympy, or pass fast=False (the numpy DH chain, ~10× slower)"
                          ) from None
    return compiled.flat


def _setup(arm, ref, q0, scheme, task, K, T, dt, secondary, k0, orientation_error, KD, damping, fast):
    """Check the arguments, prepare the task and sample the reference on the grid: a _Run and q_0."""
    serial_arm(arm)
    if not hasattr(ref, "sample"):
        raise TypeError(f"ref must be a robmod.trajectory.Reference (e.g. traj.segment(...), traj.constant(x)); got "
                        f"{describe(ref)}")
    choice(scheme, SCHEMES, "scheme")
    if task is not None and not isinstance(task, str):
        raise TypeError(f"task must be the name of a task space (a str); got {describe(task)}")
    task = Task(choice(task or dk.task_of(arm), tuple(dk.TASKS), "task"), orientation_error)
    q = arm.check_q(q0, "q0")
    m, n = task.m, arm.n
    if q.ndim != 1:
        raise ValueError(f"q0 must be one configuration of {n} joints; got shape {q.shape}")
    if scheme in ("inverse", "open_loop", "second_order") and m != n:
        raise ValueError(f"scheme '{scheme}' needs a square J_A (m = n); task '{task.name}' has m = {m}, the arm "
                         f"n = {n}: use 'pseudo_inverse' (or 'transpose', 'dls') for a redundant arm")
    if m > n:
        raise ValueError(f"task '{task.name}' has m = {m} > n = {n} joints: the arm cannot follow it")
    for name, value in (("k0", k0), ("damping", damping)):
        if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)) \
                or not math.isfinite(value) or value < 0:
            raise ValueError(f"{name} must be a finite number ≥ 0; got {value!r}")
    if secondary is not None and (scheme != "pseudo_inverse" or not k0 > 0):
        raise ValueError("a secondary objective needs scheme='pseudo_inverse' and k0 > 0 "
                         f"(got scheme={scheme!r}, k0={k0})")
    if scheme == "second_order" and task.orientation_error in ("angle_axis", "quaternion"):
        raise ValueError("scheme 'second_order' works with an analytical Jacobian: use orientation_error='euler_zyz'")
    if scheme == "dls" and not damping > 0:
        raise ValueError(f"the damping factor must be positive; got {damping}")
    t = _grid(T, dt)
    dt = float(t[1] - t[0])
    K = _gain(np.eye(m) if K is None else K, m, "K")
    if scheme in ("inverse", "pseudo_inverse", "dls") and np.max(np.linalg.eigvalsh(K)) * dt >= 2:
        raise ValueError(f"the Euler step is unstable for this gain: e_(k+1) = (I − K Δt) e_k needs λ_max(K) Δt < 2; "
                         f"got {np.max(np.linalg.eigvalsh(K)) * dt:.3g}: lower K or dt")
    KD = _gain(2 * np.sqrt(np.diag(K)) if KD is None else KD, m, "KD") if scheme == "second_order" else None
    x_d, xdot_d, xddot_d = _reference(ref, t, task, arm)
    if scheme == "second_order" and xddot_d is None:
        raise ValueError("scheme 'second_order' needs the reference's xddot")
    R_d = w_d = None
    if task.name == "pose":
        R_d = ori.euler_zyz_to_rot(x_d[:, 3:]).tolist()
        w_d = np.einsum("kij,kj->ki", dk.T_euler(x_d[:, 3:]), xdot_d[:, 3:]).tolist()
    run = _Run(arm, task, scheme, _kinematics(arm, fast), K.tolist(), None if KD is None else KD.tolist(), dt, t,
               x_d.tolist(), xdot_d.tolist(), None if xddot_d is None else xddot_d.tolist(), R_d, w_d, secondary,
               float(k0), float(damping))
    return run, q.tolist()


def _check_step(run, k, qd):
    """Stop a run whose Euler step has blown up (a joint turning by more than MAX_STEP in one step), with the reason."""
    dt = run.dt
    if max(map(abs, qd)) * dt <= run.min_step or all(abs(v) * dt <= limit
                                                      for v, limit in zip(qd, run.max_step, strict=True)):
        return
    i = next(i for i, (v, limit) in enumerate(zip(qd, run.max_step, strict=True)) if not abs(v) * dt <= limit)
    v, unit = qd[i], "rad" if run.arm.revolute[i] else "m"
    raise DivergenceError(f"the CLIK diverged at t = {run.t[k]:.4f} s: {run.arm.joint_names[i]} would move by "
                          f"{abs(v) * dt:.3g} {unit} in one Euler step (q̇ = {v:.3g}, Δt = {dt:g}): "
                          "the gain is too high for Δt (for the transpose, Δt λ_max(J Jᵀ K) must stay below 2), or "
                          "the path asks for more than the arm can do")


def simulate(arm, ref, q0: ArrayLike, scheme: str = "inverse", task: str | None = None, K: ArrayLike | None = None,
             T: float = 4.0, dt: float = 1e-3, secondary=None, k0: float = 0.0, orientation_error: str = "euler_zyz",
             KD: ArrayLike | None = None, damping: float = 0.1, fast: bool = True) -> "Result":
    """Run a CLIK scheme (book 3.7) from q0 along the reference ``ref`` for 0 ≤ t ≤ T.

    Parameters
    ----------
    arm : SerialArm
        The manipulator.
    ref : robmod.trajectory.Reference
        x_d(t), ẋ_d(t) (and ẍ_d(t) for ``second_order``) in the task space.
    q0 : array_like, shape (n,)
        The initial configuration [rad, m].
    scheme : {"open_loop", "inverse", "pseudo_inverse", "transpose", "second_order", "dls"}
    task : str, optional
        The task space (:data:`robmod.differential.TASKS`); default the robot file's.
    K, KD : float, array_like (m,) or (m, m), optional
        The gain (K_P for ``second_order``, with K_D, default 2 √K_P) [1/s, 1/s²].
    T, dt : float
        Duration and Euler step [s]; T must be a whole number of steps.
    secondary, k0 : Objective, float
        A secondary objective (:mod:`robmod.objectives`) climbed with gain k₀ by the pseudo-inverse.
    orientation_error : {"euler_zyz", "angle_axis", "quaternion"}
        How a 6-D pose's orientation error is measured.
    damping : float
        The k of DLS.
    fast : bool
        Use the arm's generated kinematics (needs sympy once per arm) rather than the numpy DH chain.

    Returns
    -------
    Result
        The run on the grid t_k = k Δt.

    Raises
    ------
    ValueError, TypeError
        A bad argument (each message names it); a reference that leaves the arm's reach or is not finite.
    SingularityError
        J_A⁻¹ at a singularity (the message names t, q and the kind), with ``err.result`` up to there.
    DivergenceError
        A run that blew up, with ``err.result`` up to the last good step.

    Warnings are gathered over the run and each kind is issued once, with the first time it happened.
    """
    with _collector_paused():
        run, q = _setup(arm, ref, q0, scheme, task, K, T, dt, secondary, k0, orientation_error, KD, damping, fast)
        loop = _fused_loop(run, q) if fast else None
        if loop is not None:
            table = []
            if loop(table, q, len(run.t) - 1, run.dt, run.x_d, run.xdot_d, run.R_d, run.w_d, run.K_diagonal,
                    run.min_step, dk.NEAR_SINGULAR_TOL) == len(run.t):
                return _table_result(run, table)
        return _steps(run, q)  # the step loop runs the whole run, and says what stopped the generated one


@contextlib.contextmanager
def _collector_paused():
    """Python's cyclic garbage collector paused: a run makes some 10⁵ short-lived lists and no cycles, and each full
    collection they would trigger scans every object of the kernel (sympy's caches too), costing more than the run."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


def _steps(run, q):
    """The loop of :func:`simulate`: at each t_k the kinematics, the task's measure, one step of the scheme."""
    step, N, dt = _STEPS[run.scheme], len(run.t) - 1, run.dt
    scheme = run.scheme
    feedback = scheme != "open_loop"
    Q, QD, X, E, A = [], [], [], [], []
    qdot = [0.0] * run.arm.n
    error = None
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            if scheme == "second_order":  # start on the path's velocity: q̇_0 = J_A⁻¹(q_0) ẋ_d(0)
                run.q = q
                JA0 = run.measure(0, *run.pose(q), False)[2]
                qdot = run.inverse(0, JA0, run.xdot_d[0], "J_A⁻¹")
            kin, measure = run.kin, run.measure
            for k in range(N + 1):
                run.q = q
                Tf, J = kin(*q)
                x, e, JA, u, angle = measure(k, Tf, J, feedback)
                qdot, qddot = step(run, k, q, qdot, JA, e, u)
                _check_step(run, k, qdot)
                Q.append(q)
                QD.append(qdot)
                X.append(x)
                E.append(e)
                A.append(angle)
                if k < N:
                    q = [a + b * dt for a, b in zip(q, qdot, strict=True)]
                    if qddot is not None:
                        qdot = [a + b * dt for a, b in zip(qdot, qddot, strict=True)]
        except (SingularityError, DivergenceError) as err:
            err.result = _result(run, Q, QD, X, E, A) if Q else None
            error = err
    _reissue(caught, run, A)
    if error is not None:
        raise error
    return _result(run, Q, QD, X, E, A)


def _spherical_wrist(arm):
    """(the arm up to frame 4, whose end is the wrist point, and d_6) for an arm whose last three joints form a
    spherical wrist with R_6^3 = R_ZYZ(ϑ4, ϑ5, ϑ6), eq. (2.72); a ValueError for any other arm."""
    from .arm import SerialArm

    q = arm.random_q(3, seed=0)
    frames = arm.fkine_all(q) if arm.n == 6 else None
    ok = frames is not None and all(arm.revolute[3:].tolist())
    if ok:
        T_e = arm.fkine(q)
        o_w, a_e = frames[:, 4, :3, 3], T_e[:, :3, 2]
        d6 = np.einsum("ki,ki->k", T_e[:, :3, 3] - o_w, a_e)
        R36 = np.swapaxes(frames[:, 3, :3, :3], 1, 2) @ T_e[:, :3, :3]
        ok = (np.allclose(frames[:, 5, :3, 3], o_w, atol=1e-9) and np.allclose(d6, d6[0], atol=1e-9)
              and np.allclose(T_e[:, :3, 3] - o_w, d6[:, None] * a_e, atol=1e-9)
              and np.allclose(R36, ori.euler_zyz_to_rot(q[:, 3:]), atol=1e-9))
    if not ok:
        raise ValueError(f"decoupled needs six joints, the last three a spherical wrist with R_6^3 = R_ZYZ(ϑ4, ϑ5, ϑ6) "
                         f"(axes meeting at the wrist point, the tool along z_6); {arm.label} is not such an arm")
    return SerialArm(arm.links[:4], base=arm.base), float(d6[0])


def decoupled(arm, ref, q0: ArrayLike, K: ArrayLike = 500.0, T: float = 4.0, dt: float = 1e-3) -> "Result":
    """CLIK by kinematic decoupling for an arm with a spherical wrist (book 2.12.2 and 3.7; slides 002 "Euler Angles").

    Position by the arm: the first three joints follow the wrist point p_W,d = p_d − d_6 a_d with the closed-loop
    inverse Jacobian of the wrist point, q̇_P = J_W⁻¹(q_P)(ṗ_W,d + K e_W), ṗ_W,d = ṗ_d − d_6 ω_d × a_d, Euler steps.
    Orientation by the wrist: at every step q_O = [ϑ4, ϑ5, ϑ6] are the ZYZ angles of R_3ᵀ(q_P) R_d (the branch and
    2π shift nearest the previous ones), eq. (2.74), so the orientation is exact once the wrist point is.

    Parameters
    ----------
    arm : SerialArm
        Six joints, the last three a spherical wrist (e.g. ``anthropomorphic_spherical_wrist``).
    ref : robmod.trajectory.Reference
        x_d = [p_d; φ_d] (ZYZ angles) and ẋ_d, as for ``simulate(..., task="pose")``.
    q0 : array_like, shape (6,)
        The initial configuration [rad].
    K : float, array_like (3,) or (3, 3)
        The gain of the wrist point's error [1/s].
    T, dt : float
        Duration and Euler step [s]; T must be a whole number of steps.

    Returns
    -------
    Result
        scheme ``"decoupled"``, task ``"pose"``: x = [p_e; φ_e], e = x_d − x; q̇ of the wrist joints is the
        difference of consecutive steps (the last one repeated).

    Raises
    ------
    ValueError, TypeError
        A bad argument, an arm without a spherical wrist, a reference of the wrong width.
    SingularityError
        J_W⁻¹ at a singularity of the arm (shoulder or elbow).
    """
    serial_arm(arm)
    if not hasattr(ref, "sample"):
        raise TypeError(f"ref must be a robmod.trajectory.Reference; got {describe(ref)}")
    wrist, d6 = _spherical_wrist(arm)
    q = arm.check_q(q0, "q0")
    if q.shape != (6,):
        raise ValueError(f"q0 must be one configuration of 6 joints; got shape {q.shape}")
    t = _grid(T, dt)
    dt, K = float(t[1] - t[0]), _gain(K, 3, "K")
    if np.max(np.linalg.eigvalsh(K)) * dt >= 2:
        raise ValueError(f"the Euler step is unstable for this gain: λ_max(K) Δt = "
                         f"{np.max(np.linalg.eigvalsh(K)) * dt:.3g} must stay below 2: lower K or dt")
    x_d, xdot_d, _ = _reference(ref, t, Task("pose", "euler_zyz"), arm)
    R_d = ori.euler_zyz_to_rot(x_d[:, 3:])
    w_d = np.einsum("kij,kj->ki", dk.T_euler(x_d[:, 3:]), xdot_d[:, 3:])
    p_w = x_d[:, :3] - d6 * R_d[:, :, 2]                                          # p_W,d = p_d − d6 a_d
    pdot_w = xdot_d[:, :3] - d6 * np.cross(w_d, R_d[:, :, 2])
    Q = np.empty((len(t), 6))
    Q[0] = q
    for k in range(len(t) - 1):  # the position loop: the wrist point moves with ϑ1, ϑ2, ϑ3 only
        q_arm = np.r_[Q[k, :3], 0.0]
        e_w = p_w[k] - wrist.fkine(q_arm)[:3, 3]
        qdot_p, ratio = _solve(wrist.jacobian(q_arm)[:3, :3].tolist(), (pdot_w[k] + K @ e_w).tolist())
        if ratio < dk.NEAR_SINGULAR_TOL:
            where = f" at t = {t[k]:.4f} s, q = {np.round(Q[k], 4).tolist()}"
            dk.conditioning(ratio, "J_W⁻¹ of the wrist point", where)
        Q[k + 1, :3] = Q[k, :3] + dt * np.array(qdot_p)
    R_3 = wrist.fkine_all(np.c_[Q[:, :3], np.zeros(len(t))])[:, 3, :3, :3]  # ϑ4 does not move R_3
    R36 = np.swapaxes(R_3, 1, 2) @ R_d                                        # R_3ᵀ R_d: the wrist's rotation
    first = nearest_euler_zyz(R36[0], q[3:])                                  # q0's wrist angles pick the branch
    q_o = np.unwrap(ori.rot_to_euler_zyz(R36, "positive" if math.sin(first[1]) >= 0 else "negative",
                                         assume_valid=True), axis=0)         # continuous along the run
    Q[:, 3:] = q_o + (first - q_o[0])                                         # shifted by 2π k onto q0's
    T_e = arm.fkine(Q)
    R_e = T_e[:, :3, :3]
    x = np.c_[T_e[:, :3, 3], nearest_euler_zyz(R_e, x_d[:, 3:])]
    M = R_e @ np.swapaxes(R_d, 1, 2)
    v = np.stack([M[:, 1, 2] - M[:, 2, 1], M[:, 2, 0] - M[:, 0, 2], M[:, 0, 1] - M[:, 1, 0]], -1)
    angle = np.arctan2(0.5 * np.linalg.norm(v, axis=1), 0.5 * (np.trace(M, axis1=1, axis2=2) - 1))
    qdot = np.diff(Q, axis=0, append=Q[-1:] + (Q[-1:] - Q[-2:-1])) / dt
    return Result(t, Q, qdot, x, x_d, x_d - x, "decoupled", "pose", "euler_zyz", None, [0, 1, 2], [3, 4, 5], angle)


def _reissue(caught, run, angles):
    """Each kind of warning of the run once, the first of its kind, with how many steps had one like it."""
    first = {}
    for w in caught:
        key = (w.category, str(w.message).split(" at t = ")[0])
        first.setdefault(key, [w, 0])[1] += 1
    if run.task.orientation_error == "angle_axis" and angles and max(a for a in angles if a is not None) > \
            ANGLE_AXIS_RANGE:
        k = next(i for i, a in enumerate(angles) if a > ANGLE_AXIS_RANGE)
        warnings.warn(f"the orientation error exceeds π/2 (ϑ = {angles[k]:.4g} rad at t = {run.t[k]:.4f} s), where the "
                      "angle/axis error r sin ϑ shrinks again as ϑ grows: the run may settle up to a half turn away "
                      "(orientation_error_norm shows the true angle); use orientation_error='quaternion'",
                      ConvergenceWarning, stacklevel=4)
    for (category, _), (w, count) in first.items():
        more = f" (and at {count - 1} more steps)" if count > 1 else ""
        warnings.warn(f"{w.message}{more}", category, stacklevel=4)  # _reissue, _steps, simulate, its caller


def _result(run, Q, QD, X, E, A):
    task, n = run.task, len(Q)
    X = np.array(X)
    if task.name == "pose" and task.orientation_error != "euler_zyz":
        X[:, 3:] = nearest_euler_zyz(np.array(run.R_e[:n]), np.array(run.x_d[:n])[:, 3:])
    w = run.secondary.value(np.array(Q)) if run.secondary is not None else None
    angle = np.array(A, dtype=float) if task.name == "pose" else None
    return Result(run.t[:n], np.array(Q), np.array(QD), X, np.array(run.x_d[:n]), np.array(E), run.scheme, task.name,
                  task.orientation_error, w, task.position, task.orientation, angle)
