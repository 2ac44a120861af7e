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

Schemes (``scheme=``): ``open_loop`` q̇ = J_A⁻¹ ẋ_d; ``inverse`` q̇ = J_A⁻¹(ẋ_d + K e); ``pseudo_inverse``
q̇ = J_A†(ẋ_d + K e) + (I − J_A†J_A) k₀ (∂w/∂q)ᵀ; ``transpose`` q̇ = J_Aᵀ K e; ``dls`` q̇ = J_A*(ẋ_d + K e)
with J* = Jᵀ(J Jᵀ + k² I)⁻¹; ``second_order`` q̈ = J_A⁻¹(ẍ_d + K_D ė + K_P e − J̇_A q̇). For a 6-D pose the
orientation error (``orientation_error=``) is by ZYZ Euler angles, by angle/axis (with L) or by unit quaternion.
"""

import math
from dataclasses import dataclass, field

import numpy as np

from . import differential as dk
from . import orientation as ori
from ._checks import choice, warn
from .errors import KinematicSingularityWarning, SingularityError

SCHEMES = ("open_loop", "inverse", "pseudo_inverse", "transpose", "second_order", "dls")
ORIENTATION_ERRORS = ("euler_zyz", "angle_axis", "quaternion")
SINGULAR_TOL = 1e-10  # 1 / (1-norm condition number) of J_A (or J_A J_Aᵀ) below which it is singular
NEAR_SINGULAR_TOL = 1e-6  # … and below which a KinematicSingularityWarning says so


def _nearest_zyz(R, phi_ref):
    """The ZYZ angles of R (either branch, any 2π shift) nearest to ``phi_ref``: a continuous φ_e(t), batched."""
    cands = np.stack([ori.zyz_unchecked(R, b)[0] for b in ("positive", "negative")])
    cands = phi_ref + ori.wrap(cands - phi_ref)
    pick = np.argmin(np.abs(cands - phi_ref).sum(axis=-1), axis=0)
    return np.take_along_axis(cands, np.asarray(pick)[None, ..., None], axis=0)[0]


class _RepresentationSingular(Exception):
    """Raised inside a step where the ZYZ angles of R_e have sin ϑ = 0 (turned into a SingularityError)."""


class _Task:
    """One task space: how x, e and the Jacobian used by the schemes come from the pose T_e and J."""

    def __init__(self, name, orientation_error):
        self.name, self.rows = name, list(dk.TASKS[name])
        self.rows_T = [min(r, 2) for r in self.rows]
        self.m = len(self.rows)
        self.angle = {"planar_pose": 2, "position_yaw": 3}.get(name)
        self.pose = name == "pose"
        self.orientation_error = orientation_error if self.pose else None
        self.position = [i for i, r in enumerate(self.rows) if r < 3]
        self.orientation = [i for i, r in enumerate(self.rows) if r >= 3]

    def prepare(self, xd, xdot):
        """Per-grid quantities of the reference, computed once: R_d, ω_d and Q_d (sign-continuous) for a pose."""
        if self.orientation_error in ("angle_axis", "quaternion"):
            self.Rd = ori.euler_zyz_to_rot(xd[:, 3:])
            self.wd = np.einsum("kij,kj->ki", dk.T_euler(xd[:, 3:]), xdot[:, 3:])
            Qd = ori.quat_unchecked(self.Rd)
            flip = np.cumprod(np.where(np.sum(Qd[1:] * Qd[:-1], axis=1) < 0, -1.0, 1.0))
            self.Qd = Qd * np.r_[1.0, flip][:, None]

    def measure(self, T, xd):
        """x_e: the task coordinates of T (angles continuous with the desired ones)."""
        if self.pose:
            if self.orientation_error != "euler_zyz":  # φ_e is only recorded: filled in after the run
                return np.concatenate([T[:3, 3], xd[3:]])
            return np.concatenate([T[:3, 3], _nearest_zyz(T[:3, :3], xd[3:])])
        if self.angle is None:
            return T[self.rows_T, 3]
        x = T[self.rows_T, 3]  # the angle's row index is clamped to 2 here: overwritten just below
        yaw, ref = math.atan2(T[1, 0], T[0, 0]), float(xd[self.angle])
        x[self.angle] = ref + (yaw - ref + math.pi) % (2 * math.pi) - math.pi
        return x

    def errors(self, k, T, J, x, xd, xdot_d, K, feedback):
        """(e, the Jacobian the scheme inverts, the command u with q̇ = J⁻¹ u) at step k."""
        e = xd - x
        if not self.pose:
            return e, J[self.rows], xdot_d + (K @ e if feedback else 0.0)
        if self.orientation_error == "euler_zyz":
            if abs(math.sin(x[4])) < 1e-10:
                raise _RepresentationSingular
            JA = np.linalg.solve(dk.T_A(x[3:]), J)  # J_A = T_A⁻¹(φ_e) J
            return e, JA, xdot_d + (K @ e if feedback else 0.0)
        Rd, Re, wd = self.Rd[k], T[:3, :3], self.wd[k]
        if self.orientation_error == "angle_axis":
            eo = 0.5 * sum(np.cross(Re[:, c], Rd[:, c]) for c in range(3))
            L = -0.5 * sum(ori.skew(Rd[:, c]) @ ori.skew(Re[:, c]) for c in range(3))
            e = np.r_[e[:3], eo]
            Ke = K @ e if feedback else np.zeros(6)
            u = np.r_[xdot_d[:3] + Ke[:3], np.linalg.solve(L, L.T @ wd + Ke[3:])]
        else:  # unit quaternion: e_O = η_e ε_d − η_d ε_e − S(ε_d) ε_e
            Qd, Qe = self.Qd[k], ori.quat_unchecked(Re)
            Qe = Qe if Qd @ Qe >= 0 else -Qe
            eo = Qe[0] * Qd[1:] - Qd[0] * Qe[1:] - np.cross(Qd[1:], Qe[1:])
            e = np.r_[e[:3], eo]
            Ke = K @ e if feedback else np.zeros(6)
            u = np.r_[xdot_d[:3] + Ke[:3], wd + Ke[3:]]
        return e, J, u


@dataclass
class Result:
    """A CLIK run on the grid t (N+1,): q, q̇ (N+1, n); x, x_d, e (N+1, m); w (N+1,) with a secondary objective."""

    t: np.ndarray
    q: np.ndarray
    qdot: np.ndarray
    x: np.ndarray
    x_d: np.ndarray
    e: np.ndarray
    scheme: str
    task: str
    orientation_error: str | None = None
    w: np.ndarray | None = None
    position: list = field(default_factory=list)
    orientation: list = field(default_factory=list)

    @property
    def position_error(self):
        """‖e_P(t)‖, the norm of the position error."""
        return np.linalg.norm(self.e[:, self.position], axis=1)

    @property
    def orientation_error_norm(self):
        """|e_O(t)| (the angle error of a planar pose, the norm of e_O for a 6-D pose), zeros without orientation."""
        if not self.orientation:
            return np.zeros(len(self.t))
        return np.linalg.norm(self.e[:, self.orientation], axis=1)

    def summary(self):
        """max ‖e_P‖, max |e_O|, the final error and the final q: one row of the slides' comparison table."""
        return {"scheme": self.scheme, "task": self.task, "max |e_P|": float(self.position_error.max()),
                "max |e_O|": float(self.orientation_error_norm.max()),
                "final |e_P|": float(self.position_error[-1]), "final q": self.q[-1].copy()}


def _gain(K, m, name):
    K = np.asarray(K, dtype=float)
    if K.ndim == 0:
        K = K * np.eye(m)
    elif K.ndim == 1:
        K = np.diag(K)
    if K.shape != (m, m):
        raise ValueError(f"{name} must be a scalar, a vector of {m} gains or an {m} × {m} matrix; got shape {K.shape}")
    if not np.allclose(K, K.T) or np.min(np.linalg.eigvalsh(0.5 * (K + K.T))) <= 0:
        raise ValueError(f"{name} must be symmetric positive definite, or the error does not converge "
                         f"(your CLIK would diverge); got eigenvalues {np.round(np.linalg.eigvals(K), 4).tolist()}")
    return K


def _kinematics(arm, fast):
    """f(q) → (T_e 3×4, J 6×n): generated code (cached on the arm) when ``fast``, else the generic DH chain."""
    if not fast:
        return lambda q: (arm.fkine(q)[:3], arm.jacobian(q))
    if getattr(arm, "_compiled_kinematics", None) is None:
        from . import symbolic  # sympy only when a fast CLIK is first asked for

        arm._compiled_kinematics = symbolic.compile_kinematics(arm)
    return arm._compiled_kinematics


def _inverse3(G):
    """Inverse and a condition estimate of a 2×2 or 3×3 matrix by the adjugate (Python floats: no numpy overhead)."""
    if len(G) == 2:
        (a, b), (c, d) = G
        det = a * d - b * c
        adj = [[d, -b], [-c, a]]
    else:
        (a, b, c), (d, e, f), (g, h, i) = G
        adj = [[e * i - f * h, c * h - b * i, b * f - c * e],
               [f * g - d * i, a * i - c * g, c * d - a * f],
               [d * h - e * g, b * g - a * h, a * e - b * d]]
        det = a * adj[0][0] + b * adj[1][0] + c * adj[2][0]
    if det == 0.0:
        return None, math.inf
    inv = [[x / det for x in row] for row in adj]
    g, h = sum(G, []), sum(inv, [])  # entries; n max|G| max|G⁻¹| bounds the 1-norm condition number within n
    return inv, len(G) * max(max(g), -min(g)) * max(max(h), -min(h))


def _inverse(G, t, q, arm, what):
    """G⁻¹, or SingularityError (naming t, q and the kind) where G is singular to round-off (1-norm condition)."""
    if len(G) <= 3:
        Ginv, cond = _inverse3(G.tolist())
        Ginv = np.array(Ginv) if Ginv is not None else None
    else:
        try:
            Ginv = np.linalg.inv(G)
            cond = np.abs(G).sum(axis=0).max() * np.abs(Ginv).sum(axis=0).max()
        except np.linalg.LinAlgError:
            cond = math.inf
    if 1.0 / NEAR_SINGULAR_TOL < cond < 1.0 / SINGULAR_TOL:
        warn(f"{what} is close to a singularity at t = {t:.4f} s (condition number ≈ {cond:.2g}): the joint "
                      "velocities are large; consider scheme='dls'", KinematicSingularityWarning)
    if not cond < 1.0 / SINGULAR_TOL:
        kinds = dk.singularities(arm, q, tol=1e-6) if arm.spec else []
        named = f" ({', '.join(kinds)} singularity)" if kinds else ""
        raise SingularityError(f"{what} is singular at t = {t:.4f} s, q = {np.round(q, 4).tolist()}{named}; "
                               "use scheme='dls' to pass through a singularity")
    return Ginv


def _check_run(arm, tk, scheme, q, T, dt, secondary, k0, damping):
    """The combinations of arguments that cannot run, each refused with the reason."""
    m, n = tk.m, arm.n
    if q.ndim != 1:
        raise ValueError(f"q0 must be one configuration of {n} joints; got shape {q.shape}")
    if not (T > 0 and dt > 0 and dt <= T):
        raise ValueError(f"need 0 < dt ≤ T; got T = {T}, dt = {dt}")
    if scheme in ("inverse", "second_order") and m != n:
        raise ValueError(f"scheme '{scheme}' needs a square J_A (m = n); task '{tk.name}' has m = {m}, the arm n = "
                         f"{n}: use 'pseudo_inverse' (or 'transpose', 'dls') for a redundant arm")
    if m > n:
        raise ValueError(f"task '{tk.name}' has m = {m} > n = {n} joints: the arm cannot follow it")
    if secondary is not None and (scheme != "pseudo_inverse" or not k0 > 0):
        raise ValueError("a secondary objective needs scheme='pseudo_inverse' and k0 > 0 "
                         f"(got scheme={scheme!r}, k0={k0})")
    if scheme == "second_order" and tk.orientation_error in ("angle_axis", "quaternion"):
        raise ValueError("scheme 'second_order' works with an analytical Jacobian: use orientation_error='euler_zyz'")
    if scheme == "dls" and not damping > 0:
        raise ValueError(f"the damping factor must be positive; got {damping}")


def _first_order(scheme, JA, u, Ke, damping, secondary, k0, t, q, arm):
    """q̇ of a first-order scheme: J_Aᵀ K e, J_A* u (DLS), J_A⁻¹ u, or J_A† u + (I − J_A†J_A) k₀ ∇w."""
    if scheme == "transpose":
        return JA.T @ Ke
    if scheme == "dls":
        return dk.dls(JA, damping) @ u
    if JA.shape[0] == JA.shape[1]:
        return _inverse(JA, t, q, arm, "J_A") @ u
    Jp = JA.T @ _inverse(JA @ JA.T, t, q, arm, "J_A J_Aᵀ")
    if secondary is None:
        return Jp @ u
    g = secondary.gradient(q)
    return Jp @ u + k0 * (g - Jp @ (JA @ g))


def _check_step(qd, dt, t):
    """Stop a run whose Euler step has blown up, with the reason (the gain is too high for Δt)."""
    step = np.abs(qd).max() * dt
    if not step < 1e3:  # a step of a thousand radians (or metres), or no number at all
        raise ValueError(f"the CLIK diverged at t = {t:.4f} s (|q̇| Δt = {step:.3g}): the Euler step Δt = {dt} is "
                         "too long for the gain K (for the transpose, Δt λ_max(J Jᵀ K) must stay below 2): "
                         "lower K or Δt")


def simulate(arm, ref, q0, scheme="inverse", task=None, K=None, T=4.0, dt=1e-3, secondary=None, k0=0.0,
             orientation_error="euler_zyz", KD=None, damping=0.1, fast=True):
    """Run a CLIK scheme (book 3.7) from q0 along the reference ``ref`` for 0 ≤ t ≤ T: a :class:`Result`.

    ``task`` names the task space (default: the robot file's); ``K`` is the gain (K_P for ``second_order``,
    with ``KD``); ``secondary`` an objective from :mod:`robmod.objectives` climbed with gain ``k0`` by the
    pseudo-inverse; ``damping`` the k of DLS. A singular J_A⁻¹ raises SingularityError naming t and q.
    """
    choice(scheme, SCHEMES, "scheme")
    task = task or dk.task_of(arm)
    choice(task, tuple(dk.TASKS), "task")
    if task == "pose":
        choice(orientation_error, ORIENTATION_ERRORS, "orientation_error")
    tk = _Task(task, orientation_error)
    q = arm.check_q(q0, "q0").copy()
    _check_run(arm, tk, scheme, q, T, dt, secondary, k0, damping)
    m, n = tk.m, arm.n
    K = _gain(np.diag([1.0] * m) if K is None else K, m, "K")
    KD = _gain(2 * np.sqrt(np.diag(K)) if KD is None else KD, m, "KD") if scheme == "second_order" else None

    N = int(round(T / dt))
    t = np.arange(N + 1) * dt
    xd_all, xdot_all, xddot_all = ref.sample(t)
    if xd_all.shape[1] != m:
        raise ValueError(f"the reference gives {xd_all.shape[1]} components; task '{task}' needs {m}")
    if scheme == "second_order" and xddot_all is None:
        raise ValueError("scheme 'second_order' needs the reference's xddot")
    kin = _kinematics(arm, fast)
    tk.prepare(xd_all, xdot_all)
    Q, QD = np.empty((N + 1, n)), np.empty((N + 1, n))
    X, E = np.empty((N + 1, m)), np.empty((N + 1, m))
    Rs = np.empty((N + 1, 3, 3)) if tk.pose else None
    qd = np.zeros(n)
    feedback = scheme != "open_loop"
    if scheme == "second_order":  # start on the path's velocity: q̇_0 = J_A⁻¹(q_0) ẋ_d(0)
        Te, J = kin(q)
        JA = tk.errors(0, Te, J, tk.measure(Te, xd_all[0]), xd_all[0], xdot_all[0], K, False)[1]
        qd = _inverse(JA, 0.0, q, arm, "J_A") @ xdot_all[0]
    try:
        for k in range(N + 1):
            Te, J = kin(q)
            x = tk.measure(Te, xd_all[k])
            e, JA, u = tk.errors(k, Te, J, x, xd_all[k], xdot_all[k], K, feedback)
            if scheme == "second_order":
                h = 1e-6  # J̇_A q̇ by a directional difference of J_A(q ± h q̇), with φ_e taken there
                Jp, Jm = (tk.errors(k, Ts, Js, tk.measure(Ts, xd_all[k]), xd_all[k], xdot_all[k], K, False)[1]
                          for Ts, Js in (kin(q + h * qd), kin(q - h * qd)))
                edot = xdot_all[k] - JA @ qd
                qdd = _inverse(JA, t[k], q, arm, "J_A") @ (xddot_all[k] + KD @ edot + K @ e - (Jp - Jm) @ qd / (2 * h))
            else:
                qd = _first_order(scheme, JA, u, K @ e, damping, secondary, k0, t[k], q, arm)
            _check_step(qd, dt, t[k])
            Q[k], QD[k], X[k], E[k] = q, qd, x, e
            if tk.pose:
                Rs[k] = Te[:3, :3]
            if k < N:
                q = q + qd * dt
                if scheme == "second_order":
                    qd = qd + qdd * dt
    except _RepresentationSingular:
        raise SingularityError(f"representation singularity at t = {t[k]:.4f} s, q = {np.round(q, 4).tolist()}: "
                               "the ZYZ angles of R_e have sin ϑ = 0, so J_A = T_A⁻¹ J does not exist (the arm itself "
                               "may be fine); use orientation_error='angle_axis' or 'quaternion'") from None
    if tk.pose and tk.orientation_error != "euler_zyz":
        X[:, 3:] = _nearest_zyz(Rs, xd_all[:, 3:])
    w = secondary.value(Q) if secondary is not None else None
    return Result(t, Q, QD, X, xd_all, E, scheme, task, tk.orientation_error, w, tk.position, tk.orientation)
