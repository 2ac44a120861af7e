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

from dataclasses import dataclass
from typing import Callable

import numpy as np

from . import orientation as ori
from ._checks import vectors


@dataclass(frozen=True)
class Timing:
    """A timing law s(t) on [0, T] with its derivatives; s goes from 0 to L and stays there after T."""

    s: Callable
    sdot: Callable
    sddot: Callable
    L: float
    T: float


def _clamped(t, T):
    t = np.asarray(t, dtype=float)
    return np.clip(t, 0.0, T), (t >= 0) & (t <= T)


def _check(L, T):
    if not (np.isfinite(L) and np.isfinite(T) and T > 0):
        raise ValueError(f"a timing law needs a finite length L and a duration T > 0; got L = {L}, T = {T}")


def sinusoidal(L=1.0, T=1.0):
    """s(t) = L/2 (1 − cos(π t / T)), the slides' sinusoidal timing law: zero velocity at both ends."""
    _check(L, T)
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


def cubic(L=1.0, T=1.0):
    """Cubic s = L (3τ² − 2τ³), τ = t/T: zero velocity at both ends (eq. 4.3 with q̇_i = q̇_f = 0)."""
    _check(L, T)
    return _polynomial([0, 0, 3, -2], L, T)


def quintic(L=1.0, T=1.0):
    """Quintic s = L (10τ³ − 15τ⁴ + 6τ⁵): zero velocity and acceleration at both ends (eq. 4.5)."""
    _check(L, T)
    return _polynomial([0, 0, 0, 10, -15, 6], L, T)


def trapezoidal(L=1.0, T=1.0, vmax=None):
    """Trapezoidal velocity profile, eq. (4.8)–(4.9): constant acceleration, cruise at ``vmax``, deceleration.

    ``vmax`` must lie in (L/T, 2L/T]; by default 1.5 L/T (acceleration over a third of T).
    """
    _check(L, T)
    vmax = 1.5 * L / T if vmax is None else float(vmax)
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

    def components(self, *index):
        """The Reference of the chosen components only, e.g. ``ref.components(0, 1)`` for x, y of a 3-D path."""
        idx = list(index)
        pick = lambda f: None if f is None else (lambda t: np.asarray(f(t))[..., idx])  # noqa: E731
        return Reference(x=pick(self.x), xdot=pick(self.xdot), xddot=pick(self.xddot))

    def sample(self, t):
        """x_d, ẋ_d, ẍ_d on the time grid ``t`` (shape (N,)), each of shape (N, m)."""
        t = np.asarray(t, dtype=float)
        out = []
        for f in (self.x, self.xdot, self.xddot):
            if f is None:
                out.append(None)
                continue
            try:
                v = np.asarray(f(t), dtype=float)
            except (TypeError, ValueError):  # a callable written for a scalar t
                v = None
            if v is None or v.shape[:1] != t.shape:
                v = np.array([np.asarray(f(tk), dtype=float) for tk in t])
            out.append(v.reshape(len(t), -1))
        m = out[0].shape[1]
        for name, v in zip(("xdot", "xddot"), out[1:], strict=True):
            if v is not None and v.shape[1] != m:
                raise ValueError(f"Reference.{name} gives {v.shape[1]} components but x gives {m}")
        return tuple(out)


def constant(x):
    """A reference at rest at x: x_d(t) = x, ẋ_d = ẍ_d = 0 (a set-point for the CLIK schemes)."""
    x = np.asarray(x, dtype=float)
    zero = np.zeros_like(x)
    return Reference(x=lambda t: np.broadcast_to(x, np.shape(t) + x.shape),
                     xdot=lambda t: np.broadcast_to(zero, np.shape(t) + x.shape),
                     xddot=lambda t: np.broadcast_to(zero, np.shape(t) + x.shape))


def segment(p0, p1, timing):
    """Straight path p(s) = p0 + s/L (p1 − p0) from p0 to p1 with the timing law ``timing`` (its L is rescaled)."""
    p0, p1 = np.asarray(p0, dtype=float), np.asarray(p1, dtype=float)
    if p0.shape != p1.shape or p0.ndim != 1:
        raise ValueError(f"p0 and p1 must be points of the same dimension; got shapes {p0.shape}, {p1.shape}")
    if timing.L == 0:
        raise ValueError("a segment needs a timing law with L ≠ 0 (use traj.constant for a point)")
    d = (p1 - p0) / timing.L
    return Reference(x=lambda t: p0 + np.multiply.outer(timing.s(t), d),
                     xdot=lambda t: np.multiply.outer(timing.sdot(t), d),
                     xddot=lambda t: np.multiply.outer(timing.sddot(t), d))


def circle(center, radius, timing, normal=(0.0, 0.0, 1.0), start=(1.0, 0.0, 0.0)):
    """Circle of ``radius`` about ``center`` in the plane ⟂ ``normal``, arc length s from ``start``, eq. (4.36)."""
    c = vectors(center, 3, "center")
    z = vectors(normal, 3, "normal") / np.linalg.norm(normal)
    x = vectors(start, 3, "start") - np.dot(start, z) * z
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


def rotation_about_axis(R0, axis, timing):
    """Orientation R_d(t) = R0 R(s(t), r) (rotation by the angle s about the axis r of frame R0, eq. 4.45).

    Returns callables (R_d, ω_d, ω̇_d) of t, ω in the base frame.
    """
    R0 = np.asarray(R0, dtype=float)
    r = vectors(axis, 3, "axis") / np.linalg.norm(axis)
    w = R0 @ r  # the axis in the base frame
    return (lambda t: R0 @ ori.angle_axis_to_rot(timing.s(t), r),
            lambda t: np.multiply.outer(timing.sdot(t), w),
            lambda t: np.multiply.outer(timing.sddot(t), w))


def stack(*refs):
    """One Reference whose x is the concatenation of the given ones' (e.g. a position and an angle)."""
    def join(attr):
        fs = [getattr(ref, attr) for ref in refs]
        if any(f is None for f in fs):
            return None
        return lambda t: np.concatenate([np.asarray(f(t), dtype=float).reshape(np.shape(t) + (-1,)) for f in fs], -1)

    return Reference(x=join("x"), xdot=join("xdot"), xddot=join("xddot"))
