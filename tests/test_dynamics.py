"""dynamics: B, C, g from the Lagrange formulation against the book, Newton–Euler, energy, the regressor."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robmod import dynamics, robots

NAMES = ["pendulum", "two_link_planar", "three_link_planar"]
MODELS = {name: dynamics.lagrange(robots.load(name)) for name in NAMES}


def states(n, seed):
    rng = np.random.default_rng(seed)
    return rng.uniform(-np.pi, np.pi, (20, n)), rng.normal(size=(20, n)), rng.normal(size=(20, n))


@pytest.mark.parametrize("name", NAMES)
def test_B_is_symmetric_positive_definite(name):
    model = MODELS[name]
    B = model.B(states(model.n, 1)[0])
    assert np.allclose(B, np.swapaxes(B, -1, -2))
    assert np.all(np.linalg.eigvalsh(B) > 0)


@pytest.mark.parametrize("name", NAMES)
def test_Bdot_minus_2C_is_skew_symmetric(name):
    model, h = MODELS[name], 1e-6
    q, qd, _ = states(model.n, 2)
    Bdot = (model.B(q + h * qd) - model.B(q - h * qd)) / (2 * h)
    N = Bdot - 2 * model.C(q, qd)
    assert np.allclose(N, -np.swapaxes(N, -1, -2), atol=1e-6)


@pytest.mark.parametrize("name", NAMES)
def test_lagrange_equals_newton_euler(name):
    model = MODELS[name]
    q, qd, qdd = states(model.n, 3)
    assert np.allclose(model.inverse(q, qd, qdd), dynamics.newton_euler(model.arm, q, qd, qdd), atol=1e-9)


def test_lagrange_equals_newton_euler_with_a_contact_wrench():
    model = MODELS["three_link_planar"]
    he = np.array([1.0, -2.0, 0.0, 0.0, 0.0, 0.5])
    q, qd, qdd = (x[0] for x in states(3, 4))
    assert np.allclose(model.inverse(q, qd, qdd, he), dynamics.newton_euler(model.arm, q, qd, qdd, he=he))


@pytest.mark.parametrize("name", NAMES)
def test_regressor_times_parameters_is_tau(name):
    model = MODELS[name]
    q, qd, qdd = states(model.n, 5)
    Y = model.regressor(q, qd, qdd)
    assert Y.shape == (20, model.n, 11 * model.n)
    assert np.allclose(Y @ model.pi.ravel() + model.friction(qd), model.inverse(q, qd, qdd))


pairs = st.tuples(st.floats(-3, 3), st.floats(-3, 3)).map(np.array)


@given(pairs, pairs)
@settings(max_examples=30)
def test_the_book_closed_forms_of_the_two_link_arm(q, qd):
    """Siciliano Sec. 7.3.2 with the motors at the joints."""
    model = MODELS["two_link_planar"]
    a1, l1, l2, ml, Il, kr, mm, Im, g = 1.0, 0.5, 0.5, 50.0, 10.0, 100.0, 5.0, 0.01, 9.81
    c2, s2 = np.cos(q[1]), np.sin(q[1])
    b11 = Il + ml * l1**2 + kr**2 * Im + Il + ml * (a1**2 + l2**2 + 2 * a1 * l2 * c2) + Im + mm * a1**2
    b12 = Il + ml * (l2**2 + a1 * l2 * c2) + kr * Im
    b22 = Il + ml * l2**2 + kr**2 * Im
    h = -ml * a1 * l2 * s2
    C = [[h * qd[1], h * (qd[0] + qd[1])], [-h * qd[0], 0.0]]
    c1, c12 = np.cos(q[0]), np.cos(q.sum())
    gq = [(ml * l1 + mm * a1 + ml * a1) * g * c1 + ml * l2 * g * c12, ml * l2 * g * c12]
    assert np.allclose(model.B(q), [[b11, b12], [b12, b22]])
    assert np.allclose(model.C(q, qd), C)
    assert np.allclose(model.g(q), gq)


def test_the_pendulum_equation_of_motion():
    """(I + I_m k_r²) ϑ̈ + (F + F_m k_r²) ϑ̇ + m g ℓ sin ϑ = τ, with I = I_C + m ℓ² about the pivot."""
    model = MODELS["pendulum"]
    m, ell, Ic, Im, kr, F, Fm, g = 2.0, 0.5, 0.05, 1e-4, 50.0, 0.05, 1e-5, 9.81
    th, thd, thdd = 0.7, -0.4, 1.3
    expected = (Ic + m * ell**2 + Im * kr**2) * thdd + (F + Fm * kr**2) * thd + m * g * ell * np.sin(th)
    assert np.isclose(model.inverse([th], [thd], [thdd])[0], expected)


@pytest.mark.parametrize("name", ["two_link_planar", "three_link_planar"])
def test_energy_is_conserved_in_free_motion(name):
    model = MODELS[name]
    q0 = np.linspace(0.3, -0.4, model.n)
    rk4 = dynamics.integrate(model, q0, np.zeros(model.n), T=1.0, dt=1e-3, method="rk4")
    euler = dynamics.integrate(model, q0, np.zeros(model.n), T=1.0, dt=1e-3, method="euler")
    scale = np.ptp(rk4.kinetic)
    assert np.ptp(rk4.energy) < 1e-6 * scale
    assert np.ptp(euler.energy) > 100 * np.ptp(rk4.energy)  # Euler drifts, at first order in Δt
    half = dynamics.integrate(model, q0, np.zeros(model.n), T=1.0, dt=5e-4, method="euler")
    assert 1.6 < np.ptp(euler.energy) / np.ptp(half.energy) < 2.5


def test_friction_dissipates_energy():
    model = MODELS["pendulum"]
    sim = dynamics.integrate(model, [1.0], [0.0], T=3.0, dt=1e-3)
    assert np.all(np.diff(sim.energy) <= 1e-9) and sim.energy[-1] < sim.energy[0]


def test_forward_inverts_inverse():
    model = MODELS["three_link_planar"]
    q, qd, qdd = states(3, 6)
    assert np.allclose(model.forward(q, qd, model.inverse(q, qd, qdd)), qdd)


def test_with_parameters_changes_the_model_without_a_new_derivation():
    model = MODELS["two_link_planar"]
    heavier = model.with_parameters(ml2=60.0)
    assert heavier.sym is model.sym
    assert heavier.B([0.0, 0.0])[1, 1] == pytest.approx(10 + 60 * 0.25 + 100)
    assert model.B([0.0, 0.0])[1, 1] == pytest.approx(122.5)
    assert model.with_parameters(kr2=50.0).B([0, 0])[1, 1] == pytest.approx(10 + 12.5 + 2500 * 0.01)


def write(tmp_path, dyn):
    text = ('title = "t"\nsource = "s"\n[parameters]\na1 = 1.0\n[[links]]\njoint = "R"\na = "a1"\nalpha = 0\nd = 0\n'
            + dyn)
    path = tmp_path / "arm.toml"
    path.write_text(text)
    return robots.load(str(path))


@pytest.mark.parametrize("dyn, message", [
    ("", r"arm.toml: no \[dynamics\] section"),
    ("[dynamics]\n[[dynamics.links]]\nmass = 1\ncom = [0, 0, 0]\ninertia = [[1, 2, 0], [0, 1, 0], [0, 0, 1]]\n",
     "inertia tensor must be symmetric"),
    ("[dynamics]\n[[dynamics.links]]\nmass = 1\ncom = [0, 0, 0]\ninertia = [[1, 0, 0], [0, -1, 0], [0, 0, 1]]\n",
     "positive semi-definite"),
    ("[dynamics]\n[[dynamics.links]]\nmass = -1\ncom = [0, 0, 0]\ninertia = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]\n",
     "mass must not be negative"),
    ("[dynamics]\n[[dynamics.links]]\ncom = [0, 0, 0]\ninertia = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]\n",
     "dynamics link 1: missing field 'mass'"),
    ("[dynamics]\n", r"one \[\[dynamics.links\]\] per joint \(1\); got 0"),
])
def test_bad_dynamic_data_is_refused(tmp_path, dyn, message):
    with pytest.raises(ValueError, match=message):
        dynamics.lagrange(write(tmp_path, dyn))


def test_derivation_in_the_books_symbols_is_the_closed_form():
    import sympy as sp

    from robmod import symbolic

    model = MODELS["two_link_planar"]
    S = symbolic.parameter_symbols(model.arm)
    a1, l1, l2, ml1, ml2, Il1, Il2, mm2, Im1, Im2, kr1, kr2, g = (S[k] for k in (
        "a1", "l1", "l2", "ml1", "ml2", "Il1", "Il2", "mm2", "Im1", "Im2", "kr1", "kr2", "g"))
    c1, c2, c12 = sp.symbols("c_1 c_2 c_12", real=True)
    b11 = Il1 + ml1 * l1**2 + kr1**2 * Im1 + Il2 + ml2 * (a1**2 + l2**2 + 2 * a1 * l2 * c2) + Im2 + mm2 * a1**2
    b12 = Il2 + ml2 * (l2**2 + a1 * l2 * c2) + kr2 * Im2
    b22 = Il2 + ml2 * l2**2 + kr2**2 * Im2
    assert symbolic.equal(model.in_physical_symbols(model.sym["B"]), sp.Matrix([[b11, b12], [b12, b22]]))
    g_book = sp.Matrix([(ml1 * l1 + mm2 * a1 + ml2 * a1) * g * c1 + ml2 * l2 * g * c12, ml2 * l2 * g * c12])
    assert symbolic.equal(model.in_physical_symbols(model.sym["g"]), g_book)


def test_gravity_is_a_parameter_too():
    model = MODELS["pendulum"]
    assert np.isclose(model.with_parameters(g=1.62).g([0.5])[0], 2.0 * 1.62 * 0.5 * np.sin(0.5))


def test_a_six_joint_arm_is_refused_with_the_way_out():
    with pytest.raises(ValueError, match="puma560 has 6 joints.*use dynamics.newton_euler"):
        dynamics.lagrange(robots.load("puma560"))
    tau = dynamics.newton_euler(robots.load("puma560"), np.zeros(6), np.zeros(6), np.zeros(6))
    assert tau.shape == (6,) and tau[0] == pytest.approx(0.0, abs=1e-12)  # gravity does no work about the vertical
