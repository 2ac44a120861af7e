"""Lecture tools (ipywidgets): joint sliders on any arm, and a live frame with all its representations.

Each tool returns an ipywidgets box; display it as the last expression of a cell. The figure is redrawn
into an ``Output`` widget and the numbers into an ``HTML`` widget, so the tool works in JupyterLab, in
a static rendering (the stored widget state) and in tests (``tool.children``, ``html.value``)::

    from robmod import robots, widgets
    widgets.arm_sliders(robots.load("anthropomorphic"))

The figure is put into the ``Output`` widget by setting its ``outputs`` from the kernel (``_show_in``), never by
capturing (``with out:``). A capture while a cell runs makes nbclient (``jupyter nbconvert --execute``, papermill,
``benchmarks/run.py``) answer as the widget's front end on the kernel's shell socket, and that write can hide the
cell's ``execute_reply`` from nbclient until the cell's timeout, or forever without one (nbclient 0.11 with
jupyter_client 8.10, unfixed upstream: jupyter/nbclient#312, jupyter/jupyter_client#1059).
``interactive_output`` is ``ipywidgets.interactive_output`` built the same way.
"""

import html
import sys
import traceback
import warnings

import ipywidgets as w
import matplotlib.pyplot as plt
import numpy as np

from . import differential as dk
from . import orientation as ori
from . import plot
from .errors import RepresentationSingularityWarning


def _matrix_html(M, title):
    """A small HTML table of a matrix, 4 decimals, for the numeric panel of a widget."""
    M = np.atleast_2d(np.round(np.asarray(M, dtype=float), 4) + 0.0)
    rows = "".join("<tr>" + "".join(f"<td style='padding:0 6px;text-align:right'>{x:.4f}</td>" for x in r) + "</tr>"
                   for r in M)
    return f"<b>{html.escape(title)}</b><table style='font-family:monospace'>{rows}</table>"


def _slider(description, value, lo, hi, step):
    return w.FloatSlider(value=float(value), min=float(lo), max=float(hi), step=step, description=description,
                         continuous_update=False, readout_format=".3f", layout=w.Layout(width="320px"))


def joint_ranges(arm):
    """Slider range of every joint: its qlim, else [−π, π] (revolute) or [0, 1] m (prismatic)."""
    lim = arm.qlim
    for i, link in enumerate(arm.links):
        if np.isnan(lim[i, 0]):
            lim[i] = (-np.pi, np.pi) if link.revolute else (0.0, 1.0)
    return lim


def _joint_sliders(arm, q0):
    """One slider per joint, within its range, starting at q0 (clipped; zeros by default)."""
    lim = joint_ranges(arm)
    q0 = np.clip(np.zeros(arm.n) if q0 is None else arm.check_q(q0), lim[:, 0], lim[:, 1])
    return [_slider(name, q0[i], *lim[i], 0.01) for i, name in enumerate(arm.joint_names)], w.Output(), w.HTML()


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
    out = w.Output()

    def update(*_):
        _show_in(out, f, **{name: c.value for name, c in controls.items()})

    for c in controls.values():
        c.observe(update, names="value")
    update()
    return out


def _assemble(controls, numbers, out, update):
    """Wire the controls to ``update``, draw once, and lay out: controls and numbers above the figure."""
    for c in controls:
        c.observe(update, names="value")
    update()
    return w.VBox([w.HBox([w.VBox(controls), numbers]), out])


def arm_sliders(arm, q0=None, frames=True):
    """One slider per joint of ``arm``; the arm is redrawn and T_e^b(q) printed at every move."""
    sliders, out, numbers = _joint_sliders(arm, q0)

    def update(*_):
        q = np.array([s.value for s in sliders])
        numbers.value = _matrix_html(arm.fkine(q), "T_e(q)")
        _show_in(out, draw, q)

    def draw(q):
        ax = plot.arm(arm, q, frames=frames)
        ax.set_title(arm.title)
        plt.show()

    return _assemble(sliders, numbers, out, update)


def jacobian_explorer(arm, q0=None, task=None, scale=0.3, force=False):
    """Joint sliders showing the arm with its velocity ellipse (and the force ellipse with ``force=True``),
    and J(q), w(q), σ(J) and any singularity, live."""
    task = task or dk.task_of(arm)
    sliders, out, numbers = _joint_sliders(arm, q0)

    def update(*_):
        q = np.array([s.value for s in sliders])
        J = dk.task_jacobian(arm.jacobian(q), task)
        kinds = dk.singularities(arm, q, tol=1e-3)
        numbers.value = (_matrix_html(J, f"J ({task} rows)") + _matrix_html(dk.singular_values(J), "σ(J)")
                         + f"<b>w = √det(J Jᵀ) = {dk.manipulability(J):.4f}</b><br>"
                         + (f"<b style='color:#b00'>singular: {', '.join(kinds)}</b>" if kinds else ""))
        _show_in(out, draw, q)

    def draw(q):
        ax = plot.arm(arm, q)
        plot.velocity_ellipse(arm, q, ax=ax, scale=scale, label="velocity")
        if force:
            plot.velocity_ellipse(arm, q, ax=ax, scale=scale, force=True, color="tab:green", label="force")
            ax.legend(fontsize=8)
        ax.set_title(f"{arm.title}: {'velocity and force ellipses' if force else 'velocity ellipse'} (×{scale})")
        plt.show()

    return _assemble(sliders, numbers, out, update)


_REPRESENTATIONS = {"ZYZ Euler": ori.euler_zyz_to_rot, "RPY": ori.rpy_to_rot}


def rotation_explorer(angles=(0.5, 0.6, -0.3), representation="ZYZ Euler"):
    """Three angle sliders (ZYZ or RPY) driving a rotated frame, with R, ZYZ, RPY, angle/axis and quaternion."""
    pick = w.Dropdown(options=list(_REPRESENTATIONS), value=representation, description="angles")
    sliders = [_slider(name, a, -np.pi, np.pi, 0.01) for name, a in zip(("φ", "ϑ", "ψ"), angles, strict=True)]
    out, numbers = w.Output(), w.HTML()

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
        _show_in(out, draw, R)

    def draw(R):
        plot.rotation(R)
        plt.show()

    return _assemble([pick, *sliders], numbers, out, update)


__all__ = ["arm_sliders", "interactive_output", "jacobian_explorer", "joint_ranges", "rotation_explorer"]
