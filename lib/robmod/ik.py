"""Closed-form inverse kinematics (book 2.12): every solution, labelled, or an error that says why not.

Each solver checks that the arm has the structure it solves (a ValueError names what differs), returns a
:class:`Solutions` (rows of ``q``, one per posture, with labels such as "shoulder right, elbow up"), and
raises a ValueError that says why when the target is out of reach. ``limits=True`` keeps only the
solutions within the robot file's joint limits (a revolute joint may be shifted by 2π to get there)::

    >>> from robmod import robots, ik
    >>> arm = robots.load("two_link_planar")
    >>> sols = ik.two_link_planar(arm, [1.0, 1.0])
    >>> sols.labels, sols.q.round(4)
    (('elbow down', 'elbow up'), array([[ 0.    ,  1.5708],
           [ 1.5708, -1.5708]]))
"""

from __future__ import annotations  # signatures show ArrayLike, not numpy's long Union (Shift-Tab help)

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from . import orientation as ori
from . import transforms
from ._checks import broadcast, describe, number, real_array, rotations, serial_arm, vectors, warn
from .arm import SerialArm
from .errors import KinematicSingularityWarning

BOUNDARY_TOL = 1e-9  # |cos| beyond 1 by less than this is the workspace boundary, not out of reach
SINGULARITY_TOL = 1e-6  # |sin ϑ2| or d3 [m] below which ik.spherical warns (as dk.singularities does)


@dataclass(frozen=True)
class Solutions:
    """All closed-form solutions of one IK problem: ``q`` of shape (k, n) and one label per row."""

    q: np.ndarray
    labels: tuple

    def __array__(self, dtype=None, copy=None):
        return np.asarray(self.q, dtype=dtype)

    def __len__(self):
        return len(self.q)

    def __getitem__(self, i):
        return self.q[i]

    def __iter__(self):
        return iter(self.q)

    @property
    def shape(self):
        """Shape (k, n) of the array of solutions."""
        return self.q.shape

    def __repr__(self):
        width = max(len(label) for label in self.labels) if self.labels else 0
        rows = [f"{label:<{width}}  {np.array2string(q, precision=4, suppress_small=True)}"
                for label, q in zip(self.labels, self.q, strict=True)]
        return f"Solutions ({len(self.q)}):\n" + "\n".join(rows)


def equivalent(arm: SerialArm, q1: ArrayLike, q2: ArrayLike, tol: float = 1e-9) -> np.ndarray:
    """True where two configurations are the same posture: revolute joints equal modulo 2π, prismatic equal."""
    q1, q2 = serial_arm(arm).check_q(q1, "q1"), arm.check_q(q2, "q2")
    broadcast(("q1", q1), ("q2", q2))
    tol = number(tol, "tol")
    d = np.where(arm.revolute, np.abs(ori.wrap(q1 - q2)), np.abs(q1 - q2))
    return np.all(d <= tol, axis=-1)


def _solutions(arm, joint_values, labels, limits):
    """Joint variables (ϑ_i or d_i) → q (offsets removed, angles wrapped), filtered by limits on request."""
    values = np.atleast_2d(np.asarray(joint_values, dtype=float))
    q = np.where(arm.revolute, ori.wrap(values - arm.offsets), values - arm.offsets)
    sols = Solutions(q, tuple(labels))
    return within_limits(arm, sols) if limits else sols


def within_limits(arm: SerialArm, sols: Solutions) -> Solutions:
    """The solutions whose joints lie within the robot file's qlim (revolute joints shifted by 2π if that helps).

    Raises a ValueError naming, for every solution, the first joint out of its range when none is left.
    """
    if not isinstance(sols, Solutions) or sols.q.ndim != 2 or sols.q.shape[1] != serial_arm(arm).n:
        raise TypeError(f"sols must be the Solutions of an ik solver for {getattr(arm, 'label', 'the arm')}; "
                        f"got {describe(sols)}")
    lim = arm.qlim
    keep, q_out, why = [], [], []
    for q, label in zip(sols.q, sols.labels, strict=True):
        q = q.copy()
        bad = None
        for i, link in enumerate(arm.links):
            lo, hi = lim[i]
            if np.isnan(lo):
                continue
            if link.revolute and not lo <= q[i] <= hi:  # the nearest 2π-equivalent angle above lo
                k = np.ceil((lo - q[i]) / (2 * np.pi))
                q[i] += 2 * np.pi * k if q[i] + 2 * np.pi * k <= hi else 0.0
            if not lo - 1e-12 <= q[i] <= hi + 1e-12:
                bad = f"{label}: {arm.joint_names[i]} = {q[i]:.4f} outside [{lo:.4f}, {hi:.4f}]"
                break
        if bad:
            why.append(bad)
        else:
            keep.append(label)
            q_out.append(q)
    if not keep:
        raise ValueError(f"no solution of {arm.label} lies within its joint limits: " + "; ".join(why))
    return Solutions(np.array(q_out), tuple(keep))


def _require(arm, solver, joints, alpha, a=None, d=None, tool_free=True, limits=False):
    """Check that ``arm`` has the structure the closed form assumes; ValueError naming the first mismatch."""
    if not isinstance(limits, (bool, np.bool_)):
        raise TypeError(f"limits must be True or False; got {describe(limits)}")
    if serial_arm(arm).joint_types != joints:
        raise ValueError(f"ik.{solver} solves a {joints} arm; {arm.label} is {arm.joint_types}")
    for name, want in (("alpha", alpha), ("a", a), ("d", d)):
        if want is None:
            continue
        for i, (link, w) in enumerate(zip(arm.links, want, strict=True)):
            if w is not None and not np.isclose(getattr(link, name), w, atol=1e-12):
                raise ValueError(f"ik.{solver} assumes {name}_{i + arm.first_joint} = {w:.4g}; "
                                 f"{arm.label} has {getattr(link, name):.4g}")
    if tool_free and not np.allclose(arm.tool[:3, 3], 0.0):
        raise ValueError(f"ik.{solver} needs a tool transform without translation; {arm.label} has "
                         f"p = {arm.tool[:3, 3].tolist()}")


def _in_base(arm, p):
    """Target position in frame 0 (undo the base transform)."""
    return transforms.apply(transforms.inverse(arm.base), p)


def _point(p, name="p"):
    """One target position: a finite (3,) float array (a stack of targets is refused: solve them one by one)."""
    p = vectors(p, 3, name)
    if p.shape != (3,):
        raise ValueError(f"{name} must be one point of shape (3,); got shape {p.shape} (solve a stack one by one)")
    return p


def _two_r(x, y, a1, a2, what, names=("a1", "a2")):
    """Both solutions (ϑ1, ϑ2) of the two-link planar arm reaching (x, y), eq. (2.83)–(2.86): rows s2 ≥ 0, s2 ≤ 0."""
    if not (a1 > 0 and a2 > 0):
        raise ValueError(f"the closed form needs link lengths {names[0]}, {names[1]} > 0; got {a1:.4g}, {a2:.4g}")
    if not (np.isfinite(x) and np.isfinite(y)):
        raise ValueError(f"{what} must be finite")
    r2 = x * x + y * y
    c2 = (r2 - a1 * a1 - a2 * a2) / (2 * a1 * a2)
    if abs(c2) > 1 + BOUNDARY_TOL:
        r = np.sqrt(r2)
        n1, n2 = names
        why = (f"{r:.4g} > {n1} + {n2} = {a1 + a2:.4g}" if c2 > 0
               else f"{r:.4g} < |{n1} − {n2}| = {abs(a1 - a2):.4g}")
        raise ValueError(f"{what} is out of reach (outside the workspace): its distance from the shoulder is {why}")
    c2 = np.clip(c2, -1.0, 1.0)
    if abs(abs(c2) - 1) < BOUNDARY_TOL:
        warn(f"{what} is on the workspace boundary (s2 = 0, an elbow singularity): the elbow-up and "
                      "elbow-down solutions coincide", KinematicSingularityWarning)
    if r2 < 1e-24:
        warn(f"{what} is on the first joint axis: ϑ1 is arbitrary (returning the solution with "
                      "ϑ1 from atan2(0, 0) = 0)", KinematicSingularityWarning)
    rows = []
    for s2 in (np.sqrt(1 - c2 * c2), -np.sqrt(1 - c2 * c2)):
        t1 = np.arctan2((a1 + a2 * c2) * y - a2 * s2 * x, (a1 + a2 * c2) * x + a2 * s2 * y)
        rows.append((t1, np.arctan2(s2, c2)))
    return np.array(rows)


_ELBOW = ("elbow down", "elbow up")  # s2 > 0 is the elbow-down posture (book 2.12.1)


def _base_yaw(arm, solver):
    """The base rotation of a planar arm about the vertical (its base z must be the world's z)."""
    if not np.allclose(arm.base[:3, 2], [0.0, 0.0, 1.0]):
        raise ValueError(f"ik.{solver} needs a base whose z axis is vertical (the arm's plane of motion is x-y)")
    return float(np.arctan2(arm.base[1, 0], arm.base[0, 0]))


def _planar(arm, p, solver, n):
    """Target of a planar arm: x, y in frame 0 (base undone), checking that a 3-D target is in the arm's plane."""
    p = real_array(p, "p", "a point [p_x, p_y] (or [p_x, p_y, p_z])")
    if p.shape not in ((2,), (3,)):
        raise ValueError(f"ik.{solver} takes p = [p_x, p_y] (or [p_x, p_y, p_z]); got shape {p.shape}")
    if not np.all(np.isfinite(p)):
        raise ValueError(f"p must be finite; got {p.tolist()}")
    _base_yaw(arm, solver)
    z = sum(link.d for link in arm.links[:n])
    if p.shape == (2,):  # a point of the plane of motion, x and y in the world (base b) frame
        p = np.r_[p, arm.base[2, 3] + z]
    p = _in_base(arm, p)
    if not np.isclose(p[2], z, atol=1e-9):
        raise ValueError(f"p must lie in the plane of motion: {arm.label} moves in the plane z = {z:.4g}; the "
                         f"target has z = {p[2]:.4g}")
    return p[0], p[1]


_SOLVER = """
    Returns
    -------
    Solutions
        ``q`` of shape (k, n), one row per posture [rad, m], and one label per row.

    Raises
    ------
    ValueError
        When the target is out of reach (the message says why), not finite or of the wrong shape, when the arm
        lacks the structure the closed form assumes, or when ``limits=True`` leaves no solution.
    TypeError
        When arm is not a SerialArm or a target is not an array of real numbers.

    Warns
    -----
    KinematicSingularityWarning
        At a singularity (a boundary, a shoulder, a wrist): the solutions coincide or a joint is arbitrary.
"""


def _solver(f):
    """Append the shared Returns/Raises/Warns sections of an IK solver to f's docstring."""
    f.__doc__ = (f.__doc__ or "") + _SOLVER
    return f


@_solver
def two_link_planar(arm: SerialArm, p: ArrayLike, limits: bool = False) -> Solutions:
    """Both postures (elbow down, elbow up) of a two-link planar arm reaching p, Sec. 2.12.1.

    Parameters
    ----------
    arm : SerialArm
        An RR arm with α1 = α2 = 0 (e.g. ``robots.load("two_link_planar")``).
    p : array_like, shape (2,) or (3,)
        The target [p_x, p_y] in the world frame [m] (a 3-D point must lie in the plane of motion).
    limits : bool
        Keep only the solutions within the robot file's joint limits.
    """
    _require(arm, "two_link_planar", "RR", alpha=(0.0, 0.0), limits=limits)
    x, y = _planar(arm, p, "two_link_planar", 2)
    a1, a2 = arm.links[0].a, arm.links[1].a
    return _solutions(arm, _two_r(x, y, a1, a2, f"p = [{x:.4g}, {y:.4g}]"), _ELBOW, limits)


@_solver
def three_link_planar(arm: SerialArm, x: ArrayLike, limits: bool = False) -> Solutions:
    """Both postures of a three-link planar arm reaching x = [p_x, p_y, φ], Sec. 2.12.1 (wrist point first).

    Parameters
    ----------
    arm : SerialArm
        An RRR arm with α_i = 0.
    x : array_like, shape (3,)
        The target [p_x, p_y, φ]: position [m] and orientation φ = ϑ1 + ϑ2 + ϑ3 [rad].
    limits : bool
        Keep only the solutions within the robot file's joint limits.
    """
    _require(arm, "three_link_planar", "RRR", alpha=(0.0, 0.0, 0.0), limits=limits)
    x = _point(x, "x = [p_x, p_y, φ]")
    a1, a2, a3 = (link.a for link in arm.links)
    phi = x[2] - _base_yaw(arm, "three_link_planar")
    x = np.r_[_planar(arm, x[:2], "three_link_planar", 3), phi]
    pw = x[:2] - a3 * np.array([np.cos(phi), np.sin(phi)])
    what = f"the wrist point p_W = p − a3 [cos φ, sin φ] = [{pw[0]:.4g}, {pw[1]:.4g}] (for φ = {phi:.4g})"
    t12 = _two_r(pw[0], pw[1], a1, a2, what)
    rows = np.column_stack([t12, phi - t12.sum(axis=1)])
    return _solutions(arm, rows, _ELBOW, limits)


def _spatial_elbow(p_wrist, a2, a3, what, names=("a2", "a3")):
    """The four (ϑ1, ϑ2, ϑ3) of the anthropomorphic arm's position problem, eq. (2.96)–(2.105), with labels."""
    px, py, pz = p_wrist
    rho = np.hypot(px, py)
    if rho < 1e-12:
        warn(f"{what} lies on the z0 axis (shoulder singularity): ϑ1 is arbitrary, returning "
                      "ϑ1 = 0 and π", KinematicSingularityWarning)
    base_angle = np.arctan2(py, px)
    rows, labels = [], []
    for shoulder, t1, r in (("shoulder right", base_angle, rho), ("shoulder left", base_angle + np.pi, -rho)):
        for k, (t2, t3) in enumerate(_two_r(r, pz, a2, a3, what, names)):
            elbow_up = (k == 1) == (shoulder == "shoulder right")  # row 1, s3 ≤ 0: the elbow above the shoulder–wrist
            # line; by row and shoulder, not by signs of s3 and r, which are ±0 on the boundary and on the z0 axis
            rows.append((t1, t2, t3))
            labels.append(f"{shoulder}, elbow {'up' if elbow_up else 'down'}")
    return np.array(rows), labels


@_solver
def anthropomorphic(arm: SerialArm, p: ArrayLike, limits: bool = False) -> Solutions:
    """The four postures (shoulder right/left × elbow up/down) of the anthropomorphic arm reaching p, Sec. 2.12.4.

    Parameters
    ----------
    arm : SerialArm
        An RRR arm with α = (π/2, 0, 0), a1 = 0, d = 0.
    p : array_like, shape (3,)
        The target position in the world frame [m].
    limits : bool
        Keep only the solutions within the robot file's joint limits.
    """
    _require(arm, "anthropomorphic", "RRR", alpha=(np.pi / 2, 0.0, 0.0), a=(0.0, None, None), d=(0.0, 0.0, 0.0),
             limits=limits)
    p = _in_base(arm, _point(p))
    rows, labels = _spatial_elbow(p, arm.links[1].a, arm.links[2].a, f"p = {np.round(p, 4).tolist()}")
    return _solutions(arm, rows, labels, limits)


def _wrist(R36, what):
    """The two (ϑ4, ϑ5, ϑ6) with R_6^3 = R_z(ϑ4) R_y(ϑ5) R_z(ϑ6), eq. (2.107)–(2.109); warns at ϑ5 = 0, π."""
    rows = [ori.rot_to_euler_zyz(R36, branch, assume_valid=True) for branch in ("positive", "negative")]
    if np.hypot(R36[0, 2], R36[1, 2]) < ori.REPRESENTATION_TOL:
        warn(f"{what}: ϑ5 = 0 or π (wrist singularity, z3 ∥ z5): only ϑ4 ± ϑ6 is determined; "
                      "returning ϑ4 = 0", KinematicSingularityWarning)
    return np.array(rows), ["wrist ϑ5 > 0", "wrist ϑ5 < 0"]


_WRIST_ALPHA = (-np.pi / 2, np.pi / 2, 0.0)


@_solver
def spherical_wrist(arm: SerialArm, R: ArrayLike, limits: bool = False) -> Solutions:
    """The two solutions (ϑ5 > 0, ϑ5 < 0) of the spherical wrist for R = R_6^3, Sec. 2.12.5.

    Parameters
    ----------
    arm : SerialArm
        An RRR wrist with α = (−π/2, π/2, 0) and a = 0.
    R : array_like, shape (3, 3)
        The orientation of the end-effector in the world frame (base and tool rotations are undone).
    limits : bool
        Keep only the solutions within the robot file's joint limits.
    """
    _require(arm, "spherical_wrist", "RRR", alpha=_WRIST_ALPHA, a=(0.0, 0.0, 0.0), d=(0.0, 0.0, None), limits=limits)
    R = rotations(R)
    if R.shape != (3, 3):
        raise ValueError(f"R must be one rotation matrix of shape (3, 3); got shape {R.shape}")
    R36 = arm.base[:3, :3].T @ R @ arm.tool[:3, :3].T
    rows, labels = _wrist(R36, "R_6^3")
    return _solutions(arm, rows, labels, limits)


@_solver
def anthropomorphic_spherical_wrist(arm: SerialArm, T: ArrayLike, limits: bool = False) -> Solutions:
    """The eight solutions of the anthropomorphic arm with spherical wrist for the pose T, by kinematic
    decoupling (Sec. 2.12.2): p_W = p_e − d6 a_e gives ϑ1, ϑ2, ϑ3; then R_6^3 = R_3^0ᵀ R_e gives ϑ4, ϑ5, ϑ6.

    Parameters
    ----------
    arm : SerialArm
        The six-joint arm of ``robots.load("anthropomorphic_spherical_wrist")`` (or one of that structure).
    T : array_like, shape (4, 4)
        The end-effector pose in the world frame.
    limits : bool
        Keep only the solutions within the robot file's joint limits.
    """
    _require(arm, "anthropomorphic_spherical_wrist", "RRRRRR", alpha=(np.pi / 2, 0.0, np.pi / 2) + _WRIST_ALPHA,
             a=(0.0, None, 0.0, 0.0, 0.0, 0.0), d=(0.0, 0.0, 0.0, None, 0.0, None), tool_free=False, limits=limits)
    T = transforms.check(T, "T")
    if T.shape != (4, 4):
        raise ValueError(f"T must be one pose of shape (4, 4); got shape {T.shape}")
    T0 = transforms.inverse(arm.base) @ T @ transforms.inverse(arm.tool)
    a2, d4, d6 = arm.links[1].a, arm.links[3].d, arm.links[5].d
    pw = T0[:3, 3] - d6 * T0[:3, 2]
    arm_rows, arm_labels = _spatial_elbow(pw, a2, d4, f"the wrist point p_W = {np.round(pw, 4).tolist()}", ("a2", "d4"))
    arm_rows[:, 2] += np.pi / 2  # d4 along z3 acts as a link a3 = d4 turned by π/2
    rows, labels = [], []
    for q123, label in zip(arm_rows, arm_labels, strict=True):
        R30 = arm.base[:3, :3].T @ arm.fkine_all(np.r_[q123, 0.0, 0.0, 0.0])[3, :3, :3]  # R_3^0
        wrist_rows, wrist_labels = _wrist(R30.T @ T0[:3, :3], f"{label}: R_6^3")
        for q456, wl in zip(wrist_rows, wrist_labels, strict=True):
            rows.append(np.r_[q123, q456])
            labels.append(f"{label}, {wl}")
    return _solutions(arm, rows, labels, limits)


@_solver
def scara(arm: SerialArm, p: ArrayLike, phi: float, limits: bool = False) -> Solutions:
    """Both postures of the SCARA (exercise Case 2) for the position p and the rotation φ about the vertical.

    Parameters
    ----------
    arm : SerialArm
        An RRPR arm with α = (0, π, 0, 0) (``robots.load("scara")``).
    p : array_like, shape (3,)
        The target position in the world frame [m].
    phi : float
        The rotation of the end-effector about the vertical [rad].
    limits : bool
        Keep only the solutions within the robot file's joint limits.
    """
    _require(arm, "scara", "RRPR", alpha=(0.0, np.pi, 0.0, 0.0), a=(None, None, 0.0, 0.0), limits=limits)
    p = _in_base(arm, _point(p))
    phi = number(phi, "phi") - _base_yaw(arm, "scara")
    a1, a2 = arm.links[0].a, arm.links[1].a
    h = arm.links[0].d + arm.links[1].d
    d3 = h - arm.links[3].d - p[2]  # p_z = h − d3 − d4
    t12 = _two_r(p[0], p[1], a1, a2, f"p = {np.round(p, 4).tolist()} (in the horizontal plane)")
    rows = [(t1, t2, d3, t1 + t2 - phi) for t1, t2 in t12]  # R_e = R_z(ϑ1 + ϑ2 − ϑ4) with z_e downwards
    return _solutions(arm, rows, _ELBOW, limits)


@_solver
def spherical(arm: SerialArm, p: ArrayLike, limits: bool = False) -> Solutions:
    """Both solutions (d3 ≥ 0) of the spherical manipulator (the Stanford arm's first joints) reaching p.

    Warns at the two singularities its robot file names: ``retracted`` (d3 = 0: p is the shoulder point and ϑ2
    is arbitrary) and ``shoulder`` (sin ϑ2 = 0: p lies on the cylinder of radius d2 about z0, and the two
    solutions coincide).

    Parameters
    ----------
    arm : SerialArm
        An RRP arm with α = (−π/2, π/2, 0), a = 0, d1 = 0 (``robots.load("spherical")``).
    p : array_like, shape (3,)
        The target position in the world frame [m].
    limits : bool
        Keep only the solutions within the robot file's joint limits.
    """
    _require(arm, "spherical", "RRP", alpha=(-np.pi / 2, np.pi / 2, 0.0), a=(0.0, 0.0, 0.0), d=(0.0, None, None),
             limits=limits)
    p = _in_base(arm, _point(p))
    px, py, pz = p
    d2 = arm.links[1].d
    rho2 = px * px + py * py - d2 * d2
    if rho2 < -BOUNDARY_TOL:
        raise ValueError(f"p = {np.round(p, 4).tolist()} is out of reach: its distance from z0, "
                         f"{np.hypot(px, py):.4g}, is less than the shoulder offset d2 = {d2:.4g}")
    root = np.sqrt(max(rho2, 0.0))  # = |s2| d3, the same for both solutions
    d3 = np.hypot(root, pz)
    what = f"p = {np.round(p, 4).tolist()}"
    if d3 < SINGULARITY_TOL:
        warn(f"{what}: d3 = 0 (retracted singularity): p is the shoulder point, so ϑ2 is arbitrary (returning "
             "ϑ2 from atan2 of round-off)", KinematicSingularityWarning)
    elif root < SINGULARITY_TOL * d3:
        warn(f"{what}: sin ϑ2 = 0 (shoulder singularity): p lies on the cylinder of radius d2 = {d2:.4g} about z0; "
             "the arm forward and arm backward solutions coincide", KinematicSingularityWarning)
    rows, labels = [], []
    for sign, label in ((1.0, "arm forward"), (-1.0, "arm backward")):
        t1 = np.arctan2(py, px) - np.arctan2(d2, sign * root)  # −s1 p_x + c1 p_y = ρ sin(atan2(p_y, p_x) − ϑ1) = d2
        c1, s1 = np.cos(t1), np.sin(t1)
        forward = c1 * px + s1 * py  # = s2 d3
        t2 = np.arctan2(forward, pz)
        rows.append((t1, t2, np.hypot(forward, pz)))
        labels.append(label)
    return _solutions(arm, rows, labels, limits)
