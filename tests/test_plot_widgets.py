"""plot and widgets: every catalogue robot draws; sliders redraw the arm and update the numbers."""

import matplotlib.pyplot as plt
import numpy as np
import pytest

from robmod import orientation as ori
from robmod import plot, robots, widgets


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


@pytest.mark.parametrize("name", robots.names())
def test_every_robot_draws_in_the_right_dimension(name):
    arm = robots.load(name)
    ax = plot.arm(arm, arm.random_q(1)[0])
    assert (ax.name == "3d") != arm.planar
    line = ax.get_lines()[0]
    assert len(line.get_xdata()) == len(arm.skeleton(arm.random_q(1)[0]))


def test_the_drawn_polyline_is_the_arm():
    arm = robots.load("three_link_planar")
    q = np.array([0.3, 0.4, -0.2])
    ax = plot.arm(arm, q, frames=False)
    x, y = ax.get_lines()[0].get_data()
    assert np.allclose(np.c_[x, y], arm.points(q)[:, :2])  # no offsets d_i: the skeleton is the frame origins


def test_the_scara_column_stands_upright():
    arm = robots.load("scara")
    body = arm.skeleton([0.3, 0.4, 0.5, 0.0])
    assert np.allclose(body[1], [0.0, 0.0, 1.0])  # base → up the column by d1 = h, then along link 1


def test_workspace_and_rotation_and_frames():
    ax = plot.workspace(robots.load("two_link_planar"), samples=500)
    assert ax.collections[0].get_offsets().shape == (500, 2)
    ax = plot.rotation(ori.rotx(0.5))
    assert ax.name == "3d" and len(ax.get_lines()) == 6
    assert [t.get_text() for t in ax.texts][-3:] == ["x'", "y'", "z'"]
    with pytest.raises(ValueError, match="one configuration"):
        plot.arm(robots.load("two_link_planar"), np.zeros((3, 2)))


def test_arm_sliders_update_the_pose():
    arm = robots.load("anthropomorphic")
    box = widgets.arm_sliders(arm)
    sliders, numbers = box.children[0].children[0].children, box.children[0].children[1]
    assert [s.description for s in sliders] == ["ϑ1", "ϑ2", "ϑ3"]
    before = numbers.value
    sliders[1].value = 0.7
    assert numbers.value != before
    assert f"{arm.fkine([0.0, 0.7, 0.0])[0, 3]:.4f}" in numbers.value


def test_slider_ranges_follow_the_limits():
    box = widgets.arm_sliders(robots.load("stanford"))
    sliders = box.children[0].children[0].children
    assert np.isclose(sliders[2].min, 0.3) and np.isclose(sliders[2].max, 1.3)
    assert np.isclose(sliders[0].min, -np.pi) and np.isclose(sliders[0].max, np.pi)


def test_live_views_are_drawn_in_the_browser_from_the_arms_generated_kinematics():
    arm = robots.load("anthropomorphic")
    box = widgets.arm_sliders(arm, q0=[0.1, 0.7, -0.2])
    sliders, view = box.children[0].children[0].children, box.children[1]
    assert all(s.continuous_update for s in sliders)
    assert list(view.controls) == list(sliders)  # the view follows these sliders in the browser
    scene = view.scene
    assert scene["kinematics"] == arm.compiled().script and scene["dim"] == 3
    assert scene["arm"]["labels"] == ["0, 1", None, "2", "3"]  # frames 0 and 1 share an origin, as in plot.arm
    assert np.isclose(scene["half"], arm.reach()) and np.allclose(scene["view"], plot.VIEW)
    planar = widgets.arm_sliders(robots.load("three_link_planar")).children[1].scene
    assert planar["dim"] == 2 and "ellipses" not in planar
    explorer = widgets.jacobian_explorer(robots.load("two_link_planar"), force=True).children[1].scene
    assert [e["name"] for e in explorer["ellipses"]] == ["velocity", "force"] and explorer["ellipses"][1]["force"]
    rotation = widgets.rotation_explorer().children[1]
    assert rotation.scene["rotation"] and len(rotation.controls) == 4  # the representation and three angles


def test_a_sliders_first_value_is_on_its_grid_so_the_browser_keeps_it():
    box = widgets.arm_sliders(robots.load("two_link_planar"), q0=[0.3, 0.0])  # q2 = 0 on a joint from −π
    for s, v in zip(box.children[0].children[0].children, [0.3, 0.0], strict=True):
        k = (s.value - s.min) / s.step
        assert s.value == v and abs(k - round(k)) < 1e-9 and s.min == -np.pi and s.max == np.pi
        assert abs(s.step - 0.01) < 1e-4
    from robmod import clik, trajectory as traj
    arm = robots.load("two_link_planar")
    ref = traj.segment([1.2, 0.5], [0.8, 1.0], traj.sinusoidal(L=1.0, T=1.0))
    box = widgets.clik_gains(arm, lambda K: clik.simulate(arm, ref, [0.1, 1.4], "inverse", "planar_position", K=K,
                                                          T=0.2, dt=2e-3), {"K": (500.0, 10.0, 5000.0)})
    log = box.children[0].children[0].children[0]  # a log slider: 500 on its grid of log10
    k = (np.log10(log.value) - log.min) / log.step
    assert log.value == 500.0 and abs(k - round(k)) < 1e-9


def test_the_workspace_cloud_is_sampled_in_the_joint_ranges():
    arm = robots.load("anthropomorphic")
    cloud = np.array(widgets.arm_sliders(arm, workspace=200).children[1].scene["cloud"])
    assert cloud.shape == (200, 3)
    assert np.allclose(cloud, arm.fkine(arm.random_q(200, seed=0))[:, :3, 3], atol=1e-4)
    assert widgets.arm_sliders(arm).children[1].scene["cloud"] == []


def test_the_script_is_the_kinematics_tape_in_javascript():
    arm = robots.load("stanford")
    script = arm.compiled().script
    assert script.startswith("const [q0, q1, q2, q3, q4, q5] = values;")
    assert script.count("\nconst x") == len(arm.compiled().body)  # one line per assignment of the Python tape
    assert "Math.cos(q0)" in script and "return {T: [" in script and "math." not in script


def test_clik_gains_reruns_the_simulation_and_shows_what_went_wrong():
    from robmod import clik, trajectory as traj

    arm = robots.load("two_link_planar")
    ref = traj.segment([1.2, 0.5], [0.8, 1.0], traj.sinusoidal(L=1.0, T=1.0))
    runs = []

    def run(K=50.0):
        if K > 900:
            raise ValueError("too stiff for this test")
        runs.append(K)
        return clik.simulate(arm, ref, [0.1, 1.4], "inverse", "planar_position", K=K, T=1.0, dt=2e-3)

    box = widgets.clik_gains(arm, run, {"K": (50.0, 1.0, 1000.0)})
    slider, message = box.children[0].children[0].children[0], box.children[0].children[1]
    assert slider.continuous_update and runs == [50.0]
    slider.value = 200.0
    assert runs[-1] == 200.0 and "K = 200" in message.value and "max ‖e_P‖" in message.value
    figure = box.children[1].figure  # the report the browser draws: the run's lines, as plot.ClikReport lays out
    titles = [panel["title"] for panel in figure["panels"]]
    assert titles[1:3] == ["joint positions", "joint velocities"] and figure["width"] > figure["height"]
    q_lines = figure["panels"][1]["lines"]
    first = np.frombuffer(q_lines[0]["points"], dtype=np.float32).reshape(-1, 2)
    res = run(200.0)
    assert np.allclose(first[-1], [res.t[-1], res.q[-1, 0]], atol=1e-5)  # the last point of q_1 is the run's
    slider.value = 1000.0
    assert "too stiff" in message.value and runs[-1] == 200.0  # the last run stays


def test_rotation_explorer_shows_every_representation():
    box = widgets.rotation_explorer(angles=(0.1, 0.2, 0.3))
    controls, numbers = box.children[0].children[0].children, box.children[0].children[1]
    for title in ("R", "ZYZ", "RPY", "angle/axis", "quaternion"):
        assert title in numbers.value
    assert "0.1000" in numbers.value and "0.2000" in numbers.value
    controls[0].value = "RPY"
    controls[2].value = np.pi / 2  # RPY singularity: still shows an answer, no warning escapes
    assert "1.5708" in numbers.value


def test_frame_labels_follow_the_joint_numbering_and_share_an_origin():
    ax = plot.arm(robots.load("spherical_wrist"), [0.1, 0.2, 0.3])
    assert [t.get_text() for t in ax.texts] == ["3, 4, 5", "6"]  # frames 3, 4, 5 meet at the wrist point


def test_joint_axes_are_drawn_through_every_joint():
    arm = robots.load("anthropomorphic")
    drawing = plot.ArmDrawing(arm, plot.axes(3), [0.2, 0.5, -0.7], frames=False)
    x, y, z = drawing.axes.get_data_3d()
    assert len(x) == 3 * arm.n  # one segment (and a break) per joint
    T = arm.fkine_all([0.2, 0.5, -0.7])
    for i in range(arm.n):
        seg = np.c_[x, y, z][3 * i:3 * i + 2]
        direction = (seg[1] - seg[0]) / np.linalg.norm(seg[1] - seg[0])
        assert np.allclose(direction, T[i, :3, 2])  # along z_{i-1}, through o_{i-1}
        assert np.isclose(np.linalg.norm(np.cross(T[i, :3, 3] - seg[0], direction)), 0.0)


def test_update_moves_the_drawing_to_the_new_configuration():
    arm = robots.load("three_link_planar")
    drawing = plot.ArmDrawing(arm, plot.axes(2), [0.0, 0.0, 0.0])
    drawing.update([0.3, 0.4, -0.2])
    x, y = drawing.links.get_data()
    assert np.allclose(np.c_[x, y], arm.points([0.3, 0.4, -0.2])[:, :2])


def test_solutions_get_one_subplot_each_with_the_target():
    from robmod import ik

    arm = robots.load("anthropomorphic")
    sols = ik.anthropomorphic(arm, [0.5, 0.3, 0.4])
    fig = plot.solutions(arm, sols, z_axes=(2,))
    assert [ax.get_title() for ax in fig.axes] == list(sols.labels)
    assert len({(ax.get_xlim(), ax.get_ylim(), ax.get_zlim(), ax.elev, ax.azim) for ax in fig.axes}) == 1  # shared
    for ax in fig.axes:
        assert any(np.shape(line.get_data_3d()) == (3, 1) and np.allclose(np.ravel(line.get_data_3d()), [0.5, 0.3, 0.4])
                   for line in ax.get_lines())  # the target point


def test_the_dh_figure_names_the_four_parameters():
    from robmod.arm import Link, SerialArm

    ax = plot.dh(SerialArm([Link(a=0.5, alpha=np.pi / 3, d=0.3)]), [0.8], names=("i-1", "i"))
    texts = {t.get_text() for t in ax.texts}
    assert {"$a_{i}$", "$d_{i}$", "$\\vartheta_{i}$", "$\\alpha_{i}$", "$z_{i-1}$", "$x_{i}$"} <= texts


def test_clik_report_has_the_stick_diagram_and_data_limited_log_axes():
    from robmod import clik, trajectory as traj

    arm = robots.load("two_link_planar")
    ref = traj.segment([1.2, 0.5], [0.8, 1.0], traj.sinusoidal(L=1.0, T=1.0))
    res = clik.simulate(arm, ref, [0.1, 1.4], "inverse", "planar_position", K=50.0, T=1.0, dt=1e-2)
    report = plot.ClikReport(res, arm, title="t")
    assert len(report.fig.axes) == 5 and len(report.stick_lines) == 13
    lo, hi = report.e_ax.get_ylim()
    e = res.position_error[1:]
    assert lo <= e[e > 0].min() and lo > 1e-12 and hi >= e.max()  # the data's decades, not 1e-16
    assert "[m]" in report.e_ax.get_ylabel() and "[rad]" in report.q_ax.get_ylabel()
    faster = clik.simulate(arm, ref, [0.1, 1.4], "inverse", "planar_position", K=5.0, T=1.0, dt=1e-2)
    report.update(faster)
    assert np.allclose(report.e_line.get_ydata()[1:], faster.position_error[1:])


def test_animation_frames_include_the_events_and_stay_small():
    arm = robots.load("three_link_planar")
    t = np.linspace(0, 2, 2001)
    q = np.c_[np.sin(t), np.cos(t), t]
    assert 1234 in plot.frame_indices(t, q, frames=10, events=[1.234])
    anim = plot.animate(arm, q, t, frames=30, path=arm.fkine(q)[:, :2, 3], events={1.234: "here"})
    assert len(anim.to_jshtml()) < 250_000


def test_force_ellipse_and_the_explorer_with_both():
    arm = robots.load("two_link_planar")
    ax = plot.velocity_ellipse(arm, [0.3, 0.9], force=True)
    x, y = ax.get_lines()[0].get_data()
    assert np.all(np.isfinite(x)) and np.all(np.isfinite(y))
    ax = plot.velocity_ellipse(arm, [0.3, 0.0], force=True)  # singular: the infinite axis runs off the figure
    x, y = ax.get_lines()[0].get_data()
    assert np.all(np.isfinite(x)) and np.ptp(x) > 10
    box = widgets.jacobian_explorer(arm, q0=[0.3, 0.9], force=True)
    assert "σ(J)" in box.children[0].children[1].value


def test_target_sliders_send_every_posture_and_say_why_there_is_none():
    from robmod import ik

    arm = robots.load("anthropomorphic")
    box = widgets.target_sliders(arm, ik.anthropomorphic, [0.45, 0.3, 0.35])
    sliders, numbers, view = box.children[0].children[0].children, box.children[0].children[1], box.children[1]
    assert [s.description for s in sliders] == ["p_x", "p_y", "p_z"] and all(s.continuous_update for s in sliders)
    assert view.scene["postures"]["cols"] == view.scene["postures"]["rows"] == 2  # four panels, 2 × 2
    sliders[0].value = 0.2
    sols = ik.anthropomorphic(arm, [0.2, 0.3, 0.35])
    assert np.allclose(view.postures["q"], sols.q, rtol=0, atol=1e-12) and view.postures["labels"] == list(sols.labels)
    assert numbers.value.count("<tr>") == 5 and "shoulder left, elbow up" in numbers.value  # a row per posture
    for q in view.postures["q"]:
        assert np.allclose(arm.fkine(q)[:3, 3], [0.2, 0.3, 0.35], atol=1e-12)
    sliders[0].value, sliders[1].value = 0.0, 0.0  # on the z0 axis: the shoulder singularity's warning is printed
    assert "z0 axis" in numbers.value and len(view.postures["q"]) == 4
    sliders[0].value = 1.0  # out of reach: no posture, and the reason
    assert view.postures["q"] == [] and "out of reach" in numbers.value


def test_target_sliders_refuse_an_arm_without_a_square_position_jacobian_and_an_unreachable_start():
    from robmod import ik

    with pytest.raises(ValueError, match="three_link_planar has 3 joints"):
        widgets.target_sliders(robots.load("three_link_planar"), ik.two_link_planar, [1.0, 1.0])
    with pytest.raises(ValueError, match="p0 must be a target that two_link_planar reaches: .*out of reach"):
        widgets.target_sliders(robots.load("two_link_planar"), ik.two_link_planar, [3.0, 0.0])
