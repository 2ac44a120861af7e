"""symbolic: the DH tables in sympy agree with the numeric arms and print in the slides' shorthand."""

import numpy as np
import pytest
import sympy as sp

from pathlib import Path

from robmod import ik, robots, symbolic
from robmod import orientation as ori
from robmod.arm import dh_matrix
from robmod.arm import Link, SerialArm


@pytest.mark.parametrize("name", robots.names())
def test_symbolic_T_equals_numeric_T_at_random_q(name):
    arm = robots.load(name)
    T = symbolic.fkine(arm)
    frames = symbolic.frames(arm)
    for q in arm.random_q(5, seed=7):
        assert np.allclose(symbolic.numeric(T, arm, q), arm.fkine(q), atol=1e-12)
        assert np.allclose(symbolic.numeric(frames[-2], arm, q), arm.fkine_all(q)[-2], atol=1e-12)


def test_symbolic_follows_parameter_overrides_numerically():
    arm = robots.load("three_link_planar", a3=0.3)
    q = np.array([0.3, -0.2, 0.9])
    assert np.allclose(symbolic.numeric(symbolic.fkine(arm), arm, q), arm.fkine(q))


def test_hand_built_arm_without_a_file():
    arm = SerialArm([Link(a=1.0, alpha=np.pi / 2), Link(d=0.5, joint="P")])
    T = symbolic.fkine(arm)
    assert symbolic.joint_symbols(arm)[1].name == "d_2"
    q = np.array([0.4, 0.2])
    assert np.allclose(symbolic.numeric(T, arm, q), arm.fkine(q))


def test_general_dh_matrix_is_rotz_transz_transx_rotx():
    a, al, d, th = sp.symbols("a alpha d theta", real=True)
    rotz = sp.Matrix([[sp.cos(th), -sp.sin(th), 0, 0], [sp.sin(th), sp.cos(th), 0, 0], [0, 0, 1, d], [0, 0, 0, 1]])
    rotx = sp.Matrix([[1, 0, 0, a], [0, sp.cos(al), -sp.sin(al), 0], [0, sp.sin(al), sp.cos(al), 0], [0, 0, 0, 1]])
    assert sp.simplify(symbolic.dh_matrix(a, al, d, th) - rotz * rotx) == sp.zeros(4)
    A = np.array(dh_matrix(0.3, 0.2, np.cos(0.5), np.sin(0.5), np.cos(0.7), np.sin(0.7)), dtype=float)  # numbers too
    assert np.allclose(A, np.array(symbolic.dh_matrix(0.3, 0.7, 0.2, 0.5).evalf(), dtype=float))


def test_three_link_planar_in_the_slides_shorthand():
    T = symbolic.fkine(robots.load("three_link_planar"))
    assert str(symbolic.compact(T[0, 3])) == "a_1*c_1 + a_2*c_12 + a_3*c_123"
    assert str(symbolic.compact(T[1, 0])) == "s_123"
    assert symbolic.latex(T[0, 0]) == "c_{123}"


def test_equal_accepts_the_shorthand_and_catches_a_sign():
    T = symbolic.fkine(robots.load("anthropomorphic"))
    c1, s1, c2, s2, c23, s23, a2, a3 = sp.symbols("c_1 s_1 c_2 s_2 c_23 s_23 a_2 a_3", real=True)
    slide = sp.Matrix([[c1 * c23, -c1 * s23, s1, c1 * (a2 * c2 + a3 * c23)],
                       [s1 * c23, -s1 * s23, -c1, s1 * (a2 * c2 + a3 * c23)],
                       [s23, c23, 0, a2 * s2 + a3 * s23], [0, 0, 0, 1]])
    assert symbolic.equal(T, slide)
    wrong = slide.copy()
    wrong[1, 2] = c1
    assert not symbolic.equal(T, wrong)
    assert symbolic.from_compact(c23) == sp.cos(sp.Symbol("theta_2", real=True) + sp.Symbol("theta_3", real=True))


def test_equal_needs_the_pythagorean_identity():
    t = sp.Symbol("theta_1", real=True)
    assert symbolic.equal(sp.Matrix([[sp.cos(t) ** 2]]), sp.Matrix([[1 - sp.sin(t) ** 2]]))


def test_joint_variable_named_like_a_parameter_is_an_error(tmp_path):
    path = tmp_path / "clash.toml"
    path.write_text('title = "x"\nsource = "y"\n[parameters]\nd1 = 0.1\n'
                    '[[links]]\njoint = "P"\na = 0\nalpha = 0\nd = "d1"\n')
    with pytest.raises(ValueError, match=r"joint variable\(s\) \['d_1'\] have the names of parameters"):
        symbolic.fkine(robots.load(str(path)))


def test_latex_prints_vartheta_and_base_tool_are_public():
    arm = robots.load("two_link_planar")
    T = symbolic.fkine(arm, tool=False)
    t1 = symbolic.joint_symbols(arm)[0]
    assert symbolic.latex(sp.Matrix([[t1]])) == r"\left[\begin{matrix}\vartheta_{1}\end{matrix}\right]"
    assert symbolic.equal(T * symbolic.tool(arm), symbolic.fkine(arm))
    assert symbolic.base(arm) == sp.eye(4)
    assert symbolic.tool(arm)[:3, :3] == sp.Matrix([[0, 0, 1], [0, -1, 0], [1, 0, 0]])


def test_sympy_elementary_rotations_and_skew_match_the_numeric_ones():
    from robmod import orientation as ori

    for sym, num in ((symbolic.rotx, ori.rotx), (symbolic.roty, ori.roty), (symbolic.rotz, ori.rotz)):
        assert np.allclose(np.array(sym(0.7), dtype=float), num(0.7))
    w = sp.Matrix(sp.symbols("w_x w_y w_z"))
    p = sp.Matrix(sp.symbols("p_x p_y p_z"))
    assert sp.expand(symbolic.skew(w) * p - w.cross(p)) == sp.zeros(3, 1)


def test_show_displays_the_slides_shorthand(monkeypatch):
    import IPython.display

    shown = []
    monkeypatch.setattr(IPython.display, "display", shown.append)
    t1 = symbolic.joint_symbols(robots.load("two_link_planar"))[0]
    symbolic.show("x", sp.cos(t1) * sp.Symbol("k"), names={sp.Symbol("k"): sp.Symbol("m")})
    assert shown[0].data == "x = c_{1} m"


@pytest.mark.parametrize("name", robots.names())
def test_compiled_kinematics_agree_with_the_arm_on_every_robot_and_after_every_edit(name):
    """Issue 12: the generated code comes from the arm object itself (links, base, tool), never from the file."""
    arm = robots.load(name)
    T = np.eye(4)
    T[:3, :3] = ori.rotx(0.7) @ ori.rotz(-0.4)
    T[:3, 3] = [0.1, -0.2, 0.3]
    edits = [arm, arm.with_tool(T), arm.with_base(T), arm.with_tool(T).with_base(T)]
    if arm.parameters:
        key, value = next(iter(arm.parameters.items()))
        edits.append(arm.with_parameters(**{key: value * 1.3 + 0.1}))
    for edited in edits:
        f = edited.compiled()
        for q in edited.random_q(25, seed=3):
            Te, J = f(q)
            assert np.abs(Te - edited.fkine(q)[:3]).max() < 1e-12
            assert np.abs(J - edited.jacobian(q)).max() < 1e-12


def test_a_tool_edited_on_a_loaded_arm_is_not_ignored():
    """Issue 12: the symbolic side preferred the file's [tool] table; the pose was off by 1.43."""
    arm = robots.load("anthropomorphic_spherical_wrist")
    T = np.eye(4)
    T[:3, 3] = [0.0, 0.0, 1.0]
    tooled = arm.with_tool(T)
    q = np.array([0.3, -0.5, 0.4, 0.2, 0.6, 0.1])
    assert np.allclose(symbolic.numeric(symbolic.fkine(tooled), tooled, q), tooled.fkine(q))
    assert np.allclose(tooled.compiled()(q)[0], tooled.fkine(q)[:3])


def test_after_an_edit_of_the_base_the_fast_clik_uses_the_new_arm():
    """Issue 12: the cached code outlived an edit of the base; joint trajectories differed by up to 0.178 rad."""
    from robmod import clik, trajectory as traj

    arm = robots.load("two_link_planar")
    ref = traj.segment([1.2, 0.3], [0.9, 0.5], traj.sinusoidal(1.0, 1.0))
    clik.simulate(arm, ref, ik.two_link_planar(arm, [1.2, 0.3]).q[0], task="planar_position", K=50, T=1.0)
    T = np.eye(4)
    T[:2, 3] = [0.1, -0.1]
    moved = arm.with_base(T)
    q0 = ik.two_link_planar(moved, [1.2, 0.3]).q[0]
    fast = clik.simulate(moved, ref, q0, task="planar_position", K=50, T=1.0)
    slow = clik.simulate(moved, ref, q0, task="planar_position", K=50, T=1.0, fast=False)
    assert np.abs(fast.q - slow.q).max() < 1e-10


def test_parameters_that_collide_as_symbols_or_shadow_pi_are_refused(tmp_path):
    """Issue 12: a1 and a_1 both became the symbol a_1 (the fast CLIK ended at the wrong point); `pi` replaced π."""
    text = (Path(robots.path_of("two_link_planar"))).read_text(encoding="utf-8")
    clash = tmp_path / "clash.toml"
    clash.write_text(text.replace("[parameters]", "[parameters]\na_1 = 0.3"), encoding="utf-8")
    with pytest.raises(ValueError, match="'a_1' and 'a1' would be the same symbol a_1"):
        robots.load(str(clash))
    shadow = tmp_path / "shadow.toml"
    shadow.write_text(text.replace("[parameters]", "[parameters]\npi = 3.0"), encoding="utf-8")
    with pytest.raises(ValueError, match="parameter 'pi' has a reserved name"):
        robots.load(str(shadow))
