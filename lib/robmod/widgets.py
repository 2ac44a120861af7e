"""Lecture tools: live views of an arm, its Jacobian and ellipses, a rotated frame, and the gains of a CLIK run.

Each tool returns an ipywidgets box (controls and numbers above a view); display it as the last expression of a
cell. The arm, Jacobian and rotation views are drawn in the browser (``_BrowserView``, an anywidget module,
``live_view.js``): the kernel sends the scene once, with the arm's kinematics as code generated from the same
formula as the Python code (:attr:`robmod.symbolic.CompiledKinematics.script`), and the view follows its sliders
there, at the display's rate, with no round trip to the kernel; a 3-D view turns (left button), zooms (wheel) and
goes back to its first view (double click). The numbers beside it come from the kernel, a moment later. Why: a
round trip through the kernel for every frame costs a JupyterLab page more than 50 ms on a modest laptop (its
messages, the kernel's busy and idle, ipywidgets' one message in flight), so a kernel-drawn view cannot reach 20
frames per second while a slider is dragged; ``benchmarks/browser_latency.py`` measures both. The CLIK gain
sliders re-run a simulation in the kernel at every move; its report (:class:`robmod.plot.ClikReport`, laid out by
matplotlib but never drawn there) goes to the browser as lines (:func:`robmod.plot.figure_scene`) and is drawn
there. The postures of a moved target (``target_sliders``) are solved in closed form by the kernel and followed,
meanwhile, by Newton's method in the browser. Nothing comes from a CDN: anywidget's front end is installed with the
package. Everything works in JupyterLab 4 and Notebook 7; in tests the boxes are plain objects (``tool.children``,
``html.value``)::

    from robmod import robots, widgets
    widgets.arm_sliders(robots.load("anthropomorphic"))

A live view shows nothing in a static rendering (GitHub, nbviewer): put a static figure before it, and mark its
cell ``# NBVAL_IGNORE_OUTPUT``.

``interactive_output`` shows what a function draws (a new inline figure per call) in an ``Output`` widget, for a
notebook's own plots. It sets the widget's ``outputs`` from the kernel (``_show_in``), never captures (``with out:``).
Output captured while a cell runs makes nbclient (``jupyter nbconvert --execute``, papermill, ``benchmarks/run.py``),
which mimics the widget's front end, write to the kernel's shell socket from its IOPub task; that write can swallow
the socket's wake-up for the cell's ``execute_reply``, and nbclient then waits until the cell's timeout (and goes on
as if nothing happened), or forever without one. Upstream, unfixed in nbclient 0.11 with jupyter_client 8.10:
jupyter/nbclient#312, jupyter/jupyter_client#1059. ``tests/test_headless.py`` fails on any cell that captures.
"""

import asyncio
import html
import math
import sys
import traceback
import warnings
from pathlib import Path

import anywidget
import ipywidgets as w
import numpy as np
import sympy as sp
import traitlets
from IPython import get_ipython
from matplotlib.figure import Figure

from . import differential as dk
from . import orientation as ori
from . import plot, symbolic
from ._checks import choice, describe, flag, function, number, serial_arm, vectors
from .errors import RepresentationSingularityWarning, SingularityError


def _matrix_html(M, title):
    """A small HTML table of a matrix, 4 decimals, for the numeric panel of a widget."""
    M = np.atleast_2d(np.round(np.asarray(M, dtype=float), 4) + 0.0)
    rows = "".join("<tr>" + "".join(f"<td style='padding:0 6px;text-align:right'>{x:.4f}</td>" for x in r) + "</tr>"
                   for r in M)
    return f"<b>{html.escape(title)}</b><table style='font-family:monospace'>{rows}</table>"


class _DragSlider(w.FloatSlider):
    """A FloatSlider whose kernel does not echo each dragged value back to the browser (ipywidgets' ``echo_update``,
    needed only by a second front end on the same kernel): one message less per frame."""

    value = traitlets.CFloat(0.0, help="Float value").tag(sync=True, echo_update=False)


class _DragLogSlider(w.FloatLogSlider):
    """A FloatLogSlider that does not echo either (:class:`_DragSlider`)."""

    value = traitlets.CFloat(1.0, help="Float value").tag(sync=True, echo_update=False)


def _slider(description, value, lo, hi, step, readout=".3f", log=False):
    """A slider that reports every step while it is dragged (in steps of log10 of the value with ``log``), its
    steps through ``value``: the browser's slider snaps to lo + k step, so a first value off that grid (q_2 = 0 on
    a joint from −π) would move before anyone touched it."""
    a, v, b = (math.log10(x) for x in (lo, value, hi)) if log else (float(lo), float(value), float(hi))
    k = round((v - a) / step)
    step = (v - a) / k if k > 0 else step
    common = dict(value=float(value), step=step, description=description, continuous_update=True,
                  readout_format=readout, layout=w.Layout(width="320px"))
    if log:
        return _DragLogSlider(base=10, min=a, max=b, **common)
    return _DragSlider(min=a, max=b, **common)


def _one(x, n, name, what):
    """One vector of ``n`` finite numbers (the first configuration, the first angles); ValueError naming ``name``."""
    arr = vectors(x, n, name, f"{name} must hold {what}; got shape {{shape}}")
    if arr.ndim != 1:
        raise ValueError(f"{name} must hold {what}, one vector; got shape {arr.shape}")
    return arr


def _joint_sliders(arm, q0):
    """One slider per joint, within :meth:`SerialArm.joint_ranges`, starting at q0 (clipped; zeros by default)."""
    serial_arm(arm)
    lim = arm.joint_ranges()
    q0 = np.zeros(arm.n) if q0 is None else _one(q0, arm.n, "q0", f"{arm.n} joint values for {arm.name or 'the arm'}")
    q0 = np.clip(q0, lim[:, 0], lim[:, 1])
    return [_slider(name, q0[i], *lim[i], 0.01) for i, name in enumerate(arm.joint_names)], w.HTML()


class _BrowserView(anywidget.AnyWidget):
    """A live view drawn in the browser by ``live_view.js`` from a scene sent once (:func:`robmod.plot.arm_scene`,
    :func:`robmod.plot.rotation_scene`): the view follows its ``controls`` (sliders) there, at the display's rate,
    with no round trip to the kernel, and a 3-D view turns and zooms with the mouse. With ``scene["figure"]`` it
    draws the ``figure`` the kernel sends instead (:func:`robmod.plot.figure_scene`), at every change."""

    _esm = Path(__file__).with_name("live_view.js")
    scene = traitlets.Dict().tag(sync=True)
    controls = traitlets.List().tag(sync=True, **w.widget_serialization)
    figure = traitlets.Dict().tag(sync=True)
    postures = traitlets.Dict().tag(sync=True)


def _assemble(controls, numbers, view, update):
    """Wire the controls to ``update`` (:func:`_coalesced`), run it once, and lay out: controls and numbers above
    the view."""
    redraw = _coalesced(update)
    for c in controls:
        c.observe(redraw, names="value")
    update()
    return w.VBox([w.HBox([w.VBox(controls, layout=w.Layout(flex="0 0 auto")), numbers]), view])


def _coalesced(update):
    """``update`` for a control's change: at once when a cell or a test sets the control, and just after the
    kernel's reply when the browser does (a slider dragged). ipywidgets sends a dragged slider's next value only
    when the kernel has said it is idle; so the kernel says so at once, the next value travels while this one is
    handled, and the values that arrived meanwhile make one update, the last one."""
    pending = []

    def run():
        pending.clear()
        update()

    def changed(_change=None):
        loop = _browser_message_loop()
        if loop is None:
            update()
        elif not pending:
            pending.append(loop.call_soon(run))

    return changed


def _browser_message_loop():
    """The kernel's event loop while it handles a message from the browser (a comm message), else None."""
    kernel = getattr(get_ipython(), "kernel", None)
    if kernel is None or not hasattr(kernel, "get_parent"):
        return None
    if kernel.get_parent("shell").get("header", {}).get("msg_type") != "comm_msg":
        return None
    try:
        return asyncio.get_running_loop()
    except RuntimeError:
        return None


def _pose(kin, q):
    """T_e (4 × 4) and J (6 × n) from the arm's generated kinematics."""
    T, J = kin(q)
    return np.vstack([T, [0.0, 0.0, 0.0, 1.0]]), J


def arm_sliders(arm, q0=None, frames=True, workspace=0):
    """One slider per joint of ``arm``: the arm moves while a slider is dragged, and T_e^b(q) is printed.

    The drawing is made in the browser from the arm's generated kinematics, so it follows the slider at the
    display's rate; the printed T_e comes from the kernel, a moment later. A 3-D view turns with the mouse (left
    button), zooms with the wheel, and a double click puts the first view back.

    Parameters
    ----------
    arm : SerialArm
    q0 : array_like, shape (n,), optional
        The first configuration (clipped to the slider ranges); zeros by default.
    frames : bool
        Draw the DH frames.
    workspace : int
        Also draw that many sampled end-effector positions (the workspace as a faint cloud, to turn with the
        mouse); none by default.

    Returns
    -------
    ipywidgets.VBox
        ``children[0]``: the sliders and the numbers (HTML); ``children[1]``: the view.
    """
    sliders, numbers = _joint_sliders(arm, q0)
    frames = flag(frames, "frames")
    kin = arm.compiled()
    view = _BrowserView(scene=plot.arm_scene(arm, [s.value for s in sliders], frames, workspace=workspace),
                        controls=sliders)

    def update(*_):
        numbers.value = _matrix_html(_pose(kin, np.array([s.value for s in sliders]))[0], "T_e(q)")

    return _assemble(sliders, numbers, view, update)


def jacobian_explorer(arm, q0=None, task=None, scale=0.3, force=False):
    """Joint sliders showing the arm with its velocity ellipse (and the force ellipse with ``force=True``), and
    J(q), σ(J), w(q) and any singularity, live while a slider is dragged.

    The drawing (arm and ellipses, from the generated J) is made in the browser, at the display's rate; J, σ(J),
    w and the singularities are printed by the kernel (:mod:`robmod.differential`), a moment later.

    Parameters
    ----------
    arm : SerialArm
    q0 : array_like, shape (n,), optional
    task : str, optional
        The rows of J printed (default the arm's task space); the ellipses use the position rows.
    scale : float
        Metres on the drawing per m/s (velocity) or per N/(N m) (force).
    force : bool
        Also the force ellipse (lengths 1/σ_i), the velocity ellipse's dual.

    Returns
    -------
    ipywidgets.VBox
    """
    serial_arm(arm)
    task = task or dk.task_of(arm)
    scale = number(scale, "scale", positive=True)
    flag(force, "force")
    sliders, numbers = _joint_sliders(arm, q0)
    kin = arm.compiled()
    title = f"{arm.title}: {'velocity and force ellipses' if force else 'velocity ellipse'} (×{scale})"
    scene = plot.arm_scene(arm, [s.value for s in sliders], frames=False, title=title)
    kinds = [("velocity", "#9467bd", False)] + ([("force", "#2ca02c", True)] if force else [])  # tab:purple, green
    scene["ellipses"] = [{"name": name, "color": color, "force": dual, "scale": scale, "cap": 10 * (arm.reach() or 1.0)}
                         for name, color, dual in kinds]
    view = _BrowserView(scene=scene, controls=sliders)

    def update(*_):
        q = np.array([s.value for s in sliders])
        Jt = dk.task_jacobian(_pose(kin, q)[1], task)
        kinds = dk.singularities(arm, q, tol=1e-3)
        numbers.value = (_matrix_html(Jt, f"J ({task} rows)") + _matrix_html(dk.singular_values(Jt), "σ(J)")
                         + f"<b>w = √det(J Jᵀ) = {dk.manipulability(Jt):.4f}</b><br>"
                         + (f"<b style='color:#b00'>singular: {', '.join(kinds)}</b>" if kinds else ""))

    return _assemble(sliders, numbers, view, update)


def _postures_html(sols, names):
    """The postures of an IK solution as an HTML table: one row per posture, its label, then q [rad, m]."""
    head = "".join(f"<th style='padding:0 6px'>{html.escape(n)}</th>" for n in names)
    rows = "".join(f"<tr><td style='padding:0 6px'>({chr(97 + k)}) {html.escape(str(label))}</td>"
                   + "".join(f"<td style='padding:0 6px;text-align:right'>{x:.4f}</td>" for x in np.round(q, 4) + 0.0)
                   + "</tr>" for k, (q, label) in enumerate(zip(np.asarray(sols.q, dtype=float), sols.labels,
                                                                 strict=True)))
    return (f"<b>q of each posture</b><table style='font-family:monospace'><tr><th></th>{head}</tr>{rows}</table>")


def target_sliders(arm, solve, p0, z_axes=()):
    """Sliders for a target position p: the inverse kinematics' postures of ``arm`` move while a slider is dragged,
    one panel each, and q of every posture is printed.

    The kernel solves in closed form (``solve(arm, p)``, e.g. :func:`robmod.ik.anthropomorphic`), a moment after
    each move; meanwhile the browser follows every posture to the slider's target by Newton's method on the arm's
    generated kinematics (q ← q + J_P⁻¹ (p − p_e), the iteration of chapter 03, Sec. 11), from where it was, so the
    arms move at the display's rate. A posture Newton does not bring to the target (out of reach, at a singularity)
    is drawn faded until the kernel answers. The kernel's errors (out of reach) and warnings (a singular posture)
    are printed. A 3-D view turns and zooms with the mouse, every panel together.

    Parameters
    ----------
    arm : SerialArm
        An arm with as many joints as the target has coordinates (3 in space, 2 for a planar arm), so that J_P is
        square for Newton's method.
    solve : callable
        ``solve(arm, p)`` → :class:`robmod.ik.Solutions`, e.g. ``ik.anthropomorphic`` or ``ik.two_link_planar``.
    p0 : array_like, shape (3,) or (2,)
        The first target [m], within reach: ``solve(arm, p0)`` must succeed.
    z_axes : sequence of int
        Frames i whose axis z_i (the axis of joint i + 1) is drawn as an arrow, as :func:`robmod.plot.solutions`
        draws it: ``(2,)`` tells apart the anthropomorphic arm's postures that lie on one segment.

    Returns
    -------
    ipywidgets.VBox
        ``children[0]``: the sliders and the postures (HTML); ``children[1]``: the view.

    Raises
    ------
    ValueError
        When the arm has not as many joints as the target coordinates, p0 is not a target within reach, or a
        frame of z_axes is not one of the arm's.
    TypeError
        When z_axes is not a tuple of ints, or ``solve`` returns no Solutions.
    """
    serial_arm(arm)
    function(solve, "solve", "(arm, p) → ik.Solutions")
    dim = 2 if arm.planar else 3
    if arm.n != dim:
        raise ValueError(f"target_sliders moves a position target with as many joints as coordinates (J_P square): "
                         f"{dim} for a {'planar' if dim == 2 else 'spatial'} arm; "
                         f"{arm.name or 'the arm'} has {arm.n} joints")
    p0 = _one(p0, dim, "p0", f"{dim} coordinates of the target [m]")
    try:
        first = solve(arm, p0)
    except ValueError as err:
        raise ValueError(f"p0 must be a target that {arm.name or 'the arm'} reaches: {err}") from err
    if not (hasattr(first, "q") and hasattr(first, "labels")):
        raise TypeError(f"solve must return the Solutions of an ik solver (rows q, labels); got {describe(first)}")
    reach, base = arm.reach() or 1.0, arm.base[:dim, 3]
    sliders = [_slider(f"p_{axis}", p0[i], round(base[i] - 1.05 * reach, 2), round(base[i] + 1.05 * reach, 2), 0.01)
               for i, axis in enumerate("xyz"[:dim])]
    if not isinstance(z_axes, (tuple, list)) or not all(isinstance(i, int) and not isinstance(i, bool) for i in z_axes):
        raise TypeError(f"z_axes must be a tuple of frame numbers (ints, e.g. (2,)); got {describe(z_axes)}")
    if not all(0 <= i <= arm.n for i in z_axes):
        raise ValueError(f"z_axes must be frame numbers 0 … {arm.n}; got {z_axes}")
    numbers = w.HTML(layout=w.Layout(min_height="270px"))  # the table and a warning: the view below stays put
    count = max(len(first.labels), 1)
    cols = count if count <= 2 else (2 if count == 4 else 4)
    scene = plot.arm_scene(arm, first.q[0], frames=False, title=f"{arm.title}: the {count} postures for")
    scene["arm"]["joint_axes"] = False
    # about the base; in 3-D a cube of half-width 0.75 reach: its corners fill a panel, and so does the ball of the
    # reach (the arms larger than in the whole workspace's cube); in 2-D the square holds that ball
    scene["center"], scene["half"] = arm.base[:3, 3].tolist(), (1.05 if dim == 2 else 0.75) * reach
    if dim == 3:  # the first view sees the target's vertical plane at 50°: the z axes across it show
        scene["view"] = [plot.VIEW[0], math.degrees(math.atan2(p0[1] - base[1], p0[0] - base[0])) - 50.0]
    scene["postures"] = {"cols": cols, "rows": -(-count // cols), "panel": 340 if cols <= 2 else 250,
                         "tol": 1e-9 * reach, "z_axes": list(z_axes), "arrow": 0.25 * reach}
    view = _BrowserView(scene=scene, controls=sliders)

    def update(*_):
        p = np.array([s.value for s in sliders])
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            try:
                sols = solve(arm, p)
            except (SingularityError, ValueError) as err:
                view.postures = {"q": [], "labels": []}
                numbers.value = f"<span style='color:#b00'>{html.escape(str(err))}</span>"
                return
        view.postures = {"q": np.asarray(sols.q, dtype=float).tolist(), "labels": [str(x) for x in sols.labels]}
        once = dict.fromkeys(str(c.message) for c in caught)  # each warning once
        numbers.value = _postures_html(sols, arm.joint_names) + "".join(
            f"<br><span style='color:#a60;font-size:90%'>⚠ {html.escape(m)}</span>" for m in once)

    return _assemble(sliders, numbers, view, update)


_REPRESENTATIONS = {"ZYZ Euler": ori.euler_zyz_to_rot, "RPY": ori.rpy_to_rot}
_ANGLE_AXES = {"ZYZ Euler": ori.ANGLE_AXES["euler_zyz"], "RPY": ori.ANGLE_AXES["rpy"]}


def _rotation_script():
    """The body of a JavaScript function of [representation, φ, ϑ, ψ] returning ``{R}``: ZYZ Euler angles,
    eq. (2.18), or RPY, eq. (2.21), the rotations about the axes of :data:`robmod.orientation.ANGLE_AXES`,
    generated by sympy."""
    angles, about = sp.symbols("a b c", real=True), (symbolic.rotx, symbolic.roty, symbolic.rotz)
    R = {name: sp.prod([about[axis](x) for axis, x in zip(axes, angles, strict=True)], start=sp.eye(3))
         for name, axes in _ANGLE_AXES.items()}
    entries = {name: "[" + ", ".join(sp.printing.jscode(x) for x in M) + "]" for name, M in R.items()}
    return (f"const [representation, a, b, c] = values;\n"
            f"return {{R: representation === 'RPY' ? {entries['RPY']} : {entries['ZYZ Euler']}}};")


def rotation_explorer(angles=(0.5, 0.6, -0.3), representation="ZYZ Euler"):
    """Three angle sliders (ZYZ or RPY) turning a frame live, with R, ZYZ, RPY, angle/axis and the quaternion.

    The frame is drawn in the browser, at the display's rate (it turns and zooms with the mouse too); the
    numbers are printed by the kernel (:mod:`robmod.orientation`), a moment later.

    Parameters
    ----------
    angles : (float, float, float)
        The first [φ, ϑ, ψ] [rad].
    representation : {"ZYZ Euler", "RPY"}
        What the sliders mean.

    Returns
    -------
    ipywidgets.VBox
    """
    angles = _one(angles, 3, "angles", "three angles [φ, ϑ, ψ]")
    choice(representation, tuple(_REPRESENTATIONS), "representation")
    pick = w.Dropdown(options=list(_REPRESENTATIONS), value=representation, description="angles")
    sliders = [_slider(name, a, -np.pi, np.pi, 0.01) for name, a in zip(("φ", "ϑ", "ψ"), angles, strict=True)]
    numbers = w.HTML()
    view = _BrowserView(scene=plot.rotation_scene(_rotation_script()), controls=[pick, *sliders])

    def update(*_):
        R = _REPRESENTATIONS[pick.value]([s.value for s in sliders])
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RepresentationSingularityWarning)
            zyz, rpy = ori.rot_to_euler_zyz(R), ori.rot_to_rpy(R)
            theta, r = ori.rot_to_angle_axis(R)
        numbers.value = "".join([
            _matrix_html(R, "R"), _matrix_html(zyz, "ZYZ [φ, ϑ, ψ]"), _matrix_html(rpy, "RPY [φ, ϑ, ψ]"),
            _matrix_html(np.r_[theta, r], "angle/axis [ϑ, r]"), _matrix_html(ori.rot_to_quat(R), "quaternion [η, ε]"),
        ])

    return _assemble([pick, *sliders], numbers, view, update)


def _gain_control(name, spec):
    """A control for one gain: an ipywidgets control as it is, or (value, min, max) as a slider that reports
    while dragged (logarithmic when it spans two decades or more)."""
    if isinstance(spec, w.ValueWidget):
        return spec
    expected = (f"gains[{name!r}] must be (value, min, max) with min ≤ value ≤ max and min < max, or an ipywidgets "
                "control")
    triple = vectors(spec, 3, f"gains[{name!r}]", expected + "; got shape {shape}")
    if triple.shape != (3,):
        raise ValueError(f"{expected}; got shape {triple.shape}")
    value, lo, hi = (float(v) for v in triple)
    if not lo <= value <= hi or lo == hi:
        raise ValueError(f"{expected}; got {spec!r:.60}")
    log = lo > 0 and hi / lo >= 100
    return _slider(name, value, lo, hi, 0.02 if log else (hi - lo) / 200, ".4g", log)


def _title(values, res):
    """The live report's title: the gains, and the largest position error of the run."""
    gains = ", ".join(f"{k} = {v:.4g}" if isinstance(v, float) else f"{k}: {v}" for k, v in values.items())
    return f"{gains}: max ‖e_P‖ = {res.position_error.max():.3e} m"


def clik_gains(arm, run, gains, **report_options):
    """Sliders for the gains of a CLIK run: every move calls ``run(**gains)`` again and redraws its report
    (:class:`robmod.plot.ClikReport`: the arm along the path, q, q̇, ‖e_P‖, |e_O| or w) while a slider is dragged.

    Parameters
    ----------
    arm : SerialArm
        The arm of the runs (for the stick diagram and the joint limits).
    run : callable
        ``run(**values)`` → :class:`robmod.clik.Result`, e.g. a ``clik.simulate`` call with the gains filled in.
        A ``SingularityError`` or ``ValueError`` it raises is shown above the figure, and the last run stays.
    gains : dict
        Name → (value, min, max) for a slider, or any ipywidgets control (e.g. a Dropdown of objectives).
    **report_options
        Passed to :class:`robmod.plot.ClikReport` (``w_unit``, ``obstacle``, ``log_errors``).

    Returns
    -------
    ipywidgets.VBox
        ``children[0]``: the controls and the message (HTML); ``children[1]``: the figure's canvas.

    Examples
    --------
    >>> def run(K_P=500.0):                                    # doctest: +SKIP
    ...     return clik.simulate(arm, ref, q0, "inverse", "planar_position", K_P)
    >>> widgets.clik_gains(arm, run, {"K_P": (500.0, 10.0, 5000.0)})   # doctest: +SKIP
    """
    serial_arm(arm)
    function(run, "run", "(**gains) → clik.Result")
    if not isinstance(gains, dict) or not gains:
        raise TypeError(f"gains must be a dict of name → (value, min, max) or an ipywidgets control; got "
                        f"{describe(gains)}")
    controls = {name: _gain_control(name, spec) for name, spec in gains.items()}
    size = (11.5, 5.4)
    message = w.HTML()
    view = _BrowserView(scene={"figure": True, "width": size[0] * plot.SCREEN_DPI, "height": size[1] * plot.SCREEN_DPI})
    shown = {}

    def update(*_):
        values = {name: c.value for name, c in controls.items()}
        try:
            res = run(**values)
        except (SingularityError, ValueError) as err:
            message.value = f"<span style='color:#b00'>{html.escape(str(err))}</span>"
            return
        message.value = f"<b>{html.escape(_title(values, res))}</b>"
        if shown.get("kind") == (res.task, res.w is None, res.q.shape):
            shown["report"].update(res)
        else:  # the first run, or another task or objective: other panels
            figure = Figure(figsize=size, dpi=plot.SCREEN_DPI)  # laid out, never drawn: the browser draws it
            shown["report"] = plot.ClikReport(res, arm, fig=figure, points=300, **report_options)
            shown["kind"] = (res.task, res.w is None, res.q.shape)
        view.figure = plot.figure_scene(shown["report"].fig)

    return _assemble(list(controls.values()), message, view, update)


def _show_in(out, draw, *args, **kwargs):
    """Run ``draw(*args, **kwargs)`` and make what it shows (figures, printed text, warnings, an error) the content
    of the ``Output`` widget ``out``, replacing the old content in one state update: no capture, no message for a
    front end to route (see the module's note), no flicker."""
    from IPython.utils.capture import capture_output

    _flush_inline_figures()  # figures made earlier in the cell stay in the cell
    with capture_output() as shown:
        try:
            draw(*args, **kwargs)
            _flush_inline_figures()  # figures the function left open, as ipywidgets' interactive_output shows them
        except Exception:  # shown where the figure would be, as ``with out:`` does
            print(traceback.format_exc(), file=sys.stderr)
    outputs = [{"output_type": "stream", "name": name, "text": text}
               for name, text in (("stdout", shown.stdout), ("stderr", shown.stderr)) if text]
    outputs += [{"output_type": "display_data", "data": o.data, "metadata": o.metadata} for o in shown.outputs]
    out.outputs = tuple(outputs)


def _flush_inline_figures():
    """Show the figures still open, if the backend is IPython's inline one (a no-op anywhere else)."""
    from ipywidgets.widgets.interaction import show_inline_matplotlib_plots

    show_inline_matplotlib_plots()


def interactive_output(f, controls):
    """``ipywidgets.interactive_output(f, controls)`` that cannot stall a headless run: ``f(**values)`` is called at
    once and at every change of a control, and what it shows (a matplotlib figure, printed text) fills the returned
    ``Output`` widget. Lay the controls out yourself, as with ipywidgets'::

        W.VBox([W.HBox(list(sliders.values())), widgets.interactive_output(redraw, sliders)])
    """
    function(f, "f", "(**values) that draws or prints")
    if not isinstance(controls, dict) or not all(isinstance(c, w.ValueWidget) for c in controls.values()):
        raise TypeError(f"controls must be a dict of name → ipywidgets control (a slider, a dropdown); got "
                        f"{describe(controls)}")
    out = w.Output()

    def update(*_):
        _show_in(out, f, **{name: c.value for name, c in controls.items()})

    for c in controls.values():
        c.observe(update, names="value")
    update()
    return out


__all__ = ["arm_sliders", "clik_gains", "interactive_output", "jacobian_explorer", "rotation_explorer",
           "target_sliders"]
