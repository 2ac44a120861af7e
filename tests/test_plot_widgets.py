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
    lim = widgets.joint_ranges(robots.load("stanford"))
    assert np.allclose(lim[2], [0.3, 1.3]) and np.allclose(lim[0], [-np.pi, np.pi])


def test_rotation_explorer_shows_every_representation():
    box = widgets.rotation_explorer(angles=(0.1, 0.2, 0.3))
    controls, numbers = box.children[0].children[0].children, box.children[0].children[1]
    for title in ("R", "ZYZ", "RPY", "angle/axis", "quaternion"):
        assert title in numbers.value
    assert "0.1000" in numbers.value and "0.2000" in numbers.value
    controls[0].value = "RPY"
    controls[2].value = np.pi / 2  # RPY singularity: still shows an answer, no warning escapes
    assert "1.5708" in numbers.value


def test_frame_labels_follow_the_joint_numbering():
    ax = plot.arm(robots.load("spherical_wrist"), [0.1, 0.2, 0.3])
    assert [t.get_text() for t in ax.texts] == ["3", "4", "5", "6"]


def test_solutions_overlay_one_line_per_solution():
    from robmod import ik

    sols = ik.anthropomorphic(robots.load("anthropomorphic"), [0.5, 0.3, 0.4])
    ax = plot.solutions(robots.load("anthropomorphic"), sols, z_axes=(2,))
    assert [t.get_text() for t in ax.get_legend().get_texts()] == list(sols.labels)
    widths = [line.get_linewidth() for line in ax.get_lines() if not line.get_label().startswith("_")]
    assert widths == sorted(widths, reverse=True)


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
