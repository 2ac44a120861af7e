"""Serial manipulators described by Denavit–Hartenberg tables (book 2.8–2.9).

``A_i^{i-1}(q_i) = Rot_z(ϑ_i) Trans_z(d_i) Trans_x(a_i) Rot_x(α_i)`` (eq. 2.52); the joint variable is
ϑ_i for a revolute joint and d_i for a prismatic one; a constant ``theta`` (revolute) or ``d``
(prismatic) in the table is the joint's offset. Every method takes a batch of configurations
``(..., n)`` and loops only over the n links, never over the batch.

>>> from robmod.arm import Link, SerialArm
>>> arm = SerialArm([Link(a=1.0), Link(a=1.0)])
>>> arm.fkine([0.0, np.pi / 2])[:3, 3].round(6)
array([1., 1., 0.])
"""

from dataclasses import dataclass

import numpy as np

from . import transforms
from ._checks import rotations

JOINT_TYPES = ("R", "P")


def _snap(x):
    """cos/sin of a constant angle with round-off removed (cos(π/2) = 0 exactly), so tables print clean."""
    return np.where(np.abs(x) < 1e-14, 0.0, np.where(np.abs(np.abs(x) - 1) < 1e-14, np.sign(x), x))


@dataclass(frozen=True)
class Link:
    """One row of a DH table: a_i, α_i, d_i, ϑ_i, the joint type ('R' or 'P') and optional joint limits."""

    a: float = 0.0
    alpha: float = 0.0
    d: float = 0.0
    theta: float = 0.0
    joint: str = "R"
    qlim: tuple | None = None

    def __post_init__(self):
        if self.joint not in JOINT_TYPES:
            raise ValueError(f"joint must be one of 'R' (revolute), 'P' (prismatic); got {self.joint!r}")
        for field in ("a", "alpha", "d", "theta"):
            value = getattr(self, field)
            if not isinstance(value, (int, float, np.floating, np.integer)) or not np.isfinite(value):
                raise ValueError(f"link field {field} must be a finite number; got {value!r}")
            object.__setattr__(self, field, float(value))
        if self.qlim is not None:
            lo, hi = (float(v) for v in self.qlim)
            if not lo < hi:
                raise ValueError(f"qlim must be [lower, upper] with lower < upper; got {list(self.qlim)}")
            object.__setattr__(self, "qlim", (lo, hi))

    @property
    def revolute(self):
        """True for a revolute joint (variable ϑ_i), False for a prismatic one (variable d_i)."""
        return self.joint == "R"


class SerialArm:
    """An open kinematic chain: DH links, an optional base transform T_0^b and tool transform T_e^n.

    ``fkine(q)`` gives T_e^b = T_0^b A_1^0(q_1) … A_n^{n-1}(q_n) T_e^n (eq. 2.50), ``fkine_all(q)`` every
    frame 0 … n (in the base frame b), ``points(q)`` the frame origins and the end-effector for drawing.
    """

    def __init__(self, links, base=None, tool=None, name="", title="", source="", first_joint=1, spec=None):
        self.links = tuple(links)
        if not self.links or not all(isinstance(link, Link) for link in self.links):
            raise ValueError("a SerialArm needs a non-empty sequence of Link objects")
        self.base = transforms.check(np.eye(4) if base is None else base, "base")
        self.tool = transforms.check(np.eye(4) if tool is None else tool, "tool")
        self.name, self.title, self.source = name, title, source
        self.first_joint = int(first_joint)
        self.spec = spec
        self._a = np.array([link.a for link in self.links])
        self._d = np.array([link.d for link in self.links])
        self._theta = np.array([link.theta for link in self.links])
        self._revolute = np.array([link.revolute for link in self.links])
        alpha = np.array([link.alpha for link in self.links])
        self._ca, self._sa = _snap(np.cos(alpha)), _snap(np.sin(alpha))

    @property
    def n(self):
        """Number of joints (degrees of freedom)."""
        return len(self.links)

    @property
    def joint_types(self):
        """The joint types as a string, e.g. 'RRP' for the spherical manipulator."""
        return "".join(link.joint for link in self.links)

    @property
    def joint_names(self):
        """The slides' joint variables: 'ϑ1', 'ϑ2', … for revolute and 'd3', … for prismatic joints."""
        return [("ϑ" if link.revolute else "d") + str(i + self.first_joint) for i, link in enumerate(self.links)]

    @property
    def qlim(self):
        """Joint limits as an ``(n, 2)`` array, nan where the robot file gives none."""
        return np.array([link.qlim if link.qlim is not None else (np.nan, np.nan) for link in self.links])

    @property
    def planar(self):
        """True when every joint is revolute about the base z axis (all α_i ∈ {0, π}): a planar arm."""
        return bool(np.all(self._revolute) and np.allclose(self._sa, 0.0)
                    and np.allclose(self.base[:3, 2], [0.0, 0.0, 1.0]))

    def check_q(self, q, name="q"):
        """``q`` as a float array ``(..., n)``; ValueError naming n and the shape that came otherwise."""
        arr = np.asarray(q, dtype=float)
        if arr.ndim == 0 or arr.shape[-1] != self.n:
            raise ValueError(f"{name} must have {self.n} joint values in its last axis for {self.label}; "
                             f"got shape {arr.shape}")
        if not np.all(np.isfinite(arr)):
            raise ValueError(f"{name} must be finite; it contains inf or nan")
        return arr

    @property
    def label(self):
        """A short name for messages: the robot's name, or 'this n-joint arm'."""
        return self.name or f"this {self.n}-joint arm"

    def dh_matrices(self, q):
        """A_i^{i-1}(q_i) for every link, eq. (2.52): ``(..., n)`` → ``(..., n, 4, 4)``."""
        q = self.check_q(q)
        theta = self._theta + np.where(self._revolute, q, 0.0)
        d = self._d + np.where(self._revolute, 0.0, q)
        ct, st = np.cos(theta), np.sin(theta)
        ca, sa = np.broadcast_to(self._ca, q.shape), np.broadcast_to(self._sa, q.shape)
        A = np.zeros(q.shape + (4, 4))
        A[..., 0, 0], A[..., 0, 1], A[..., 0, 2], A[..., 0, 3] = ct, -st * ca, st * sa, self._a * ct
        A[..., 1, 0], A[..., 1, 1], A[..., 1, 2], A[..., 1, 3] = st, ct * ca, -ct * sa, self._a * st
        A[..., 2, 1], A[..., 2, 2], A[..., 2, 3] = sa, ca, d
        A[..., 3, 3] = 1.0
        return A

    def fkine_all(self, q):
        """Frames 0 … n in the base frame, T_i^b = T_0^b A_1^0 … A_i^{i-1}: ``(..., n)`` → ``(..., n+1, 4, 4)``."""
        A = self.dh_matrices(q)
        frames = np.empty(A.shape[:-3] + (self.n + 1, 4, 4))
        frames[..., 0, :, :] = self.base
        for i in range(self.n):
            frames[..., i + 1, :, :] = frames[..., i, :, :] @ A[..., i, :, :]
        return frames

    def fkine(self, q):
        """End-effector pose T_e^b(q) = T_0^b T_n^0(q) T_e^n, eq. (2.50): ``(..., n)`` → ``(..., 4, 4)``."""
        return self.fkine_all(q)[..., -1, :, :] @ self.tool

    def jacobian(self, q, frame="base"):
        """Geometric Jacobian J(q), eq. (3.30): ``(..., n)`` → ``(..., 6, n)``, rows [ṗ_e; ω_e].

        Column i is [z_{i-1} × (p_e − p_{i-1}); z_{i-1}] for a revolute joint and [z_{i-1}; 0] for a prismatic
        one. ``frame="base"`` expresses it in the base frame; ``frame="end_effector"`` in the end-effector
        frame; a rotation matrix R_u (frame u in the base frame) gives J^u = diag(R_uᵀ, R_uᵀ) J, eq. (3.33).
        """
        q = self.check_q(q)
        frames = self.fkine_all(q)
        z, p = frames[..., :-1, :3, 2], frames[..., :-1, :3, 3]
        T = frames[..., -1, :, :] @ self.tool
        p_e = T[..., None, :3, 3]
        revolute = self._revolute[:, None]
        linear = np.where(revolute, np.cross(z, p_e - p), z)
        angular = np.where(revolute, z, 0.0)
        J = np.concatenate([np.swapaxes(linear, -1, -2), np.swapaxes(angular, -1, -2)], axis=-2)
        if isinstance(frame, str):
            if frame == "base":
                return J
            if frame != "end_effector":
                raise ValueError(f"frame must be one of 'base', 'end_effector' or a 3×3 rotation; got {frame!r}")
            R_u = T[..., :3, :3]
        else:
            R_u = rotations(frame, "frame")
        Rt = np.swapaxes(R_u, -1, -2)
        return np.concatenate([Rt @ J[..., :3, :], Rt @ J[..., 3:, :]], axis=-2)

    def points(self, q):
        """Origins of frames 0 … n and the end-effector, for drawing the arm: ``(..., n+2, 3)``."""
        frames = self.fkine_all(q)
        tip = (frames[..., -1, :, :] @ self.tool)[..., None, :3, 3]
        return np.concatenate([frames[..., :3, 3], tip], axis=-2)

    def skeleton(self, q):
        """The arm as drawn: base, then for each link the point o_{i-1} + d_i z_{i-1} (the offset along the joint
        axis, where d_i ≠ 0) and o_i, then the end-effector — so a SCARA's column stands upright: ``(..., k, 3)``."""
        frames = self.fkine_all(q)
        o, z = frames[..., :3, 3], frames[..., :3, 2]
        d = self._d + np.where(self._revolute, 0.0, self.check_q(q))
        pts = [o[..., 0, :]]
        for i in range(self.n):
            if np.any(np.abs(d[..., i]) > 1e-12):
                pts.append(o[..., i, :] + d[..., i, None] * z[..., i, :])
            pts.append(o[..., i + 1, :])
        pts.append((frames[..., -1, :, :] @ self.tool)[..., :3, 3])
        return np.stack(pts, axis=-2)

    def random_q(self, size, seed=0):
        """``size`` configurations drawn uniformly within the joint limits (±π for a revolute joint without)."""
        lim = self.qlim
        missing = np.isnan(lim[:, 0])
        if np.any(missing & ~self._revolute):
            i = int(np.argmax(missing & ~self._revolute)) + self.first_joint
            raise ValueError(f"prismatic joint {i} of {self.label} has no qlim to sample within")
        lim[missing] = (-np.pi, np.pi)
        rng = np.random.default_rng(seed)
        return rng.uniform(lim[:, 0], lim[:, 1], size=np.atleast_1d(size).tolist() + [self.n])

    def __repr__(self):
        rows = [f"{self.title or 'SerialArm'} ({self.joint_types}, n = {self.n})"]
        rows.append(f"{'joint':>6} {'a':>9} {'alpha':>9} {'d':>9} {'theta':>9}  qlim")
        for i, link in enumerate(self.links):
            var = self.joint_names[i]
            theta = var if link.revolute else f"{link.theta:.4g}"
            d = var if not link.revolute else f"{link.d:.4g}"
            if link.revolute and link.theta:
                theta = f"{var}{link.theta:+.4g}"
            if not link.revolute and link.d:
                d = f"{var}{link.d:+.4g}"
            lim = "" if link.qlim is None else f"[{link.qlim[0]:.4g}, {link.qlim[1]:.4g}]"
            rows.append(f"{i + self.first_joint:>6} {link.a:>9.4g} {link.alpha:>9.4g} {d:>9} {theta:>9}  {lim}")
        return "\n".join(rows)
