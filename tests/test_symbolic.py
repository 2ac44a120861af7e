"""symbolic: the DH tables in sympy agree with the numeric arms and print in the slides' shorthand."""

import numpy as np
import pytest
import sympy as sp

from robmod import robots, symbolic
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
