"""Figures for the course (matplotlib): arms with their frames and joint axes, the DH parameters, IK solutions,
ellipses, CLIK reports laid out like the textbook's, and animations.

Every function draws into ``ax`` (made when not given) and returns it (the multi-panel ones return the figure),
so figures compose; none calls ``plt.show()``, and none needs a special front end::

    >>> from robmod import robots, plot
    >>> ax = plot.arm(robots.load("three_link_planar"), [0.3, 0.6, -0.4])

The drawings that move (:class:`ArmDrawing`, :class:`FrameDrawing`, :class:`RotationDrawing`,
:class:`EllipseDrawing`, :class:`ClikReport`) keep their artists, and ``update`` moves them with ``set_data``:
the lecture views of :mod:`robmod.widgets` redraw through them, never through a new figure.

Importing the module sets a screen resolution for figures (``figure.dpi`` = :data:`SCREEN_DPI`) and, in
IPython's inline backend, stores figures as 128-colour PNGs: line art looks the same and weighs a third, so a
chapter stays under 1 MB.
"""

import base64
import importlib
import io
import math
import re

import matplotlib as mpl
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from . import differential, statics, transforms
from ._checks import choice, describe, flag, matrices, number, numbers, serial_arm, vectors
from .clik import Result

AXIS_COLORS = ("tab:red", "tab:green", "tab:blue")  # x, y, z
LINK_COLOR = "0.25"
JOINT_AXIS_COLOR = "0.45"
_LABEL_BOX = dict(boxstyle="round,pad=0.12", facecolor="white", edgecolor="none", alpha=0.75)
FIGSIZE = (5.0, 5.0)
#: Figure resolution [dots per inch]: a 5-inch figure is 400 pixels wide on a screen.
SCREEN_DPI = 80
#: Default 3-D view (elevation, azimuth) [deg]: from the front right and a little above, so that a vertical
#: column, a horizontal upper arm and the forearm are all seen at an angle.
VIEW = (22.0, -58.0)
#: An arm's joint axes are drawn this many reaches past each joint, its frames' arrows this many reaches long.
AXIS_LENGTH, FRAME_SCALE = 0.22, 0.12


def _palette(png, colors=128):
    """The PNG ``png`` (bytes) with 128 colours: the same line art, a third of the bytes."""
    from PIL import Image

    image = Image.open(io.BytesIO(png)).convert("RGB")
    image = image.quantize(colors, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE)
    out = io.BytesIO()
    image.save(out, format="png", optimize=True)
    return out.getvalue()


def _screen_png(fig):
    """The figure as IPython's inline backend shows it (tight box), as a palette PNG in base64."""
    from IPython.core.pylabtools import print_figure

    raw = print_figure(fig, "png", bbox_inches="tight")
    if raw is None:  # an empty figure shows nothing
        return None
    return base64.b64encode(_palette(raw)).decode("ascii")


class _PaletteCanvas(FigureCanvasAgg):
    """An Agg canvas that saves palette PNGs: an animation's frames weigh a third."""

    def print_png(self, filename_or_obj, *, metadata=None, pil_kwargs=None, **applied):
        """Save a PNG; ``applied`` (dpi, facecolor, …) print_figure has already set on the figure."""
        raw = io.BytesIO()
        super().print_png(raw, metadata=metadata, pil_kwargs=pil_kwargs)
        if hasattr(filename_or_obj, "write"):
            filename_or_obj.write(_palette(raw.getvalue()))
        else:
            with open(filename_or_obj, "wb") as f:
                f.write(_palette(raw.getvalue()))


def _use_screen_figures():
    """Screen resolution for every figure; in IPython's inline backend, figures stored as palette PNGs."""
    mpl.rcParams["figure.dpi"] = SCREEN_DPI
    backend = mpl.get_backend()
    try:
        from IPython import get_ipython
    except ImportError:
        return
    shell = get_ipython()
    if shell is None or not backend.startswith("module://matplotlib_inline"):
        return
    importlib.import_module(backend.removeprefix("module://"))  # it registers its PNG formatter now, not later
    shell.display_formatter.formatters["image/png"].for_type(Figure, _screen_png)


_use_screen_figures()


def axes(dim=2, ax=None, figsize=FIGSIZE, fig=None):
    """``ax`` if given, else a new 2-D (equal aspect) or 3-D axes (few ticks, the default view) in ``fig`` (default
    a new pyplot figure of ``figsize``)."""
    if ax is not None:
        return ax
    if fig is None:
        size = vectors(figsize, 2, "figsize", "figsize must be (width, height) in inches; got shape {shape}")
        if size.shape != (2,) or not np.all(size > 0):
            raise ValueError(f"figsize must be (width, height) in inches, both positive; got {figsize!r:.60}")
        fig = plt.figure(figsize=tuple(size.tolist()))
    if dim == 3:
        ax = fig.add_subplot(projection="3d")
        _style_3d(ax)
        return ax
    ax = fig.add_subplot()
    ax.set_aspect("equal")
    ax.grid(True, alpha=0.3)
    return ax


def _is_3d(ax):
    return getattr(ax, "name", "") == "3d"


def _style_3d(ax, ticks=4):
    """Few ticks on each axis, small tick labels close to the axis, the default view."""
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):  # y's first tick would meet x's last at their common corner
        axis.set_major_locator(MaxNLocator(ticks, prune="lower" if axis is ax.yaxis else None))
    ax.tick_params(labelsize=7, pad=0)
    ax.view_init(*VIEW)


def _cube(ax, center, half, unit=" [m]", ticks=4):
    """Equal axes: the cube of half-width ``half`` about ``center``, named axes, few ticks, the default view."""
    for setter, c in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), center, strict=True):
        setter(c - half, c + half)
    ax.set_box_aspect((1, 1, 1), zoom=1.1)
    for setter, name in zip((ax.set_xlabel, ax.set_ylabel, ax.set_zlabel), "xyz", strict=True):
        setter(name + unit, fontsize=8, labelpad=-4)
    _style_3d(ax, ticks)


def _square(ax, center, half):
    """Equal 2-D axes: the square of half-width ``half`` about ``center``, named in metres."""
    ax.set_xlim(center[0] - half, center[0] + half)
    ax.set_ylim(center[1] - half, center[1] + half)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")


def _fit(ax, points, margin=1.15, ticks=4):
    """Equal axes around ``points`` (k, 3): a cube in 3-D, a square in 2-D."""
    points = np.asarray(points, dtype=float).reshape(-1, 3)
    points = points[np.all(np.isfinite(points), axis=1)]
    lo, hi = points.min(axis=0), points.max(axis=0)
    if _is_3d(ax):
        _cube(ax, (lo + hi) / 2, margin * max(np.max(hi - lo) / 2, 1e-3), ticks=ticks)
    else:
        _square(ax, (lo + hi)[:2] / 2, margin * max(np.max(hi[:2] - lo[:2]) / 2, 1e-3))


def _line(ax, points, *fmt, **kwargs):
    """A line through ``points`` (k, 3) in ``ax`` (2-D: x, y only); NaN rows break it into pieces."""
    points = np.asarray(points, dtype=float)
    if _is_3d(ax):
        return ax.plot(*points.T, *fmt, **kwargs)[0]
    return ax.plot(points[:, 0], points[:, 1], *fmt, **kwargs)[0]


def _move(line, points):
    """Give ``line`` (made by :func:`_line`) new ``points`` (k, 3)."""
    points = np.asarray(points, dtype=float)
    if hasattr(line, "set_data_3d"):
        line.set_data_3d(*points.T)
    else:
        line.set_data(points[:, 0], points[:, 1])


def _xyz(points):
    """Points (k, 2 or 3) as (k, 3), z = 0 for planar ones."""
    points = np.asarray(points, dtype=float)
    return np.hstack([points, np.zeros((len(points), 3 - points.shape[1]))])


def _text(ax, position, label, **kwargs):
    """A text at ``position`` (3,) in ``ax`` (2-D: x, y)."""
    if _is_3d(ax):
        return ax.text(*position, label, **kwargs)
    return ax.text(*position[:2], label, **kwargs)


def _place(text, position):
    """Move a text made by :func:`_text` to ``position`` (3,)."""
    if hasattr(text, "set_position_3d"):
        text.set_position_3d(position)
    else:
        text.set_position(position[:2])


def _span(robot):
    """The length that scales a drawing of ``robot``: its reach [m] (1 m for an arm of no length)."""
    return robot.reach() or 1.0


_GAP = np.full((1, 3), np.nan)


def _arrows(origins, vectors, sides, head=0.22):
    """One polyline of arrows origin → origin + vector, each head in the plane of its vector and side: (7k, 3)."""
    origins, vectors, sides = (np.asarray(a, dtype=float).reshape(-1, 3) for a in (origins, vectors, sides))
    tips = origins + vectors
    length = np.linalg.norm(vectors, axis=1, keepdims=True)
    unit = vectors / np.where(length > 0, length, 1.0)
    side = sides - np.sum(sides * unit, axis=1, keepdims=True) * unit
    side /= np.maximum(np.linalg.norm(side, axis=1, keepdims=True), 1e-12)
    back = head * length * (math.cos(0.45) * unit)
    out = head * length * (math.sin(0.45) * side)
    gap = np.broadcast_to(_GAP, origins.shape)
    pieces = [origins, tips, gap, tips - back + out, tips, tips - back - out, gap]
    return np.stack(pieces, axis=1).reshape(-1, 3)


class FrameDrawing:
    """Coordinate frames drawn as arrows (x red, y green, z blue; z left out in 2-D), labelled; ``update(T)``.

    ``T`` is one frame (4 × 4, or 3 × 3 at the origin) or a stack (k, 4, 4); ``labels`` one label (or None) per
    frame, written beside its origin; ``axis_names`` names each axis at its tip (3-D: e.g. x', y', z');
    ``shown`` the axes drawn (0, 1, 2 for x, y, z).
    """

    def __init__(self, ax, T, scale=0.1, labels=(), alpha=1.0, axis_names=(), lw=1.5, shown=(0, 1, 2)):
        self.ax, self.scale = ax, number(scale, "scale", positive=True)
        T = self._frames(T)
        self.shown = [j for j in shown if j < (3 if _is_3d(ax) else 2)]
        self.lines = [_line(ax, self._axis(T, j), "-", color=AXIS_COLORS[j], lw=lw, alpha=alpha,
                            solid_capstyle="round") for j in self.shown]
        self.labels = [(k, _text(ax, self._beside(T[k]), label, fontsize=8, ha="center", va="center", alpha=alpha,
                                 bbox=_LABEL_BOX)) for k, label in enumerate(labels) if label]
        self.names = [_text(ax, T[0, :3, 3] + 1.12 * scale * T[0, :3, j], name, fontsize=9, ha="center",
                            va="center", alpha=alpha) for j, name in enumerate(axis_names or ())]

    @staticmethod
    def _frames(T):
        T = numbers(T, "T", "a frame: a 4 × 4 transformation, a 3 × 3 rotation, or a stack (k, 4, 4)")
        if T.shape == (3, 3):
            T = transforms.homogeneous(T)
        return transforms.check(T, "T").reshape(-1, 4, 4)

    def _axis(self, T, j):
        return _arrows(T[:, :3, 3], self.scale * T[:, :3, j], T[:, :3, 1 if j == 0 else 0])

    def _beside(self, T):
        """Where a frame's label goes: off its origin, opposite to its axes, so the arrows stay clear."""
        away = -(T[:3, 0] + T[:3, 1] + (T[:3, 2] if _is_3d(self.ax) else 0.0))
        return T[:3, 3] + 0.4 * self.scale * away / max(np.linalg.norm(away), 1e-12)

    def update(self, T):
        """Move the frames (and their labels) to ``T``."""
        T = self._frames(T)
        for j, line in zip(self.shown, self.lines, strict=True):
            _move(line, self._axis(T, j))
        for k, text in self.labels:
            _place(text, self._beside(T[k]))
        for j, text in enumerate(self.names):
            _place(text, T[0, :3, 3] + 1.12 * self.scale * T[0, :3, j])

    @property
    def artists(self):
        """The lines and texts, for a view that redraws only what moves."""
        return [*self.lines, *(text for _, text in self.labels), *self.names]


def frame(T, ax=None, scale=0.1, label=None, dim=None, alpha=1.0):
    """Draw a coordinate frame T (4×4, or 3×3 at the origin): x red, y green, z blue (z left out in 2-D)."""
    ax = axes(dim or 3, ax)
    FrameDrawing(ax, T, scale=scale, labels=[label], alpha=alpha)
    return ax


def _label_groups(origins, names, tol):
    """One label per group of frames with the same origin, e.g. '3, 4, 5' on the first of them, None on the rest."""
    labels = list(names)
    for k in range(len(origins)):
        if labels[k] is None:
            continue
        same = [j for j in range(k + 1, len(origins)) if np.linalg.norm(origins[j] - origins[k]) < tol]
        labels[k] = ", ".join([names[k], *(names[j] for j in same)])
        for j in same:
            labels[j] = None
    return labels


class ArmDrawing:
    """``robot`` drawn at ``q``, as :func:`arm` draws it; ``update(q)`` moves every artist to another q.

    Links (grey), joints (white dots), the end-effector (orange), in 3-D the joint axes as long thin dash-dotted
    lines through each joint (z_{i-1} for joint i), and the frames 0 … n (and e, for a tool) with one label per
    origin: frames that share an origin (a spherical wrist) share one label, '3, 4, 5'. ``limits`` fixes the view
    to the arm's reach (equal axes), so that it does not rescale as the arm moves.
    """

    def __init__(self, robot, ax, q, frames=True, color=LINK_COLOR, label=None, alpha=1.0, lw=4, joint_axes=True,
                 frame_scale=None, limits=False):
        self.robot, self.ax = serial_arm(robot, "robot"), ax
        self.axis_length = AXIS_LENGTH * _span(robot)
        q = self._check(q)
        T, body = robot.fkine_all(q), robot.skeleton(q)
        self.links = _line(ax, body, "-", color=color, lw=lw, alpha=alpha, label=label, solid_capstyle="round")
        self.joints = _line(ax, T[:, :3, 3], "o", ls="", color=color, ms=5, mfc="white", alpha=alpha)
        self.tip = _line(ax, body[-1:], "o", ls="", color="tab:orange", ms=6, alpha=alpha)
        self.axes = None
        if joint_axes and _is_3d(ax):
            self.axes = _line(ax, self._joint_axes(q, T), "-.", color=JOINT_AXIS_COLOR, lw=0.9, alpha=alpha)
        if not _is_3d(ax):
            ax.plot(*robot.base[:2, 3], marker="s", color="k", ms=9, alpha=alpha)
        self.frames = None
        if frames:
            T = self._with_tool(T)
            names = [str(i + robot.first_joint - 1) for i in range(robot.n + 1)] + ["e"] * (len(T) - robot.n - 1)
            labels = _label_groups(T[:, :3, 3], names, 1e-6 * _span(robot))
            self.frames = FrameDrawing(ax, T, scale=frame_scale or FRAME_SCALE * _span(robot), labels=labels,
                                       alpha=0.85 * alpha, lw=1.2)
        if limits:
            _arm_view(robot, ax)

    def _check(self, q):
        q = self.robot.check_q(q)
        if q.ndim != 1:
            raise ValueError(f"plot.arm draws one configuration; got q of shape {q.shape}")
        return q

    def _with_tool(self, T):
        if np.allclose(self.robot.tool, np.eye(4)):
            return T
        return np.concatenate([T, (T[-1] @ self.robot.tool)[None]])

    def _joint_axes(self, q, T):
        """Segments along z_{i-1} through each joint i, past both ends of its offset d_i: one NaN-broken line."""
        d = np.array([link.d for link in self.robot.links]) + np.where(self.robot.revolute, 0.0, q)
        o, z = T[:-1, :3, 3], T[:-1, :3, 2]
        start = o + (np.minimum(d, 0.0) - self.axis_length)[:, None] * z
        end = o + (np.maximum(d, 0.0) + self.axis_length)[:, None] * z
        gap = np.broadcast_to(_GAP, o.shape)
        return np.stack([start, end, gap], axis=1).reshape(-1, 3)

    def update(self, q):
        """Move the drawing to configuration ``q``."""
        q = self._check(q)
        T, body = self.robot.fkine_all(q), self.robot.skeleton(q)
        _move(self.links, body)
        _move(self.joints, T[:, :3, 3])
        _move(self.tip, body[-1:])
        if self.axes is not None:
            _move(self.axes, self._joint_axes(q, T))
        if self.frames is not None:
            self.frames.update(self._with_tool(T))

    @property
    def artists(self):
        """Every artist that moves with q."""
        moving = [self.links, self.joints, self.tip] + ([self.axes] if self.axes is not None else [])
        return moving + (self.frames.artists if self.frames is not None else [])


def _view_box(robot, dim):
    """The centre and half-width of an arm's fixed view: in 3-D a cube about the base, lifted a fifth of the reach,
    with the reach as half-width (the arm stretched any way but far down stays inside); in 2-D a square of 1.1
    reaches about the base."""
    span = _span(robot)
    if dim == 2:
        return robot.base[:2, 3], 1.1 * span
    return robot.base[:3, 3] + [0.0, 0.0, 0.2 * span], span


def _arm_view(robot, ax):
    """Fix the view to the arm's reach (:func:`_view_box`), so a sequence of drawings (or a slider) does not
    rescale."""
    if _is_3d(ax):
        _cube(ax, *_view_box(robot, 3))
    else:
        _square(ax, *_view_box(robot, 2))


def arm_scene(robot, q, frames=True, title=None, workspace=0):
    """What a live view in the browser (:mod:`robmod.widgets`) draws of ``robot``, as :class:`ArmDrawing` at ``q``
    with ``limits`` draws it: the same view box, lengths and frame labels, and the arm's generated kinematics
    (:attr:`robmod.symbolic.CompiledKinematics.script`); with ``workspace`` that many end-effector positions
    sampled uniformly in the joint ranges (seeded), a faint cloud, as :func:`arm_workspace` samples. A JSON-ready
    dict."""
    from ._checks import samples as sample_shape  # the parameter's name would shadow it at module level

    robot, frames = serial_arm(robot, "robot"), flag(frames, "frames")
    if np.ndim(workspace) != 0:
        raise TypeError(f"workspace must be a count of samples (an int ≥ 0); got {describe(workspace)}")
    (count,) = sample_shape(workspace, "workspace")
    if title is not None and not isinstance(title, str):
        raise TypeError(f"title must be a str (or None: the arm's title); got {describe(title)}")
    q = robot.check_q(q)
    if q.ndim != 1:
        raise ValueError(f"q must be one configuration of {robot.n} joints; got shape {q.shape}")
    span, dim = _span(robot), 2 if robot.planar else 3
    names = [str(i + robot.first_joint - 1) for i in range(robot.n + 1)]
    tool = not np.allclose(robot.tool, np.eye(4))
    T = robot.fkine_all(q)
    origins = np.concatenate([T[:, :3, 3], (T[-1] @ robot.tool)[None, :3, 3]]) if tool else T[:, :3, 3]
    labels = _label_groups(origins, names + ["e"] * tool, 1e-6 * span) if frames else []
    center, half = _view_box(robot, dim)
    return {"dim": dim, "title": robot.title if title is None else title, "view": list(VIEW),
            "center": np.r_[center, robot.base[2, 3]][:3].tolist(), "half": float(half),
            "kinematics": robot.compiled().script,
            "arm": {"n": robot.n, "frames": frames, "labels": labels, "tool": tool, "joint_axes": True,
                    "axis_length": AXIS_LENGTH * span, "frame_scale": FRAME_SCALE * span},
            "cloud": np.round(robot.fkine(robot.random_q(count, seed=0))[:, :3, 3], 4).tolist()}


def arm(robot, q, ax=None, frames=True, color=LINK_COLOR, label=None, alpha=1.0, limits=True, lw=4,
        joint_axes=True, frame_scale=None):
    """Draw ``robot`` at configuration ``q``: links, joints, base and end-effector, joint axes, frames 0 … n, e.

    Parameters
    ----------
    robot : SerialArm
    q : array_like, shape (n,)
        One configuration [rad, m].
    ax : matplotlib axes, optional
        2-D for a planar arm, 3-D for any other; made when not given.
    frames : bool
        Draw the DH frames (small, one label per origin).
    color, label, alpha, lw
        Of the links (``label`` enters a legend).
    limits : bool
        Fix the view to the arm's reach (equal axes), so a sequence of drawings does not rescale.
    joint_axes : bool
        Draw each joint's axis as a long thin line (3-D).
    frame_scale : float, optional
        Length of the frame arrows [m]; default 12 % of the reach.

    Returns
    -------
    matplotlib axes

    Raises
    ------
    ValueError
        When q is not one configuration of n joint values.
    """
    ax = axes(2 if serial_arm(robot, "robot").planar else 3, ax)
    ArmDrawing(robot, ax, q, frames=frames, color=color, label=label, alpha=alpha, lw=lw, joint_axes=joint_axes,
               frame_scale=frame_scale, limits=limits)
    return ax


def _arc(center, start, normal, angle, radius, samples=24):
    """Points of the arc about ``normal`` through ``center``, from direction ``start`` by ``angle``: (samples, 3)."""
    side = np.cross(normal, start)
    s = np.linspace(0.0, angle, samples)[:, None]
    return center + radius * (np.cos(s) * start + np.sin(s) * side)


#: The stages of the DH frame assignment (Sec. 2.8.2) that :func:`dh` can stop at, in the book's order.
DH_STAGES = ("axes", "origins", "frames", "parameters")
_DH_LABEL_COLORS = {"x": "#b2182b", "z": "#1c4f91"}  # darker than the arrows, so a label reads over them


def _screen_basis(ax):
    """Unit vectors (2, 3) of the 3-D data space that point right and up on the screen in ``ax``'s view."""
    el, az = np.radians(ax.elev), np.radians(ax.azim)
    right = np.array([-np.sin(az), np.cos(az), 0.0])
    up = np.array([-np.sin(el) * np.cos(az), -np.sin(el) * np.sin(az), np.cos(el)])
    return np.stack([right, up])


def _spread(ax, notes, fontsize):
    """Draw ``notes`` [(position (3,), text, color)], merging those of one colour at one place ("x_3, x_4") and
    pushing the rest apart in the plane of the screen until none overlaps; returns the texts."""
    merged = []
    half = (ax.get_xlim()[1] - ax.get_xlim()[0]) / 2
    inches = ax.get_position().width * ax.figure.get_figwidth()
    gap = 0.15 * half * (6.0 / max(inches, 1.0)) * (fontsize / 11)  # a label's size in data units
    for position, text, color in notes:
        same = [m for m in merged if m[2] == color and np.linalg.norm(m[0] - position) < 0.3 * gap]
        if same:
            same[0][1].append(text)
        else:
            merged.append([np.asarray(position, dtype=float), [text], color])
    basis = _screen_basis(ax)
    flat = np.array([m[0] @ basis.T for m in merged]).reshape(-1, 2)
    shift = np.zeros_like(flat)
    turn = np.arange(len(flat)) * 2.4  # a direction of its own for each label, for labels on one spot
    tie = np.stack([np.cos(turn), np.sin(turn)], axis=1)
    shown = [re.sub(r"[${}_^ ]", "", re.sub(r"\\[a-zA-Z]+", "#", ", ".join(m[1]))) for m in merged]
    width = np.array([max(1.0, len(t) / 2) for t in shown])  # in label sizes: "x_3" is 1, "O_3 = O_4" 2.5
    size = gap * np.stack(np.broadcast_arrays((width[:, None] + width[None, :]) / 2, 0.75), axis=2)  # (i, j, 2)
    for _ in range(80):  # push overlapping labels apart, a little at a time
        at = flat + shift
        step = (at[None, :, :] - at[:, None, :]) / size  # (i, j): from label i to label j, in label sizes
        dist = np.linalg.norm(step, axis=2)
        unit = step / np.maximum(dist, 1e-12)[..., None]
        step = np.where(dist[..., None] > 1e-12, unit, tie[None, :, :] - tie[:, None, :])
        push = np.where((dist < 1.0) & ~np.eye(len(flat), dtype=bool), 0.3 * (1.0 - dist), 0.0)
        if not push.any():
            break
        shift -= np.sum(push[..., None] * step * size, axis=1)  # each label moves away from those too close to it
    return [_text(ax, m[0] + s @ basis, ", ".join(m[1]), fontsize=fontsize, color=m[2], ha="center", va="center",
                  bbox=_LABEL_BOX) for m, s in zip(merged, shift, strict=True)]


def dh(robot, q, ax=None, names=None, scale=None, upto="parameters"):
    """The DH frame assignment drawn on the arm (Sec. 2.8.2, Fig. 2.17), up to one stage of the procedure.

    The stages, in the book's order: ``"axes"`` the joint axes z_0 … z_n as long thin lines; ``"origins"`` adds the
    common normals and the origins O_i (and O_i' where it is another point); ``"frames"`` adds x_i (red, labelled)
    and y_i (green); ``"parameters"`` adds, for each link i, the offset d_i along z_{i-1}, the common normal a_i
    along x_i, the angle ϑ_i about z_{i-1} and α_i about x_i. Labels of one colour at one place are merged
    ("x_3, x_4"), and the others are pushed apart on the screen so that none overlaps.

    Parameters
    ----------
    robot : SerialArm
    q : array_like, shape (n,)
        The configuration drawn [rad, m]: ϑ_i (revolute) or d_i (prismatic) include q_i.
    ax : 3-D matplotlib axes, optional
    names : sequence of str, optional
        Names of frames 0 … n, e.g. ``("i-1", "i")`` for one generic link; default the joint numbering.
    scale : float, optional
        Length of the axis arrows [m]; default a quarter of the reach for one link, less for longer chains.
    upto : str
        The last stage drawn, one of :data:`DH_STAGES`.

    Returns
    -------
    matplotlib axes (3-D)

    Raises
    ------
    ValueError
        When q is not one configuration of n joint values, or ``upto`` is not a stage.

    Examples
    --------
    >>> from robmod.arm import Link, SerialArm
    >>> ax = dh(SerialArm([Link(a=0.5, alpha=np.pi / 3, d=0.3)]), [0.8], names=("i-1", "i"))
    """
    q = serial_arm(robot, "robot").check_q(q)
    if q.ndim != 1:
        raise ValueError(f"plot.dh draws one configuration; got q of shape {q.shape}")
    if upto not in DH_STAGES:
        raise ValueError(f"upto must be one of {', '.join(map(repr, DH_STAGES))}; got {upto!r}")
    stage = DH_STAGES.index(upto)
    ax = axes(3, ax, figsize=(6.5, 6.5))
    names = list(names or [str(i + robot.first_joint - 1) for i in range(robot.n + 1)])
    if len(names) != robot.n + 1:
        raise ValueError(f"names must name the {robot.n + 1} frames 0 … n; got {len(names)} names")
    scale = scale or 0.25 * _span(robot) / max(1.0, math.sqrt(robot.n / 2))
    ArmDrawing(robot, ax, q, frames=False, alpha=0.3, lw=6, joint_axes=False)
    T = robot.fkine_all(q)
    d = np.array([link.d for link in robot.links]) + np.where(robot.revolute, 0.0, q)
    notes, drawn = [], [T[:, :3, 3]]
    for k in range(robot.n + 1):  # the joint axes z_k (z_n: the approach direction), past both ends of d_{k+1}
        o, z = T[k, :3, 3], T[k, :3, 2]
        lo, hi = (min(d[k], 0.0), max(d[k], 0.0)) if k < robot.n else (0.0, 0.0)
        ends = np.stack([o + (lo - 1.2 * scale) * z, o + (hi + 1.2 * scale) * z])
        _line(ax, ends, "-.", color=JOINT_AXIS_COLOR if k < robot.n else AXIS_COLORS[2], lw=0.9)
        notes.append((ends[1] + 0.15 * scale * z, f"$z_{{{names[k]}}}$", _DH_LABEL_COLORS["z"]))
        drawn.append(ends)
    if stage >= 1:
        for k in range(1, robot.n + 1):
            notes += _dh_normal(ax, T[k - 1], T[k], d[k - 1], robot.links[k - 1].a, names[k], scale)
        ax.plot(*T[:, :3, 3].T, "o", ls="", color="k", ms=4)
        shared = _label_groups(T[:, :3, 3], [f"$O_{{{name}}}$" for name in names], 1e-6 * _span(robot))
        notes += [(T[k, :3, 3] - 0.35 * scale * (T[k, :3, 0] + T[k, :3, 1]), label.replace(", ", " = "), "k")
                  for k, label in enumerate(shared) if label]
    if stage >= 2:
        FrameDrawing(ax, T, scale=scale, lw=1.6, shown=(0, 1))
        notes += [(T[k, :3, 3] + 1.2 * scale * T[k, :3, 0], f"$x_{{{names[k]}}}$", _DH_LABEL_COLORS["x"])
                  for k in range(robot.n + 1)]
    if stage >= 3:
        for k, link in enumerate(robot.links):
            notes += _dh_link(ax, T[k], T[k + 1], link, q[k], names[k + 1], scale)
    _fit(ax, np.concatenate(drawn + [np.stack([n[0] for n in notes])]), margin=1.1)
    _spread(ax, notes, fontsize=11 if robot.n < 4 else 9)
    return ax


def _dh_normal(ax, F0, F1, d, a, name, scale):
    """The common normal of link i from O_i' (on z_{i-1}, at d_i from O_{i-1}) to O_i; returns its labels."""
    foot = F0[:3, 3] + d * F0[:3, 2]
    if abs(a) < 1e-9:
        return []
    _line(ax, np.stack([foot, F1[:3, 3]]), "-", color="k", lw=2.2)
    ax.plot(*foot, "o", color="0.3", ms=3)
    return [(foot + 0.3 * scale * (F0[:3, 2] - F1[:3, 0]), f"$O_{{{name}'}}$", "0.3")]


def _dh_link(ax, F0, F1, link, q, name, scale):
    """The four parameters of one link between frames F0 (i-1) and F1 (i), drawn; returns their labels."""
    o0, x0, z0 = F0[:3, 3], F0[:3, 0], F0[:3, 2]
    o1, x1 = F1[:3, 3], F1[:3, 0]
    d = link.d + (0.0 if link.revolute else q)
    theta = link.theta + (q if link.revolute else 0.0)
    foot = o0 + d * z0  # O_{i'}: where the common normal meets z_{i-1}
    notes = []
    if abs(d) > 1e-9:
        _line(ax, np.stack([o0, foot]), "--", color="k", lw=1.4)
        notes.append(((o0 + foot) / 2 - 0.3 * scale * x0, f"$d_{{{name}}}$", "k"))
    if abs(link.a) > 1e-9:
        notes.append(((foot + o1) / 2 - 0.25 * scale * z0, f"$a_{{{name}}}$", "k"))
    if abs(theta) > 1e-9:
        _line(ax, np.stack([foot, foot + 0.8 * scale * x0]), ":", color=AXIS_COLORS[0], lw=1.2)  # x_{i-1} at O_i'
        arc = _arc(foot, x0, z0, theta, 0.55 * scale)
        _line(ax, arc, "-", color="tab:purple", lw=1.5)
        notes.append((foot + 1.45 * (arc[len(arc) // 2] - foot), f"$\\vartheta_{{{name}}}$", "tab:purple"))
    if abs(link.alpha) > 1e-9:
        _line(ax, np.stack([o1, o1 + 0.8 * scale * z0]), ":", color=AXIS_COLORS[2], lw=1.2)  # z_{i-1} at O_i
        arc = _arc(o1, z0, x1, link.alpha, 0.55 * scale)
        _line(ax, arc, "-", color="tab:brown", lw=1.5)
        notes.append((o1 + 1.45 * (arc[len(arc) // 2] - o1), f"$\\alpha_{{{name}}}$", "tab:brown"))
    return notes


def jacobian_column(robot, q, joint, ax=None, scale=1.0):
    """Draw the vectors of column ``joint`` of the geometric Jacobian, eq. (3.30), on ``robot`` at ``q``.

    z_{i-1} at O_{i-1} (blue), for a revolute joint the lever p_e − p_{i-1} (dashed) and the linear part
    J_Pi = z_{i-1} × (p_e − p_{i-1}) at p_e (red); for a prismatic joint J_Pi = z_{i-1} at p_e.

    Parameters
    ----------
    robot : SerialArm
    q : array_like, shape (n,)
        One configuration [rad, m].
    joint : int
        The joint i, numbered as on the slides (``robot.first_joint`` … ``first_joint + n − 1``).
    ax : matplotlib 3-D axes, optional
        Made when not given.
    scale : float
        Metres on the drawing per m/s of J_Pi (per rad/s or m/s of the joint).

    Returns
    -------
    matplotlib axes

    Examples
    --------
    >>> from robmod import robots
    >>> ax = jacobian_column(robots.load("anthropomorphic"), [0.3, 0.5, -0.8], joint=2)
    """
    from ._checks import magnitude, number

    q = serial_arm(robot, "robot").check_q(q)
    if q.ndim != 1:
        raise ValueError(f"plot.jacobian_column draws one configuration; got q of shape {q.shape}")
    if isinstance(joint, bool) or not isinstance(joint, (int, np.integer)) or not (
            robot.first_joint <= joint < robot.first_joint + robot.n):
        raise ValueError(f"joint must be an int from {robot.first_joint} to {robot.first_joint + robot.n - 1}; "
                         f"got {joint!r}")
    scale = float(magnitude(number(scale, "scale", positive=True), "scale"))
    k = int(joint) - robot.first_joint
    ax = axes(3, ax)
    ArmDrawing(robot, ax, q, frames=False, alpha=0.35)
    T, p_e = robot.fkine_all(q), robot.fkine(q)[:3, 3]
    o, z = T[k, :3, 3], T[k, :3, 2]
    column = robot.jacobian(q)[:3, k]
    length = 0.3 * _span(robot)
    other = np.cross(z, [0.0, 0.0, 1.0]) if abs(z[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    arrows = [(o, length * z, AXIS_COLORS[2], "-", f"$z_{{{joint - 1}}}$", 1.35)]
    if robot.links[k].revolute:
        arrows.append((o, p_e - o, "0.35", "--", f"$p_e - p_{{{joint - 1}}}$", 0.5))
    arrows.append((p_e, scale * column, "tab:red", "-", f"$J_{{P{joint}}}$", 1.2))
    drawn = [T[:, :3, 3], robot.skeleton(q)]
    for start, vector, color, style, text, at in arrows:
        if np.linalg.norm(vector) > 1e-9:
            _line(ax, _arrows(start, vector, other), style, color=color, lw=2.0)
            _text(ax, start + at * vector, text, color=color, fontsize=11, ha="center", va="center", bbox=_LABEL_BOX)
            drawn.append(np.stack([start, start + 1.25 * vector]))
    _fit(ax, np.concatenate(drawn), margin=1.1)
    return ax


def solutions(robot, sols, target=None, z_axes=(), scale=0.25, ncols=4, size=2.8, title=None, view=None):
    """All the IK solutions of one target, one small subplot each, titled with its label (book Fig. 2.27).

    Every subplot has the same view and limits and equal axes; each shows the target: its frame (``target``
    4 × 4, by default T_e of the first solution when all end in the same orientation; named in panel (a)) or
    its point (default p_e when they differ, as for a position-only problem). ``z_axes`` lists frames i whose
    axis z_i (the axis of joint i+1) is drawn as a blue arrow of length ``scale`` [m], so a flipped joint axis
    shows. Only the bottom-left panel carries ticks and axis names (the limits are shared).

    Parameters
    ----------
    robot : SerialArm
    sols : ik.Solutions
        ``q`` (k, n) and ``labels``.
    target : array_like, shape (4, 4) or (2,) or (3,), optional
    z_axes : sequence of int
    scale : float
    ncols : int
        Subplots per row.
    size : float
        Side of one subplot [in].
    title : str, optional
        The figure's title.
    view : (float, float), optional
        (elevation, azimuth) [deg] of every 3-D panel; by default :data:`VIEW`.

    Returns
    -------
    matplotlib Figure
    """
    if not callable(getattr(robot, "check_q", None)):
        raise TypeError(f"robot must be a SerialArm (e.g. robots.load('anthropomorphic')); got {type(robot).__name__}")
    if not (hasattr(sols, "q") and hasattr(sols, "labels")):
        raise TypeError(f"sols must be the Solutions of an ik solver (rows q, labels); got {type(sols).__name__}")
    q = robot.check_q(np.asarray(sols.q))
    Te = robot.fkine(q)
    if target is None:
        same = np.allclose(Te[:, :3, :3], Te[0, :3, :3], atol=1e-6)
        target = Te[0] if same else Te[0, :3, 3]
    target = np.asarray(target, dtype=float)
    point = target[:3, 3] if target.shape == (4, 4) else np.r_[target, 0.0][:3]
    ncols = min(ncols, len(q))
    nrows = -(-len(q) // ncols)
    dim = 2 if robot.planar else 3
    lines = max(_solution_title(label).count("\n") + 1 for label in sols.labels)
    top = 0.45 if title else 0.1  # [in] above the panels, for the figure's title
    fig = plt.figure(figsize=(size * ncols, (size + 0.17 * lines) * nrows + top))
    body = np.concatenate([robot.skeleton(q).reshape(-1, 3), point[None]])
    if target.shape == (4, 4):  # the target frame is named once, in the first panel, clear of its arrows
        away, gap = ((target[:3, :3] @ [1.0, 1.0, 1.0], 0.75) if dim == 3  # just beyond the arrow tips
                     else (-(target[:3, 0] + target[:3, 1]), 0.5))         # 2-D: opposite to the arrows
        name_at = point + gap * scale * away / np.linalg.norm(away)
        up = 2 if dim == 3 else 1
        if name_at[up] > body[:, up].max():  # a name above the drawing would run into the panel's title
            body = np.concatenate([body, name_at[None]])
    for k, (qk, label) in enumerate(zip(q, sols.labels, strict=True)):
        ax = fig.add_subplot(nrows, ncols, k + 1, **({"projection": "3d"} if dim == 3 else {}))
        ArmDrawing(robot, ax, qk, frames=False, lw=3)
        for T in robot.fkine_all(qk)[list(z_axes)]:
            _line(ax, _arrows(T[:3, 3], scale * T[:3, 2], T[:3, 0]), "-", color=AXIS_COLORS[2], lw=2)
        if target.shape == (4, 4):
            FrameDrawing(ax, target, scale=0.6 * scale, lw=2.0)
            if k == 0:
                _text(ax, name_at, "target", fontsize=8, ha="center", va="center", bbox=_LABEL_BOX)
        else:
            _line(ax, point[None], "x", color="k", ms=9, mew=2)
        _fit(ax, body, margin=1.05 if dim == 3 else 1.2, ticks=3)
        _solution_axes(ax, k, nrows, ncols, len(q), view)
        ax.set_title(_solution_title(label), fontsize=9, pad=2)
    if dim == 3:  # 3-D panels: no tight_layout (it ignores their projection), fixed margins in inches
        height = fig.get_figheight()
        fig.subplots_adjust(left=0.01, right=0.97, bottom=0.03, top=1 - (top + 0.17 * lines) / height,
                            wspace=0.06, hspace=0.2 * lines / size)
    if title:
        fig.suptitle(title, fontsize=10, y=1 - 0.08 / fig.get_figheight(), va="top")
    if dim == 2:
        fig.tight_layout()
    return fig


def _solution_title(label):
    """A solution's label as a panel title: ϑ5 in mathtext, broken before its last part when it is long."""
    long = len(label) > 30  # as printed, before the mathtext
    for i in "123456789":
        label = label.replace(f"ϑ{i}", rf"$\vartheta_{i}$")
    head, sep, tail = label.rpartition(", ")
    return f"{head},\n{tail}" if sep and long else label


def _solution_axes(ax, k, nrows, ncols, count, view):
    """One panel of :func:`solutions`: the shared view; in 3-D ticks and axis names only on the last panel (its
    z ticks are at the figure's right edge), in 2-D on the left column and the bottom row."""
    if _is_3d(ax):
        ax.view_init(*(view or VIEW))
        if k != count - 1:  # and no grid: the panes give the depth, the ticked panel the scale
            ax.grid(False)
            for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
                axis.set_ticklabels([])
                axis.label.set_visible(False)
        return
    ax.grid(True, alpha=0.3)
    ax.tick_params(labelsize=8)
    if k < count - ncols:  # a panel with another below it: no x tick labels
        ax.tick_params(labelbottom=False)
        ax.set_xlabel("")
    if k % ncols:
        ax.tick_params(labelleft=False)
        ax.set_ylabel("")


def workspace(robot, samples=20000, seed=0, ax=None, color="tab:blue"):
    """Scatter of end-effector positions over ``samples`` random configurations within the joint limits."""
    serial_arm(robot, "robot")
    if isinstance(samples, (bool, np.bool_)) or not isinstance(samples, (int, np.integer)) or samples < 1:
        raise TypeError(f"samples must be a whole number ≥ 1 of configurations; got {describe(samples)}")
    q = robot.random_q(samples, seed)
    p = robot.fkine(q)[:, :3, 3]
    dim = 2 if robot.planar else 3
    ax = axes(dim, ax)
    if _is_3d(ax):
        ax.scatter(*p.T, s=1, alpha=0.2, color=color)
        _cube(ax, robot.base[:3, 3], _span(robot))
    else:
        ax.scatter(p[:, 0], p[:, 1], s=1, alpha=0.2, color=color)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
    return ax


def arm_workspace(robot, q, samples=3000, seed=0, ax=None, cut=True, color="tab:blue"):
    """``robot`` drawn at ``q`` in 3-D over its workspace: tip positions of random configurations (book Sec. 1.2.1).

    Parameters
    ----------
    robot : SerialArm
    q : array_like, shape (n,)
        The posture drawn [rad, m].
    samples : int
        Configurations drawn uniformly within ``robot.joint_ranges()`` (seeded by ``seed``).
    ax : matplotlib 3-D axes, optional
        Made when not given.
    cut : bool
        Cut the cloud by the vertical plane through its centre that faces the default view :data:`VIEW`: the half
        behind the plane faint, the points near the plane dark (a section, so that a hollow shows), the front half
        left out.
    color
        Of the cloud.

    Returns
    -------
    matplotlib axes
        Equal axes fitted to the cloud and the arm, three ticks each, in metres.

    Examples
    --------
    >>> from robmod import robots
    >>> ax = arm_workspace(robots.load("cylindrical"), [0.8, 0.5, 0.6], samples=500)
    >>> len(ax.collections[1].get_offsets()) > 0  # the section
    True
    """
    from ._checks import samples as sample_shape  # the parameter's name would shadow it at module level

    robot, cut = serial_arm(robot, "robot"), flag(cut, "cut")
    if np.ndim(samples) != 0:
        raise TypeError(f"samples must be a count (an int ≥ 0); got {describe(samples)}")
    (count,) = sample_shape(samples, "samples")
    if ax is not None and not isinstance(ax, mpl.axes.Axes):
        raise TypeError(f"ax must be a matplotlib 3-D axes (projection='3d'); got {describe(ax)}")
    if ax is not None and not _is_3d(ax):
        raise ValueError("ax must be a 3-D axes (projection='3d'); got a 2-D one")
    ax = axes(3, ax)
    p = robot.fkine(robot.random_q(count, seed))[:, :3, 3]
    ax.computed_zorder = False  # the arm, drawn last, stays in front of the cloud
    if cut and len(p):
        toward = np.array([math.cos(math.radians(VIEW[1])), math.sin(math.radians(VIEW[1])), 0.0])
        s = (p - (p.min(axis=0) + p.max(axis=0)) / 2) @ toward  # signed distance from the plane, + to the viewer
        width = 0.04 * max(float(np.ptp(p, axis=0).max()), 1e-3)
        ax.scatter(*p[s <= -width].T, s=2, alpha=0.12, color=color, depthshade=False, linewidths=0)
        ax.scatter(*p[np.abs(s) < width].T, s=4, alpha=0.8, color=color, depthshade=False, linewidths=0)
    else:
        ax.scatter(*p.T, s=3, alpha=0.3, color=color, depthshade=False, linewidths=0)
    ArmDrawing(robot, ax, q, frames=False, lw=3)
    _fit(ax, np.concatenate([p, robot.skeleton(robot.check_q(q)).reshape(-1, 3)]), margin=1.0, ticks=3)
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):  # no panes and no grid: the cloud is the picture
        axis.set_pane_color((1.0, 1.0, 1.0, 0.0))
    ax.grid(False)
    return ax


class RotationDrawing(FrameDrawing):
    """The frame rotated by R (solid, its axes named) over the reference frame (faint), on the unit cube."""

    def __init__(self, ax, R, label="R", reference=True, axis_names=("x'", "y'", "z'")):
        R = matrices(R, (3, 3), "R")
        if R.shape != (3, 3):
            raise ValueError(f"R must be one rotation matrix, shape (3, 3); got shape {R.shape}")
        if reference:
            FrameDrawing(ax, np.eye(3), scale=1.0, alpha=0.25)
        super().__init__(ax, R, scale=1.0, labels=[label], axis_names=axis_names, lw=2)
        _cube(ax, np.zeros(3), 1.15, unit="")


def rotation_scene(script, title=""):
    """What a live view in the browser (:mod:`robmod.widgets`) draws of a rotation, as :class:`RotationDrawing`
    does: the reference frame (faint) and the rotated one (its axes named) on the cube of half-width 1.15;
    ``script`` is the body of a JavaScript function of the view's control values returning ``{R: 9 entries}``."""
    for name, value in (("script", script), ("title", title)):
        if not isinstance(value, str):
            raise TypeError(f"{name} must be a str; got {describe(value)}")
    return {"dim": 3, "title": title, "view": list(VIEW), "center": [0.0, 0.0, 0.0], "half": 1.15, "unit": "",
            "kinematics": script, "rotation": True}


def rotation(R, ax=None, label="R", reference=True, axis_names=("x'", "y'", "z'")):
    """Draw the frame rotated by R (solid, its axes named) over the reference frame (faint), both at the origin."""
    ax = axes(3, ax)
    RotationDrawing(ax, R, label=label, reference=reference, axis_names=axis_names)
    return ax


def _unit_shape(dim):
    """The unit circle (2, 121), or the unit sphere as NaN-separated meridians and parallels (3, k)."""
    s = np.linspace(0, 2 * np.pi, 121 if dim == 2 else 49)
    if dim == 2:
        return np.stack([np.cos(s), np.sin(s)])
    rings = [np.stack([np.cos(lon) * np.sin(s), np.sin(lon) * np.sin(s), np.cos(s)])
             for lon in np.linspace(0, np.pi, 6, endpoint=False)]
    rings += [np.stack([np.sin(lat) * np.cos(s), np.sin(lat) * np.sin(s), np.full_like(s, np.cos(lat))])
              for lat in np.linspace(0, np.pi, 7)[1:-1]]
    gap = np.full((3, 1), np.nan)
    return np.concatenate([piece for ring in rings for piece in (ring, gap)], axis=1)


class EllipseDrawing:
    """An ellipse (2-D) or ellipsoid (3-D, a wireframe) with semi-axes lengths[i] U[:, i] about ``center``, and
    its axes; ``update(center, U, lengths)`` moves it."""

    def __init__(self, ax, center, U, lengths, color="tab:purple", alpha=0.8, label=None):
        self.dim = 3 if _is_3d(ax) else 2
        self.unit = _unit_shape(self.dim)
        curve, axes_ = self._points(center, U, lengths)
        self.curve = _line(ax, curve, "-", color=color, alpha=alpha * (0.45 if self.dim == 3 else 1.0),
                           lw=0.6 if self.dim == 3 else 1.5, label=label)
        self.axes = _line(ax, axes_, "-", color=color, lw=0.8, alpha=alpha)

    def _points(self, center, U, lengths):
        center = numbers(center, "center", "a point, (2,) or (3,)")
        U = matrices(U, (None, None), "U")
        if U.ndim != 2 or not 1 <= U.shape[1] <= U.shape[0] <= self.dim:
            raise ValueError(f"U must hold the ellipse's directions as columns, shape ({self.dim}, k) with k ≤ "
                             f"{self.dim}; got shape {U.shape}")
        lengths = vectors(lengths, U.shape[1], "lengths", f"lengths must hold {U.shape[1]} semi-axis lengths, one per "
                          "column of U; got shape {shape}")
        if center.ndim != 1 or len(center) < U.shape[0]:
            raise ValueError(f"center must be a point of at least {U.shape[0]} coordinates; got shape {center.shape}")
        center = center[: self.dim]
        A = np.zeros((self.dim, self.dim))
        A[: U.shape[0], : U.shape[1]] = U * lengths  # a degenerate direction (fewer axes than dims) stays flat
        curve = (center[:, None] + A @ self.unit).T
        gap = np.full((self.dim, self.dim), np.nan)
        ends = np.stack([center - A.T, center + A.T, gap], axis=1).reshape(-1, self.dim)
        return _xyz(curve), _xyz(ends)

    def update(self, center, U, lengths):
        """Move the ellipse to a new centre, directions U (columns) and semi-axis lengths."""
        curve, axes_ = self._points(center, U, lengths)
        _move(self.curve, curve)
        _move(self.axes, axes_)

    @property
    def artists(self):
        """The curve and the axes."""
        return [self.curve, self.axes]


def ellipse(center, U, lengths, ax=None, color="tab:purple", alpha=0.8, label=None):
    """Draw the ellipse (2-D) or ellipsoid (3-D) centred at ``center`` with semi-axes lengths[i] U[:, i]."""
    U = matrices(U, (None, None), "U")
    if U.ndim != 2 or U.shape[0] not in (2, 3):
        raise ValueError(f"U must hold the directions as columns, shape (2, k) or (3, k); got shape {U.shape}")
    ax = axes(U.shape[0], ax)
    EllipseDrawing(ax, center, U, lengths, color=color, alpha=alpha, label=label)
    return ax


def ellipse_axes(robot, J, scale=0.3, force=False):
    """Directions U and drawn semi-axes of the velocity ellipsoid of J (scale σ_i, Sec. 3.9), or with ``force=True``
    of the force ellipsoid (scale/σ_i; an infinite axis, σ = 0, drawn ten reaches of ``robot`` long)."""
    serial_arm(robot, "robot")
    scale = number(scale, "scale", positive=True)
    if flag(force, "force"):
        U, lengths = statics.force_ellipsoid(J)
        return U, np.where(np.isinf(lengths), 10 * _span(robot), scale * lengths)
    U, lengths = differential.velocity_ellipsoid(J)
    return U, scale * lengths


def velocity_ellipse(robot, q, ax=None, task=None, scale=0.3, color="tab:purple", label=None, force=False):
    """The manipulability (velocity) ellipse of the end-effector, axes σ_i u_i of J_P (Sec. 3.9), drawn at p_e.

    With ``force=True`` the force ellipse instead: the same axes, lengths 1/σ_i (a direction with σ = 0 is
    drawn to the edge of the figure). ``task`` picks the rows (default: planar_position for a planar arm,
    position otherwise); ``scale`` converts m/s per rad/s (or N per N m) into metres on the drawing.
    """
    serial_arm(robot, "robot")
    task = task or ("planar_position" if robot.planar else "position")
    J = differential.task_jacobian(robot.jacobian(q), task)
    if J.ndim != 2:
        raise ValueError(f"q must be one configuration of {robot.n} joints; got shape {np.shape(q)}")
    ax = axes(J.shape[0], ax)
    U, lengths = ellipse_axes(robot, J, scale, force)
    EllipseDrawing(ax, robot.fkine(q)[:3, 3], U, lengths, color=color, label=label)
    return ax


def _time_axes(ax, ylabel, title=None):
    ax.set_xlabel("t [s]")
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    if title:
        ax.set_title(title, fontsize=10)


def _positive(y):
    """y with the values ≤ 0 (an exact zero error) left out of a log plot."""
    y = np.asarray(y, dtype=float)
    return np.where(y > 0, y, np.nan)


def _decades(ys):
    """Log-axis limits: whole decades around the positive values of ``ys`` after the first step, or None."""
    values = np.concatenate([np.asarray(y, dtype=float)[1:] for y in ys])
    values = values[np.isfinite(values) & (values > 0)]
    if not values.size:
        return None
    lo, hi = np.floor(np.log10(values.min())), np.ceil(np.log10(values.max()))
    return 10.0 ** lo, 10.0 ** max(hi, lo + 1)


def _linear(ys, margin=0.06):
    """Linear-axis limits around ``ys`` with a small margin."""
    values = np.concatenate([np.asarray(y, dtype=float).ravel() for y in ys])
    values = values[np.isfinite(values)]
    lo, hi = values.min(), values.max()
    pad = margin * max(hi - lo, 1e-9)
    return lo - pad, hi + pad


def _set_limits(ax, limits, keep=False):
    """Set y-limits; with ``keep`` only when the data leave them or fill less than a third of them, and then with
    room to spare (a decade, or a fifth), so that a live view redraws its axes now and then, not at every step.
    True when they changed."""
    if limits is None:
        return False
    lo, hi = limits
    if keep:
        a, b = ax.get_ylim()
        log = ax.get_yscale() == "log"
        size = (lambda u, v: math.log10(v / u)) if log else (lambda u, v: v - u)
        if a <= lo and hi <= b and size(lo, hi) > size(a, b) / 3:
            return False
        lo, hi = (lo / 10, hi * 10) if log else (lo - 0.2 * (hi - lo), hi + 0.2 * (hi - lo))
    ax.set_ylim(lo, hi)
    return True


_QUANTITIES = {"position_error": (r"$\|e_P\|$ [m]", "norm of the position error"),
               "orientation_error_norm": (r"$|e_O|$ [rad]", "size of the orientation error"),
               "w": (r"$w(q)$", "secondary objective")}


def _result(res, name="res"):
    """``res`` itself when it is a CLIK run (a :class:`robmod.clik.Result`); TypeError naming ``name`` otherwise."""
    if not isinstance(res, Result):
        raise TypeError(f"{name} must be a clik.Result (what clik.simulate returns); got {describe(res)}")
    return res


class ClikReport:
    """The textbook's CLIK figure (Sec. 3.7.7, Figs. 3.12–3.17) for ``res``; ``update(res)`` redraws it for another
    run of the same arm and task (a gain slider), moving its lines. ``points`` caps the samples drawn per line (a
    live view draws faster; None draws them all)."""

    def __init__(self, res, arm=None, title=None, log_errors=True, sticks=13, w_unit=None, obstacle=None, fig=None,
                 points=None):
        _result(res)
        if arm is not None:
            serial_arm(arm)
        self.arm, self.log, self.sticks, self.obstacle, self.points = arm, log_errors, sticks, obstacle, points
        self.fig = fig or plt.figure(figsize=(12.0, 5.6) if arm is not None else (10.0, 6.0))
        n = res.q.shape[1]
        if arm is not None:
            grid = self.fig.add_gridspec(2, 3, width_ratios=(1.15, 1, 1))
            spatial = not arm.planar
            self.stick_ax = self.fig.add_subplot(grid[:, 0], **({"projection": "3d"} if spatial else {}))
            axs = [self.fig.add_subplot(grid[r, c]) for r in (0, 1) for c in (1, 2)]
        else:
            self.stick_ax = None
            axs = list(self.fig.subplots(2, 2).flat)
        self.q_ax, self.qdot_ax, self.e_ax, self.o_ax = axs
        prismatic = arm is not None and not np.all(arm.revolute)
        self.q_lines, self.qdot_lines = [], []
        k = self._every(res)
        for i in range(n):
            line, = self.q_ax.plot(res.t[k], res.q[k, i], lw=1.3, label=f"$q_{{{i + 1}}}$")
            self.q_lines.append(line)
            self.qdot_lines.append(self.qdot_ax.plot(res.t[k], res.qdot[k, i], lw=1.3, color=line.get_color(),
                                                     label=fr"$\dot q_{{{i + 1}}}$")[0])
            if arm is not None and not np.isnan(arm.qlim[i, 0]):
                for limit in arm.qlim[i]:
                    self.q_ax.axhline(limit, ls="--", lw=0.8, color=line.get_color())
        _time_axes(self.q_ax, "$q$ [rad], [m]" if prismatic else "$q$ [rad]", "joint positions")
        _time_axes(self.qdot_ax, r"$\dot q$ [rad/s], [m/s]" if prismatic else r"$\dot q$ [rad/s]", "joint velocities")
        for ax in (self.q_ax, self.qdot_ax):
            ax.legend(fontsize=8, ncols=2 if n > 3 else 1, loc="best")
        self.e_line, = self.e_ax.plot(res.t[k], self._err(res.position_error)[k], lw=1.3)
        if log_errors:
            self.e_ax.set_yscale("log")
        _time_axes(self.e_ax, *_QUANTITIES["position_error"])
        self.o_kind = self._fourth_panel(res, w_unit)
        if self.stick_ax is not None:
            self._draw_sticks(res)
        self.title = self.fig.suptitle(title or f"{res.scheme} ({res.task})", fontsize=11)
        self.fig.tight_layout()
        self._limits(res, keep=False)

    def _err(self, y):
        return _positive(y) if self.log else y

    def _every(self, res):
        """The samples drawn: all, or every k-th (and the last) to stay within ``points``."""
        n = len(res.t)
        if self.points is None or n <= self.points:
            return slice(None)
        return np.unique(np.r_[np.arange(0, n, -(-n // self.points)), n - 1])

    def _fourth_panel(self, res, w_unit):
        """w(q) with a secondary objective, else the orientation error, else the free angle φ of a planar arm."""
        ax = self.o_ax
        k = self._every(res)
        if res.w is not None:
            self.o_line, = ax.plot(res.t[k], res.w[k], lw=1.3, color="tab:green")
            _time_axes(ax, "$w(q)$" + (f" [{w_unit}]" if w_unit else ""), "secondary objective")
            return "w"
        if res.orientation:
            self.o_line, = ax.plot(res.t[k], self._err(res.orientation_error_norm)[k], lw=1.3)
            if self.log:
                ax.set_yscale("log")
            what = "angle between $R_e$ and $R_d$" if len(res.orientation) == 3 else r"$|\phi_d - \phi_e|$"
            _time_axes(ax, _QUANTITIES["orientation_error_norm"][0], f"orientation error: {what}")
            return "orientation"
        if self.arm is not None and self.arm.planar:
            self.o_line, = ax.plot(res.t[k], self._phi(res)[k], lw=1.3)
            _time_axes(ax, r"$\phi$ [rad]", r"orientation $\phi$ (free: a position task)")
            return "phi"
        ax.axis("off")
        ax.text(0.5, 0.5, "orientation free (a position task)", ha="center", va="center", transform=ax.transAxes)
        self.o_line = None
        return None

    def _phi(self, res):
        T = self.arm.fkine(res.q)
        return np.unwrap(np.arctan2(T[:, 1, 0], T[:, 0, 0]))

    def _fourth(self, res):
        return {"w": lambda: res.w, "orientation": lambda: self._err(res.orientation_error_norm),
                "phi": lambda: self._phi(res), None: lambda: None}[self.o_kind]()

    def _instants(self, res):
        return np.linspace(0, len(res.t) - 1, self.sticks).round().astype(int)

    def _stick_data(self, res):
        """The arm at the stick instants (k, m, 3), the desired and the actual tip paths (N, 3)."""
        return (self.arm.skeleton(res.q[self._instants(res)]), _xyz(res.x_d[:, res.position]),
                _xyz(res.x[:, res.position]))

    def _draw_sticks(self, res):
        ax = self.stick_ax
        sticks, desired, actual = self._stick_data(res)
        step = res.t[self._instants(res)[1]] - res.t[0]
        self.desired = _line(ax, desired, "--", color="tab:blue", lw=1.2, label="desired path")
        self.actual = _line(ax, actual, "-", color="tab:orange", lw=0.8, label="end-effector path")
        self.stick_lines = [_line(ax, s, "-o", color=LINK_COLOR, lw=1.6, ms=2.5, alpha=a, mfc="white")
                            for s, a in zip(sticks, np.linspace(0.2, 1.0, len(sticks)), strict=True)]
        self.stick_lines[-1].set_label(f"arm every {step:.2g} s (faint: early)")
        _line(ax, self.arm.base[None, :3, 3], "ks", ms=6)
        if self.obstacle is not None:
            c, r = self.obstacle
            if _is_3d(ax):
                _line(ax, _xyz(np.atleast_2d(c)), "o", color="tab:red", ms=8, label="obstacle")
            else:
                ax.add_patch(mpl.patches.Circle(c[:2], r, color="tab:red", alpha=0.45, label="obstacle"))
        ax.legend(fontsize=7, loc="lower left", bbox_to_anchor=(0.0, 1.0), ncols=2, frameon=False)  # clear of the arm
        if not _is_3d(ax):
            ax.grid(True, alpha=0.3)
        self._fit_sticks(res)

    def _fit_sticks(self, res):
        sticks, desired, actual = self._stick_data(res)
        _fit(self.stick_ax, np.concatenate([sticks.reshape(-1, 3), desired, actual]), margin=1.08)

    def _limits(self, res, keep):
        """Fit every axis to the run (log axes: whole decades after the first step); True when one changed."""
        changed = [_set_limits(self.q_ax, _linear([res.q]), keep), _set_limits(self.qdot_ax, _linear([res.qdot]), keep),
                   _set_limits(self.e_ax, (_decades if self.log else _linear)([res.position_error]), keep)]
        for ax in (self.q_ax, self.qdot_ax, self.e_ax, self.o_ax):
            changed.append(not np.allclose(ax.get_xlim(), (res.t[0], res.t[-1])))
            ax.set_xlim(res.t[0], res.t[-1])
        fourth = self._fourth(res)
        if fourth is not None:
            log = self.o_ax.get_yscale() == "log"
            changed.append(_set_limits(self.o_ax, (_decades if log else _linear)([fourth]), keep))
        return any(changed)

    def update(self, res, title=None):
        """Show another run ``res`` (same arm, task and grid length); True when an axis was rescaled (the whole
        figure must be redrawn), False when only the lines moved."""
        _result(res)
        k = self._every(res)
        for i, (a, b) in enumerate(zip(self.q_lines, self.qdot_lines, strict=True)):
            a.set_data(res.t[k], res.q[k, i])
            b.set_data(res.t[k], res.qdot[k, i])
        self.e_line.set_data(res.t[k], self._err(res.position_error)[k])
        if self.o_line is not None:
            self.o_line.set_data(res.t[k], self._fourth(res)[k])
        if title is not None:
            self.title.set_text(title)
        changed = self._limits(res, keep=True)
        if self.stick_ax is not None:
            sticks, desired, actual = self._stick_data(res)
            _move(self.desired, desired)
            _move(self.actual, actual)
            for line, s in zip(self.stick_lines, sticks, strict=True):
                _move(line, s)
            if changed:
                self._fit_sticks(res)
        return changed

    @property
    def artists(self):
        """The lines that change with the run, and the title."""
        lines = [*self.q_lines, *self.qdot_lines, self.e_line] + ([self.o_line] if self.o_line is not None else [])
        if self.stick_ax is not None:
            lines += [self.desired, self.actual, *self.stick_lines]
        return [*lines, self.title]


_TEX = [(r"\dot q", "q̇"), (r"\|", "‖"), (r"\phi", "φ"), (r"\theta", "ϑ"), ("{", ""), ("}", ""), ("$", "")]
_SUBSCRIPTS = str.maketrans("0123456789", "₀₁₂₃₄₅₆₇₈₉")


def _plain(label):
    """A label's mathtext as plain text, for a browser that draws it: '$\\dot q_{1}$ [rad/s]' → 'q̇₁ [rad/s]'."""
    for tex, text in _TEX:
        label = label.replace(tex, text)
    return re.sub(r"_(\d+)", lambda m: m.group(1).translate(_SUBSCRIPTS), label)


def _dashes(line):
    return {"-": None, "--": [6, 3], "-.": [6, 3, 1, 3], ":": [1, 3]}.get(line.get_linestyle())


def _line_scene(ax, line):
    """One line of ``ax``: its points as float32 bytes (x, y[, z] interleaved; NaN breaks it), and its style."""
    xyz = np.array(line.get_data_3d() if _is_3d(ax) else line.get_data(), dtype=float)
    if xyz.shape[1] > 500 and np.all(np.isfinite(xyz)):  # a long path: 500 points look the same, weigh less
        xyz = xyz[:, np.unique(np.r_[np.arange(0, xyz.shape[1], -(-xyz.shape[1] // 500)), xyz.shape[1] - 1])]
    if not _is_3d(ax) and line.get_transform() != ax.transData:  # axhline: x in axes fractions, across the axes
        xyz[0] = np.interp(xyz[0], [0, 1], ax.get_xlim())
    marker = line.get_marker() if line.get_marker() not in ("None", None, "", " ") else None
    return {"points": xyz.T.astype(np.float32).tobytes(), "dim": len(xyz), "color": mpl.colors.to_hex(line.get_color()),
            "width": float(line.get_linewidth()) if line.get_linestyle() not in ("None", "") else 0.0,
            "dash": _dashes(line), "alpha": 1.0 if line.get_alpha() is None else float(line.get_alpha()),
            "marker": marker, "size": float(line.get_markersize()),
            "fill": mpl.colors.to_hex(line.get_markerfacecolor()) if marker else None}


def _legend_entry(handle, text):
    """[label, colour, dashes, is a patch] of one legend entry: a line's colour and dashes, or a patch's colour."""
    if isinstance(handle, mpl.patches.Patch):
        return [_plain(text.get_text()), mpl.colors.to_hex(handle.get_facecolor()), None, True]
    return [_plain(text.get_text()), mpl.colors.to_hex(handle.get_color()), _dashes(handle), False]


def figure_scene(fig):
    """What a browser view (:mod:`robmod.widgets`) draws of a matplotlib figure of lines: each axes' place, limits,
    log scale, view, labels (mathtext made plain), legend, texts and lines (:func:`_line_scene`), without drawing
    the figure. JSON-ready but for the lines' bytes, which go as binary buffers."""
    if not isinstance(fig, Figure):
        raise TypeError(f"fig must be a matplotlib Figure (e.g. plot.ClikReport(...).fig); got {describe(fig)}")
    width, height = fig.get_size_inches() * fig.dpi
    panels = []
    for ax in fig.axes:
        three = _is_3d(ax)
        legend = ax.get_legend()
        entries = [_legend_entry(handle, text) for handle, text in zip(legend.legend_handles, legend.get_texts(),
                                                                         strict=True)] if legend is not None else []
        panel = {"box": [float(b) for b in ax.get_position().bounds], "dim": 3 if three else 2,
                 "title": _plain(ax.get_title()), "xlabel": _plain(ax.get_xlabel()), "ylabel": _plain(ax.get_ylabel()),
                 "xlim": [float(v) for v in ax.get_xlim()], "ylim": [float(v) for v in ax.get_ylim()],
                 "log": ax.get_yscale() == "log", "legend": entries, "axis": bool(ax.axison),
                 "equal": three or ax.get_aspect() == 1.0,
                 "lines": [_line_scene(ax, line) for line in ax.get_lines()],
                 "texts": [[_plain(t.get_text()), *t.get_position()] for t in ax.texts
                           if t.get_transform() == ax.transAxes],
                 "circles": [[*p.center, p.radius, mpl.colors.to_hex(p.get_facecolor()), float(p.get_alpha() or 1)]
                             for p in ax.patches if isinstance(p, mpl.patches.Circle)]}
        if three:
            panel |= {"zlim": [float(v) for v in ax.get_zlim()], "view": [float(ax.elev), float(ax.azim)]}
        panels.append(panel)
    return {"width": float(width), "height": float(height), "title": _plain(fig.get_suptitle()), "panels": panels}


def clik_report(res, arm=None, title=None, log_errors=True, w_unit=None, obstacle=None):
    """The textbook's CLIK figure (Sec. 3.7.7, Figs. 3.12–3.17): the arm along the path, q, q̇, ‖e_P‖ and |e_O| (or w).

    Parameters
    ----------
    res : clik.Result
    arm : SerialArm, optional
        The arm of the run: with it a stick diagram (the arm drawn 13 times along the run, over the desired
        path) and the joint limits of its robot file, dashed on the joint positions.
    title : str, optional
    log_errors : bool
        Error norms on log axes, limited to the whole decades of the data after the first step.
    w_unit : str, optional
        The unit of the secondary objective w(q), for its axis.
    obstacle : (center, radius), optional
        Drawn in the stick diagram.

    Returns
    -------
    matplotlib Figure
        The stick diagram (with ``arm``) and 2 × 2 panels.
    """
    return ClikReport(res, arm, title, log_errors, w_unit=w_unit, obstacle=obstacle).fig


def clik_compare(results, labels, quantity="position_error", ax=None, log=True):
    """One quantity of several CLIK runs on one axes (e.g. the open-loop drift against the closed loop).

    ``quantity`` names a field of the results: ``position_error`` [m], ``orientation_error_norm`` [rad] or ``w``;
    a log axis is limited to the whole decades of the data after the first step.
    """
    if isinstance(results, (str, bytes)) or not isinstance(results, (list, tuple)) or not results:
        raise TypeError(f"results must be a list of clik.Result; got {describe(results)}")
    for k, res in enumerate(results):
        _result(res, f"results[{k}]")
    if isinstance(labels, (str, bytes)) or not isinstance(labels, (list, tuple)) or len(labels) != len(results):
        raise TypeError(f"labels must be a list of {len(results)} labels, one per result; got {describe(labels)}")
    choice(quantity, tuple(_QUANTITIES), "quantity")
    ax = ax or plt.figure(figsize=(6, 3.5)).add_subplot()
    ys = [np.asarray(getattr(res, quantity), dtype=float) for res in results]
    for res, y, label in zip(results, ys, labels, strict=True):
        ax.plot(res.t, _positive(y) if log else y, label=label, lw=1.3)
    if log:
        ax.set_yscale("log")
        _set_limits(ax, _decades(ys))
    ylabel, title = _QUANTITIES.get(quantity, (quantity.replace("_", " "), None))
    _time_axes(ax, ylabel, title)
    ax.legend(fontsize=8)
    return ax


def frame_indices(t, q, frames=24, events=()):
    """Indices of ``frames`` samples of a motion: equal steps of time plus joint motion (fast motion gets more
    frames), with the sample nearest to each event time among them. Returns a sorted int array."""
    t = numbers(t, "t", "the sample times [s], shape (N,)")
    q = matrices(q, (None, None), "q")
    if t.ndim != 1 or q.ndim != 2 or len(q) != len(t) or not len(t):
        raise ValueError(f"t must be the N sample times, shape (N,), and q the N samples, shape (N, n); got shapes "
                         f"{t.shape} and {q.shape}")
    if isinstance(frames, (bool, np.bool_)) or not isinstance(frames, (int, np.integer)) or not 1 <= frames <= 1000:
        raise TypeError(f"frames must be a whole number of frames from 1 to 1000; got {describe(frames)}")
    events = numbers(list(events), "events", "event times [s]") if len(events) else ()
    motion = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(q, axis=0), axis=1))]
    s = (t - t[0]) / max(t[-1] - t[0], 1e-12) + motion / max(motion[-1], 1e-12)
    idx = np.minimum(np.searchsorted(s, np.linspace(0.0, s[-1], min(frames, len(t)))), len(t) - 1)
    for te in events:
        k = int(np.argmin(np.abs(t - te)))
        idx[np.argmin(np.abs(idx - k))] = k
    return np.unique(idx)


def animate(robot, q, t=None, frames=24, path=None, obstacle=None, events=(), interval=None, figsize=(3.4, 3.4),
            dpi=72):
    """An animation of ``robot`` along the joint trajectory ``q`` (N, n): show it with ``HTML(anim.to_jshtml())``.

    Parameters
    ----------
    robot : SerialArm
    q : array_like, shape (N, n)
    t : array_like, shape (N,), optional
        The time of each sample [s] (default 0, 1, 2, …); every frame is stamped with it.
    frames : int
        How many frames: at equal steps of time plus joint motion, so the fast parts get more of them.
    path : array_like, shape (N, ≥2) or (M, ≥2), optional
        The desired path, drawn dashed; with N rows (``res.x_d``) also the reference point x_d(t) of each frame.
    obstacle : (center, radius), optional
        A circle (2-D) or a point (3-D).
    events : sequence of float or dict of float → str
        Times [s] the text points to (e.g. where a joint peaks): the nearest samples are among the frames,
        stamped in red (with the dict's label).
    interval : float, optional
        Milliseconds per frame; default the motion's duration over the number of frames.
    figsize, dpi
        24 frames of 3.4 in at 72 dpi weigh about 150 KB of HTML (at most 250 KB is the course's rule).

    Returns
    -------
    matplotlib.animation.FuncAnimation
        Its figure is not pyplot's, so only the animation is shown; frames are palette PNGs.
    """
    from matplotlib import animation

    q = serial_arm(robot, "robot").check_q(q)
    t = np.arange(len(q), dtype=float) if t is None else np.asarray(t, dtype=float)
    labels = events if isinstance(events, dict) else dict.fromkeys(events, "")
    idx = frame_indices(t, q, frames, labels)
    marked = {int(np.argmin(np.abs(t - te))): label for te, label in labels.items()}
    dim = 2 if robot.planar else 3
    fig = Figure(figsize=figsize, dpi=dpi)  # not pyplot's: no inline figure besides the animation
    _PaletteCanvas(fig)
    ax = fig.add_subplot(**({"projection": "3d"} if dim == 3 else {}))
    if dim == 2:
        ax.grid(True, alpha=0.3)
    reference = None
    if path is not None:
        path = np.asarray(path, dtype=float)
        path3 = _xyz(path[:, :3])
        _line(ax, path3, "--", color="tab:blue", lw=1)
        if len(path) == len(q):
            reference = _line(ax, path3[idx[:1]], "x", color="tab:blue", ms=8, mew=2)
    if obstacle is not None:
        c, r = obstacle
        if dim == 2:
            ax.add_patch(mpl.patches.Circle(c[:2], r, color="tab:red", alpha=0.4))
        else:
            ax.scatter(*c, s=80, color="tab:red")
    tips = robot.fkine(q)[:, :3, 3]  # the traced path from every sample, not chords between the frames
    trace = _line(ax, tips[:1], "-", color="tab:orange", lw=1)
    drawing = ArmDrawing(robot, ax, q[idx[0]], frames=False, lw=3)
    seen = [robot.skeleton(q[idx]).reshape(-1, 3)] + ([path3] if path is not None else [])
    _fit(ax, np.concatenate(seen), margin=1.1, ticks=4)  # the motion fills the frame
    ax.tick_params(labelsize=7)
    fig.tight_layout()
    stamp = (ax.text2D if dim == 3 else ax.text)(0.03, 0.95, "", transform=ax.transAxes, fontsize=9, va="top")

    def draw(k):
        drawing.update(q[idx[k]])
        _move(trace, tips[: idx[k] + 1])
        if reference is not None:
            _move(reference, path3[idx[k : k + 1]])
        event = marked.get(int(idx[k]))
        stamp.set_text(f"t = {t[idx[k]]:.3f} s" + ("" if event is None else f"  {event}".rstrip()))
        stamp.set_color("tab:red" if event is not None else "k")
        return (*drawing.artists, trace, stamp)

    step = interval or 1000 * (t[-1] - t[0]) / max(len(idx), 1)
    return animation.FuncAnimation(fig, draw, frames=len(idx), interval=step, blit=False)
