"""Trajectories (book Ch. 4, used by the CLIK schemes of 3.7): timing laws s(t) and paths x(s).

A :class:`Reference` holds x_d(t), ẋ_d(t), ẍ_d(t) as callables of t that accept arrays, so a simulation
evaluates the whole time grid at once::

    >>> from robmod import trajectory as traj
    >>> law = traj.sinusoidal(L=1.0, T=2.0)
    >>> ref = traj.segment([0.8, 0.2], [0.8, -0.2], law)
    >>> ref.x(np.array([0.0, 1.0, 2.0])).round(3)
    array([[ 0.8,  0.2],
           [ 0.8,  0. ],
           [ 0.8, -0.2]])
"""

from __future__ import annotations  # signatures show ArrayLike, not numpy's long Union (Shift-Tab help)

from dataclasses import dataclass
from typing import Callable

import numpy as np
from numpy.typing import ArrayLike

from . import orientation as ori
from ._checks import describe, function, number, numbers, real_array, rotations, vectors


@dataclass(frozen=True)
class Timing:
    """A timing law s(t) on [0, T] with its derivatives; s goes from 0 to L and stays there after T."""

    s: Callable
    sdot: Callable
    sddot: Callable
    L: float
    T: float

    def __post_init__(self):
        for name in ("s", "sdot", "sddot"):
            function(getattr(self, name), f"Timing.{name}", "of t")
        object.__setattr__(self, "L", number(self.L, "the length L"))
        object.__setattr__(self, "T", number(self.T, "the duration T", positive=True))


def _timing(timing):
    if not isinstance(timing, Timing):
        raise TypeError(f"timing must be a Timing law (e.g. traj.sinusoidal(L, T)); got {describe(timing)}")
    return timing


def _clamped(t, T):
    t = numbers(t, "t")
    return np.clip(t, 0.0, T), (t >= 0) & (t <= T)


def _check(L, T):
    """L and T as floats: finite, T > 0, and L/T² (the scale of the acceleration) representable."""
    L, T = number(L, "the length L"), number(T, "the duration T", positive=True)
    with np.errstate(over="ignore", divide="ignore"):
        scale = np.float64(abs(L)) / np.float64(T) / np.float64(T)
    if not np.isfinite(scale):
        raise ValueError(f"L/T² must be a representable acceleration; got L = {L:g}, T = {T:g}")
    return L, T


_LAW = """
    Parameters
    ----------
    L : float
        The length travelled [m or rad] (negative: backwards).
    T : float
        The duration [s], > 0.

    Returns
    -------
    Timing
        s(t), ṡ(t), s̈(t) as functions of t (scalars or arrays), constant outside [0, T].

    Raises
    ------
    ValueError
        When L or T is not a finite real number, or T ≤ 0.
    TypeError
        When L or T is not a number at all.
"""


def _law(f):
    """Append the shared Parameters/Returns/Raises sections of a timing law to f's docstring."""
    f.__doc__ = (f.__doc__ or "") + _LAW
    return f


@_law
def sinusoidal(L: float = 1.0, T: float = 1.0) -> Timing:
    """s(t) = L/2 (1 − cos(π t / T)), the slides' sinusoidal timing law: zero velocity at both ends."""
    L, T = _check(L, T)
    w = np.pi / T

    def s(t):
        tc, _ = _clamped(t, T)
        return L / 2 * (1 - np.cos(w * tc))

    def sdot(t):
        tc, inside = _clamped(t, T)
        return np.where(inside, L / 2 * w * np.sin(w * tc), 0.0)

    def sddot(t):
        tc, inside = _clamped(t, T)
        return np.where(inside, L / 2 * w * w * np.cos(w * tc), 0.0)

    return Timing(s, sdot, sddot, L, T)


def _polynomial(coeffs, L, T):
    """A timing law s = L σ(t/T) for a polynomial σ given by its coefficients (lowest first)."""
    p = np.polynomial.Polynomial(coeffs)
    dp, ddp = p.deriv(), p.deriv(2)

    def s(t):
        tc, _ = _clamped(t, T)
        return L * p(tc / T)

    def sdot(t):
        tc, inside = _clamped(t, T)
        return np.where(inside, L * dp(tc / T) / T, 0.0)

    def sddot(t):
        tc, inside = _clamped(t, T)
        return np.where(inside, L * ddp(tc / T) / T**2, 0.0)

    return Timing(s, sdot, sddot, L, T)


@_law
def cubic(L: float = 1.0, T: float = 1.0) -> Timing:
    """Cubic s = L (3τ² − 2τ³), τ = t/T: zero velocity at both ends (eq. 4.3 with q̇_i = q̇_f = 0)."""
    return _polynomial([0, 0, 3, -2], *_check(L, T))


@_law
def quintic(L: float = 1.0, T: float = 1.0) -> Timing:
    """Quintic s = L (10τ³ − 15τ⁴ + 6τ⁵): zero velocity and acceleration at both ends (eq. 4.5)."""
    return _polynomial([0, 0, 0, 10, -15, 6], *_check(L, T))


def trapezoidal(L: float = 1.0, T: float = 1.0, vmax: float | None = None) -> Timing:
    """Trapezoidal velocity profile, eq. (4.8)–(4.9): constant acceleration, cruise at ``vmax``, deceleration.

    Parameters
    ----------
    L : float
        The length travelled [m or rad], ≠ 0.
    T : float
        The duration [s], > 0.
    vmax : float, optional
        The cruise velocity, in (L/T, 2L/T]; by default 1.5 L/T (acceleration over a third of T).

    Returns
    -------
    Timing
        s(t), ṡ(t), s̈(t).

    Raises
    ------
    ValueError
        When L, T or vmax is not finite, T ≤ 0, or vmax lies outside (L/T, 2L/T].
    """
    L, T = _check(L, T)
    vmax = 1.5 * L / T if vmax is None else number(vmax, "vmax")
    if not (abs(L) / T < abs(vmax) <= 2 * abs(L) / T) or np.sign(vmax) != np.sign(L):
        raise ValueError(f"vmax must lie in (L/T, 2L/T] = ({L / T:.4g}, {2 * L / T:.4g}]; got {vmax}")
    tc_ = (L - vmax * T) / -vmax  # acceleration time
    acc = vmax / tc_

    def s(t):
        tc, _ = _clamped(t, T)
        return np.where(tc <= tc_, 0.5 * acc * tc**2,
                        np.where(tc <= T - tc_, vmax * (tc - tc_ / 2), L - 0.5 * acc * (T - tc) ** 2))

    def sdot(t):
        tc, inside = _clamped(t, T)
        v = np.where(tc <= tc_, acc * tc, np.where(tc <= T - tc_, vmax, acc * (T - tc)))
        return np.where(inside, v, 0.0)

    def sddot(t):
        tc, inside = _clamped(t, T)
        a = np.where(tc < tc_, acc, np.where(tc <= T - tc_, 0.0, -acc))
        return np.where(inside, a, 0.0)

    return Timing(s, sdot, sddot, L, T)


@dataclass(frozen=True)
class Reference:
    """A desired task trajectory x_d(t), ẋ_d(t), ẍ_d(t): callables of t (scalars or arrays → (..., m))."""

    x: Callable
    xdot: Callable
    xddot: Callable | None = None

    def __post_init__(self):
        function(self.x, "Reference.x", "of t")
        function(self.xdot, "Reference.xdot", "of t")
        if self.xddot is not None:
            function(self.xddot, "Reference.xddot", "of t")

    def components(self, *index: int) -> "Reference":
        """The Reference of the chosen components only, e.g. ``ref.components(0, 1)`` for x, y of a 3-D path."""
        m = self.sample(np.zeros(1))[0].shape[1]
        if not index or not all(isinstance(i, (int, np.integer)) and not isinstance(i, bool) and -m <= i < m
                                for i in index):
            raise ValueError(f"index must be one or more component numbers in 0 … {m - 1}; got {index!r:.60}")
        idx = list(index)
        pick = lambda f: None if f is None else (lambda t: np.asarray(f(t))[..., idx])  # noqa: E731
        return Reference(x=pick(self.x), xdot=pick(self.xdot), xddot=pick(self.xddot))

    def sample(self, t: ArrayLike) -> tuple:
        """x_d, ẋ_d, ẍ_d on the time grid ``t`` (shape (N,)), each of shape (N, m) (ẍ_d None without xddot).

        Raises a ValueError naming the callable when it gives complex, non-finite or ragged values, or a number
        of components that differs from x's.
        """
        t = numbers(t, "t")
        if t.ndim != 1 or t.size == 0:
            raise ValueError(f"t must be a time grid of shape (N,), N ≥ 1; got shape {t.shape}")
        out = [None if f is None else _on_grid(f, t, f"Reference.{name}")
               for name, f in (("x", self.x), ("xdot", self.xdot), ("xddot", self.xddot))]
        m = out[0].shape[1]
        for name, v in zip(("xdot", "xddot"), out[1:], strict=True):
            if v is not None and v.shape[1] != m:
                raise ValueError(f"Reference.{name} gives {v.shape[1]} components but x gives {m}")
        return tuple(out)


def _on_grid(f, t, name):
    """f sampled on the grid t as a finite (N, m) float array; a callable written for a scalar t is looped."""
    try:
        v = np.asarray(f(t))
    except (TypeError, ValueError):  # a callable written for a scalar t
        v = None
    if v is None or v.shape[:1] != t.shape:
        v = [f(tk) for tk in t]
    v = real_array(v, f"{name}(t)", "real values of one shape at every t")
    if len(t) and (v.ndim > 2 or v.size == 0):
        raise ValueError(f"{name}(t) must give a vector of m ≥ 1 components at each t; got shape {v.shape[1:]}")
    v = v.reshape(len(t), -1)
    bad = ~np.all(np.isfinite(v), axis=1)
    if np.any(bad):
        k = int(np.argmax(bad))
        raise ValueError(f"{name}(t) must be finite; it is {v[k].tolist()} at t = {t[k]:g} (step {k})")
    return v


def constant(x: ArrayLike) -> Reference:
    """A reference at rest at x: x_d(t) = x, ẋ_d = ẍ_d = 0 (a set-point for the CLIK schemes).

    Parameters
    ----------
    x : array_like, shape (m,)
        The set-point (a number is a vector of one component).

    Returns
    -------
    Reference

    Raises
    ------
    ValueError
        When x is not a finite real vector.
    """
    x = np.atleast_1d(numbers(x, "x"))
    if x.ndim != 1 or x.size == 0:
        raise ValueError(f"x must be a vector of shape (m,) with m ≥ 1; got shape {x.shape}")
    zero = np.zeros_like(x)
    return Reference(x=lambda t: np.broadcast_to(x, np.shape(t) + x.shape),
                     xdot=lambda t: np.broadcast_to(zero, np.shape(t) + x.shape),
                     xddot=lambda t: np.broadcast_to(zero, np.shape(t) + x.shape))


def segment(p0: ArrayLike, p1: ArrayLike, timing: Timing) -> Reference:
    """Straight path p(s) = p0 + s/L (p1 − p0) from p0 to p1 with the timing law ``timing`` (its L is rescaled).

    Parameters
    ----------
    p0, p1 : array_like, shape (m,)
        The end points [m].
    timing : Timing
        A timing law with L ≠ 0; s/L runs from 0 to 1.

    Returns
    -------
    Reference

    Raises
    ------
    ValueError
        When p0 and p1 are not finite points of one dimension, or the law has L = 0.
    TypeError
        When timing is not a :class:`Timing`.
    """
    p0, p1 = numbers(p0, "p0"), numbers(p1, "p1")
    if p0.shape != p1.shape or p0.ndim != 1 or p0.size == 0:
        raise ValueError(f"p0 and p1 must be points of the same dimension; got shapes {p0.shape}, {p1.shape}")
    if _timing(timing).L == 0:
        raise ValueError("a segment needs a timing law with L ≠ 0 (use traj.constant for a point)")
    d = (p1 - p0) / timing.L
    return Reference(x=lambda t: p0 + np.multiply.outer(timing.s(t), d),
                     xdot=lambda t: np.multiply.outer(timing.sdot(t), d),
                     xddot=lambda t: np.multiply.outer(timing.sddot(t), d))


def _direction(v, name):
    """A non-zero finite 3-vector, normalised."""
    v = vectors(v, 3, name)
    norm = np.linalg.norm(v)
    if v.ndim != 1 or not norm > 1e-12:
        raise ValueError(f"{name} must be one non-zero 3-vector; got {v.tolist()}")
    return v / norm


def circle(center: ArrayLike, radius: float, timing: Timing, normal: ArrayLike = (0.0, 0.0, 1.0),
           start: ArrayLike = (1.0, 0.0, 0.0)) -> Reference:
    """Circle of ``radius`` about ``center`` in the plane ⟂ ``normal``, arc length s from ``start``, eq. (4.36).

    Parameters
    ----------
    center : array_like, shape (3,)
        The centre [m].
    radius : float
        The radius [m], > 0.
    timing : Timing
        The arc length s(t) [m].
    normal : array_like, shape (3,)
        The normal of the plane of the circle (its direction counts, not its length).
    start : array_like, shape (3,)
        The direction from the centre to the point at s = 0 (projected onto the plane).

    Returns
    -------
    Reference

    Raises
    ------
    ValueError
        When a vector is zero or not finite, the radius is not positive, or start is parallel to the normal.
    TypeError
        When timing is not a :class:`Timing`.
    """
    c = vectors(center, 3, "center")
    if c.ndim != 1:
        raise ValueError(f"center must be one point of shape (3,); got shape {c.shape}")
    radius = number(radius, "radius", positive=True)
    timing = _timing(timing)
    z = _direction(normal, "normal")
    x = _direction(start, "start")
    x = x - np.dot(x, z) * z
    if np.linalg.norm(x) < 1e-12:
        raise ValueError("start must not be parallel to the normal of the circle")
    x /= np.linalg.norm(x)
    y = np.cross(z, x)

    def pos(s):
        a = np.asarray(s) / radius
        return c + radius * (np.multiply.outer(np.cos(a), x) + np.multiply.outer(np.sin(a), y))

    def tangent(s):
        a = np.asarray(s) / radius
        return np.multiply.outer(-np.sin(a), x) + np.multiply.outer(np.cos(a), y)

    def normal_dir(s):
        a = np.asarray(s) / radius
        return -(np.multiply.outer(np.cos(a), x) + np.multiply.outer(np.sin(a), y)) / radius

    return Reference(x=lambda t: pos(timing.s(t)),
                     xdot=lambda t: tangent(timing.s(t)) * np.asarray(timing.sdot(t))[..., None],
                     xddot=lambda t: (tangent(timing.s(t)) * np.asarray(timing.sddot(t))[..., None]
                                      + normal_dir(timing.s(t)) * np.asarray(timing.sdot(t))[..., None] ** 2))


def rotation_about_axis(R0: ArrayLike, axis: ArrayLike, timing: Timing) -> tuple:
    """Orientation R_d(t) = R0 R(s(t), r) (rotation by the angle s about the axis r of frame R0, eq. 4.45).

    Returns callables (R_d, ω_d, ω̇_d) of t, ω in the base frame.
    """
    R0 = rotations(R0, "R0")
    if R0.ndim != 2:
        raise ValueError(f"R0 must be one rotation matrix of shape (3, 3); got shape {R0.shape}")
    r = _direction(axis, "axis")
    timing = _timing(timing)
    w = R0 @ r  # the axis in the base frame
    return (lambda t: R0 @ ori.angle_axis_to_rot(timing.s(t), r),
            lambda t: np.multiply.outer(timing.sdot(t), w),
            lambda t: np.multiply.outer(timing.sddot(t), w))


def stack(*refs: Reference) -> Reference:
    """One Reference whose x is the concatenation of the given ones' (e.g. a position and an angle)."""
    if not refs:
        raise ValueError("stack needs at least one Reference; got none")
    for i, ref in enumerate(refs):
        if not isinstance(ref, Reference):
            raise TypeError(f"refs[{i}] must be a Reference; got {describe(ref)}")

    def join(attr):
        fs = [getattr(ref, attr) for ref in refs]
        if any(f is None for f in fs):
            return None
        return lambda t: np.concatenate([real_array(f(t), f"refs[{i}].{attr}(t)").reshape(np.shape(t) + (-1,))
                                         for i, f in enumerate(fs)], -1)

    return Reference(x=join("x"), xdot=join("xdot"), xddot=join("xddot"))
