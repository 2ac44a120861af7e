"""objectives: secondary objectives and their gradients (checked against central differences)."""

import numpy as np
import pytest

from robmod import objectives as ob
from robmod import robots

THREE = robots.load("three_link_planar")
CASE1 = robots.load("three_link_planar", a1=0.5, a2=0.3, a3=0.3)


@pytest.mark.parametrize("objective, arm", [
    (ob.sines_squared(THREE), THREE),
    (ob.joint_limits(THREE), THREE),
    (ob.manipulability(THREE, "planar_position"), THREE),
    (ob.obstacle(CASE1, [0.3, 0.0], 0.05), CASE1),
    (ob.obstacle(robots.load("anthropomorphic"), [0.3, 0.1, 0.2]), robots.load("anthropomorphic")),
    (ob.obstacle(robots.load("stanford"), [0.2, 0.2, 0.4]), robots.load("stanford")),
])
def test_gradient_matches_central_differences(objective, arm):
    q = arm.random_q(30, seed=4)
    assert np.allclose(objective.gradient(q), ob.numeric_gradient(objective, q), atol=1e-6)
    assert objective.value(q).shape == (30,) and objective.gradient(q).shape == (30, arm.n)


def test_slide_manipulability_and_joint_limit_values():
    assert np.isclose(ob.sines_squared(THREE).value([0.1, np.pi / 2, np.pi / 2]), 1.0)
    w = ob.joint_limits(THREE)
    assert w.value([0.0, 0.0, -np.pi]) == 0.0
    lim = THREE.qlim
    assert np.isclose(w.value(lim[:, 1]), -3 * 0.25 / 6)  # every joint at a limit: −1/6 Σ (1/2)²


def test_obstacle_distance_is_to_the_nearest_link():
    w = ob.obstacle(CASE1, [0.3, 0.0])
    assert np.isclose(w.value([0.0, 0.0, 0.0]), 0.0)  # the stretched arm passes through (0.3, 0)
    assert np.isclose(w.value([np.pi / 2, 0.0, 0.0]), 0.3)  # pointing up: the base is nearest
    assert np.isclose(ob.obstacle(CASE1, [0.3, 0.0], radius=0.1).value([np.pi / 2, 0, 0]), 0.2)


def test_bad_arguments():
    with pytest.raises(ValueError, match="needs qlim for every joint"):
        ob.joint_limits(robots.load("two_link_planar"))
    with pytest.raises(ValueError, match="center must be a point"):
        ob.obstacle(THREE, 0.3)
    with pytest.raises(ValueError, match="joints must be numbered 1…3"):
        ob.sines_squared(THREE, joints=(3, 4))


def test_the_tool_counts_as_part_of_the_last_link():
    from robmod import transforms
    from robmod.arm import SerialArm

    base = robots.load("two_link_planar")
    arm = SerialArm(base.links, tool=transforms.homogeneous(p=[0.5, 0.0, 0.0]))
    w = ob.obstacle(arm, [2.4, 0.0])
    assert np.isclose(w.value([0.0, 0.0]), 0.0)  # the tool spans 2.0 … 2.5 on the x axis
    q = arm.random_q(20, seed=5)
    assert np.allclose(w.gradient(q), ob.numeric_gradient(w, q), atol=1e-6)
