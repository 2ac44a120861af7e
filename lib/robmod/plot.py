"""Figures for the course (matplotlib): planar and spatial arms with their frames, workspaces, rotated frames.

Every function draws into ``ax`` (made when not given) and returns it, so figures compose; none calls
``plt.show()``, and none needs a special front end::

    >>> from robmod import robots, plot
    >>> ax = plot.arm(robots.load("three_link_planar"), [0.3, 0.6, -0.4])
"""

import matplotlib.pyplot as plt
import numpy as np

from . import differential, transforms

AXIS_COLORS = ("tab:red", "tab:green", "tab:blue")  # x, y, z
LINK_COLOR = "0.25"
FIGSIZE = (5.0, 5.0)


def axes(dim=2, ax=None, figsize=FIGSIZE):
    """``ax`` if given, else a new 2-D (equal aspect) or 3-D axes in a figure of ``figsize``."""
    if ax is not None:
        return ax
    fig = plt.figure(figsize=figsize)
    if dim == 3:
        return fig.add_subplot(projection="3d")
    ax = fig.add_subplot()
    ax.set_aspect("equal")
    ax.grid(True, alpha=0.3)
    return ax


def _is_3d(ax):
    return getattr(ax, "name", "") == "3d"


def frame(T, ax=None, scale=0.1, label=None, dim=None, alpha=1.0):
    """Draw a coordinate frame T (4×4, or 3×3 at the origin): x red, y green, z blue (z left out in 2-D)."""
    T = np.asarray(T, dtype=float)
    if T.shape == (3, 3):
        T = transforms.homogeneous(T)
    T = transforms.check(T, "T")
    ax = axes(dim or 3, ax)
    o = T[:3, 3]
    for k in range(3 if _is_3d(ax) else 2):
        tip = o + scale * T[:3, k]
        if _is_3d(ax):
            ax.plot(*np.stack([o, tip]).T, color=AXIS_COLORS[k], lw=2, alpha=alpha)
        else:
            ax.annotate("", xy=tip[:2], xytext=o[:2], arrowprops=dict(arrowstyle="->", color=AXIS_COLORS[k],
                                                                       lw=1.5, alpha=alpha))
    if label:
        pos = o + 0.6 * scale * (T[:3, 0] + T[:3, 1])
        if _is_3d(ax):
            ax.text(*pos, label, fontsize=9)
        else:
            ax.text(*pos[:2], label, fontsize=9)
    return ax


def _reach(arm):
    """A length that scales the drawing: the sum of the arm's link lengths (and offsets, in 3-D), at least 0.2 m."""
    lengths = [abs(link.a) + (0.0 if arm.planar else abs(link.d)) for link in arm.links]
    lengths.append(np.linalg.norm(arm.tool[:3, 3]))
    prismatic = [link.qlim[1] for link in arm.links if not link.revolute and link.qlim is not None]
    return max(sum(lengths) + sum(abs(p) for p in prismatic), 0.2)


def _set_cube(ax, center, half, unit=" [m]"):
    for setter, c in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), center, strict=True):
        setter(c - half, c + half)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x" + unit)
    ax.set_ylabel("y" + unit)
    ax.set_zlabel("z" + unit)


def arm(robot, q, ax=None, frames=True, color=LINK_COLOR, label=None, alpha=1.0, limits=True, lw=4):
    """Draw ``robot`` at configuration ``q``: links, joints, base and end-effector, with frames 0 … n, e.

    A planar arm is drawn in the x–y plane, any other in 3-D. ``limits`` fixes the view to the arm's reach,
    so a sequence of drawings (or a slider) does not rescale.
    """
    q = robot.check_q(q)
    if q.ndim != 1:
        raise ValueError(f"plot.arm draws one configuration; got q of shape {q.shape}")
    dim = 2 if robot.planar else 3
    ax = axes(dim, ax)
    pts, body = robot.points(q), robot.skeleton(q)
    T = robot.fkine_all(q)
    reach = _reach(robot)
    if _is_3d(ax):
        ax.plot(*body.T, "-", color=color, lw=lw, alpha=alpha, label=label)
        ax.plot(*pts[:-1].T, "o", color=color, ms=6, mfc="white", alpha=alpha)
        ax.scatter(*pts[-1], color="tab:orange", s=30, zorder=5)
        if limits:
            _set_cube(ax, robot.base[:3, 3] + [0, 0, 0.25 * reach], 0.75 * reach)
    else:
        ax.plot(body[:, 0], body[:, 1], "-", color=color, lw=lw, alpha=alpha, label=label)
        ax.plot(pts[:-1, 0], pts[:-1, 1], "o", color=color, ms=7, mfc="white", alpha=alpha)
        ax.plot(*pts[0, :2], marker="s", color="k", ms=10)
        ax.plot(*pts[-1, :2], marker="o", color="tab:orange", ms=6)
        if limits:
            ax.set_xlim(-1.1 * reach, 1.1 * reach)
            ax.set_ylim(-1.1 * reach, 1.1 * reach)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
    if frames:
        scale = 0.15 * reach
        for i in range(robot.n + 1):
            frame(T[i], ax, scale=scale, label=str(i + robot.first_joint - 1), alpha=0.8 * alpha)
        if not np.allclose(robot.tool, np.eye(4)):
            frame(T[-1] @ robot.tool, ax, scale=scale, label="e", alpha=0.8 * alpha)
    return ax


def solutions(robot, sols, ax=None, z_axes=(), scale=0.25):
    """All the IK solutions of one target on one figure: one colour and legend entry each (book Fig. 2.27).

    Each is drawn thinner than the one before, so coinciding links show as stripes; ``z_axes`` lists frames
    i whose axis z_i (the axis of joint i+1) is drawn as an arrow in the solution's colour.
    """
    ax = axes(2 if robot.planar else 3, ax)
    if _is_3d(ax):
        ax.computed_zorder = False  # keep the drawing order
    for k, (q, label) in enumerate(zip(sols.q, sols.labels, strict=True)):
        arm(robot, q, ax=ax, frames=False, color=f"C{k}", label=label, lw=10 - 8 * k / len(sols))
        for T in robot.fkine_all(q)[list(z_axes)]:
            if _is_3d(ax):
                ax.quiver(*T[:3, 3], *(scale * T[:3, 2]), color=f"C{k}", lw=2)
    ax.legend(fontsize=8, loc="upper left")
    return ax


def workspace(robot, samples=20000, seed=0, ax=None, color="tab:blue"):
    """Scatter of end-effector positions over ``samples`` random configurations within the joint limits."""
    q = robot.random_q(samples, seed)
    p = robot.fkine(q)[:, :3, 3]
    dim = 2 if robot.planar else 3
    ax = axes(dim, ax)
    if _is_3d(ax):
        ax.scatter(*p.T, s=1, alpha=0.2, color=color)
        reach = _reach(robot)
        _set_cube(ax, robot.base[:3, 3], reach)
    else:
        ax.scatter(p[:, 0], p[:, 1], s=1, alpha=0.2, color=color)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
    return ax


def rotation(R, ax=None, label="R", reference=True, axis_names=("x'", "y'", "z'")):
    """Draw the frame rotated by R (solid, its axes named) over the reference frame (faint), both at the origin."""
    ax = axes(3, ax)
    if reference:
        frame(np.eye(3), ax, scale=1.0, alpha=0.25)
    frame(R, ax, scale=1.0, label=label)
    R = np.asarray(R, dtype=float)[:3, :3]
    for j, name in enumerate(axis_names or ()):
        ax.text(*(1.1 * R[:, j]), name, fontsize=10)
    _set_cube(ax, np.zeros(3), 1.1, unit="")
    return ax


def ellipse(center, U, lengths, ax=None, color="tab:purple", alpha=0.8, label=None):
    """Draw the ellipse (2-D) or ellipsoid (3-D) centred at ``center`` with semi-axes lengths[i] U[:, i]."""
    center, U, lengths = np.asarray(center, float), np.asarray(U, float), np.asarray(lengths, float)
    dim = U.shape[0]
    ax = axes(dim, ax)
    if dim == 2:
        t = np.linspace(0, 2 * np.pi, 120)
        pts = center[:2, None] + U @ (lengths[:, None] * np.stack([np.cos(t), np.sin(t)]))
        ax.plot(pts[0], pts[1], color=color, alpha=alpha, label=label)
        for i in range(2):
            tip = lengths[i] * U[:, i]
            ax.plot(*np.stack([center[:2] - tip, center[:2] + tip]).T, color=color, lw=0.8, alpha=alpha)
        return ax
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 24), np.linspace(0, np.pi, 12))
    sphere = np.stack([np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v)])
    pts = center[:, None, None] + np.einsum("ij,jkl->ikl", U * lengths, sphere)
    ax.plot_wireframe(*pts, color=color, alpha=0.35 * alpha, lw=0.5, label=label)
    return ax


def velocity_ellipse(robot, q, ax=None, task=None, scale=0.3, color="tab:purple", label=None, force=False):
    """The manipulability (velocity) ellipse of the end-effector, axes σ_i u_i of J_P (Sec. 3.9), drawn at p_e.

    With ``force=True`` the force ellipse instead: the same axes, lengths 1/σ_i (a direction with σ = 0 is
    drawn to the edge of the figure). ``task`` picks the rows (default: planar_position for a planar arm,
    position otherwise); ``scale`` converts m/s per rad/s (or N per N m) into metres on the drawing.
    """
    from . import statics  # the one force ellipsoid

    task = task or ("planar_position" if robot.planar else "position")
    J = differential.task_jacobian(robot.jacobian(q), task)
    if force:
        U, lengths = statics.force_ellipsoid(J)
        lengths = np.where(np.isinf(lengths), 10 * _reach(robot) / scale, lengths)  # ∞: off the figure
    else:
        U, lengths = differential.velocity_ellipsoid(J)
    return ellipse(robot.fkine(q)[:3, 3], U, scale * lengths, ax=ax, color=color, label=label)


def _time_axes(ax, ylabel, title=None):
    ax.set_xlabel("t [s]")
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    if title:
        ax.set_title(title, fontsize=10)


def clik_report(res, arm=None, title=None, log_errors=True):
    """The textbook's CLIK figure (Sec. 3.7.7): joint positions, joint velocities, ‖e_P‖ and |e_O| (or w) over t.

    With ``arm`` the joint limits of its robot file are drawn dashed on the joint positions.
    Returns the figure (2 × 2 panels).
    """
    fig, axs = plt.subplots(2, 2, figsize=(10, 7))
    for i in range(res.q.shape[1]):
        line, = axs[0, 0].plot(res.t, res.q[:, i], label=f"q{i + 1}")
        axs[0, 1].plot(res.t, res.qdot[:, i], color=line.get_color(), label=f"q̇{i + 1}")
        if arm is not None and not np.isnan(arm.qlim[i, 0]):
            for limit in arm.qlim[i]:
                axs[0, 0].axhline(limit, ls="--", lw=0.8, color=line.get_color())
    prismatic = arm is not None and not all(link.revolute for link in arm.links)
    _time_axes(axs[0, 0], "[rad], [m]" if prismatic else "[rad]", "joint positions")
    _time_axes(axs[0, 1], "[rad/s], [m/s]" if prismatic else "[rad/s]", "joint velocities")
    axs[0, 0].legend(fontsize=8)
    axs[0, 1].legend(fontsize=8)
    plot_err = axs[1, 0].semilogy if log_errors else axs[1, 0].plot
    plot_err(res.t, np.maximum(res.position_error, 1e-16))
    _time_axes(axs[1, 0], "[m]", "norm of the position error ‖e_P‖")
    if res.w is not None:
        axs[1, 1].plot(res.t, res.w)
        _time_axes(axs[1, 1], "w(q)", "secondary objective")
    else:
        plot_o = axs[1, 1].semilogy if log_errors else axs[1, 1].plot
        plot_o(res.t, np.maximum(res.orientation_error_norm, 1e-16))
        _time_axes(axs[1, 1], "[rad]", "orientation error |e_O|")
    fig.suptitle(title or f"{res.scheme} ({res.task})")
    fig.tight_layout()
    return fig


def clik_compare(results, labels, quantity="position_error", ax=None, log=True):
    """One quantity of several CLIK runs on one axes (e.g. the open-loop drift against the closed loop)."""
    ax = ax or plt.figure(figsize=(6, 3.5)).add_subplot()
    for res, label in zip(results, labels, strict=True):
        y = getattr(res, quantity)
        (ax.semilogy if log else ax.plot)(res.t, np.maximum(y, 1e-16) if log else y, label=label)
    _time_axes(ax, quantity.replace("_", " "))
    ax.legend(fontsize=8)
    return ax


def animate(robot, q, t=None, frames=40, path=None, obstacle=None, interval=None, figsize=(4.5, 4.5)):
    """An animation of ``robot`` along the joint trajectory ``q`` (N, n): use ``HTML(anim.to_jshtml())``.

    ``path`` (M, 2 or 3) is drawn as the desired path; ``obstacle`` = (center, radius) as a circle or sphere.
    The figure is closed so that only the animation is shown; ``frames`` samples are taken along q.
    """
    from matplotlib import animation

    q = robot.check_q(q)
    idx = np.linspace(0, len(q) - 1, min(frames, len(q))).round().astype(int)
    dim = 2 if robot.planar else 3
    ax = axes(dim, figsize=figsize)
    fig = ax.figure
    if path is not None:
        ax.plot(*np.asarray(path)[:, :dim].T, "--", color="tab:blue", lw=1)
    if obstacle is not None:
        c, r = obstacle
        if dim == 2:
            ax.add_patch(plt.Circle(c[:2], r, color="tab:red", alpha=0.4))
        else:
            ax.scatter(*c, s=80, color="tab:red")
    pts = robot.skeleton(q[idx])
    line = ax.plot([], [], "-o", color=LINK_COLOR, lw=4, ms=6, mfc="white")[0] if dim == 2 else None
    if dim == 2:
        reach = _reach(robot)
        ax.set_xlim(-1.1 * reach, 1.1 * reach)
        ax.set_ylim(-1.1 * reach, 1.1 * reach)
    else:
        line = ax.plot([], [], [], "-o", color=LINK_COLOR, lw=4, ms=6, mfc="white")[0]
        _set_cube(ax, robot.base[:3, 3] + [0, 0, 0.25 * _reach(robot)], 0.75 * _reach(robot))
    label = ax.set_title("")

    def draw(k):
        line.set_data(pts[k, :, 0], pts[k, :, 1])
        if dim == 3:
            line.set_3d_properties(pts[k, :, 2])
        if t is not None:
            label.set_text(f"t = {t[idx[k]]:.2f} s")
        return (line,)

    step = interval or (1000 * (t[-1] - t[0]) / len(idx) if t is not None else 100)
    anim = animation.FuncAnimation(fig, draw, frames=len(idx), interval=step, blit=False)
    plt.close(fig)
    return anim
