"""Cross-validation against Pinocchio, built from the same robot files: FK, J, inverse dynamics, B and g.

Differences must be at round-off level at a few hundred random states. Without Pinocchio (PyPI ``pin``, see
requirements-crosscheck.txt) these tests are skipped, and pytest prints why.
"""

import numpy as np
import pytest

from robmod import dynamics, peers, robots

pin = pytest.importorskip("pinocchio", reason="Pinocchio (pip install -r requirements-crosscheck.txt) is not installed")

SAMPLES = 200


def without_rotors(name):
    """The robot file with every rotor inertia I_m set to 0 (Pinocchio has no rotor–link coupling)."""
    params = robots.read(name)["parameters"]
    return robots.load(name, **{k: 0.0 for k in params if k.startswith("Im")})


@pytest.mark.parametrize("name", robots.names())
def test_forward_kinematics_and_jacobian_agree(name):
    arm = robots.load(name)
    model = peers.pinocchio_model(arm, with_dynamics=False)
    data, tool = model.createData(), model.getFrameId("tool")
    worst_T = worst_J = 0.0
    for q in arm.random_q(SAMPLES, seed=21):
        pin.framesForwardKinematics(model, data, q)
        worst_T = max(worst_T, np.abs(data.oMf[tool].homogeneous - arm.fkine(q)).max())
        J = pin.computeFrameJacobian(model, data, q, tool, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED).reshape(6, arm.n)
        worst_J = max(worst_J, np.abs(J - arm.jacobian(q)).max())
    assert worst_T < 1e-12 and worst_J < 1e-12, (worst_T, worst_J)


WITH_DYNAMICS = [n for n in robots.names() if "dynamics" in robots.read(n)]
SYMBOLIC = [n for n in WITH_DYNAMICS if len(robots.read(n)["links"]) <= dynamics.MAX_SYMBOLIC_JOINTS]


@pytest.mark.parametrize("name", WITH_DYNAMICS)
def test_newton_euler_agrees(name):
    """robmod's numeric recursion against Pinocchio (τ, B column by column, g), including the PUMA 560."""
    arm = without_rotors(name)
    model = peers.pinocchio_model(arm)
    data, rng = model.createData(), np.random.default_rng(24)
    phys = dynamics.physical(arm)
    worst = np.zeros(3)
    for q in arm.random_q(SAMPLES // 4, seed=25):
        qd, qdd = rng.normal(size=arm.n), rng.normal(size=arm.n)
        tau = dynamics.newton_euler(arm, q, qd, qdd, phys) - phys.viscous * qd - phys.coulomb * np.sign(qd)
        zero = np.zeros(arm.n)
        g = dynamics.newton_euler(arm, q, zero, zero, phys)  # g(q): at rest
        B = np.column_stack([dynamics.newton_euler(arm, q, zero, e, phys) - g for e in np.eye(arm.n)])  # B e_i
        B_pin = pin.crba(model, data, q)
        worst = np.maximum(worst, [np.abs(pin.rnea(model, data, q, qd, qdd) - tau).max(),
                                   np.abs(np.triu(B_pin) + np.triu(B_pin, 1).T - B).max(),
                                   np.abs(pin.computeGeneralizedGravity(model, data, q) - g).max()])
    assert np.all(worst < 1e-10), worst


@pytest.mark.parametrize("name", SYMBOLIC)
def test_inverse_dynamics_inertia_and_gravity_agree(name):
    arm = without_rotors(name)
    model, lagrange = peers.pinocchio_model(arm), dynamics.lagrange(arm)
    data = model.createData()
    rng = np.random.default_rng(22)
    scale = np.abs(lagrange.B(np.zeros(arm.n))).max()
    worst = np.zeros(3)
    for q in arm.random_q(SAMPLES, seed=23):
        qd, qdd = rng.normal(size=arm.n), rng.normal(size=arm.n)
        tau = lagrange.inverse(q, qd, qdd) - lagrange.friction(qd)
        B = pin.crba(model, data, q)
        B = np.triu(B) + np.triu(B, 1).T  # Pinocchio fills the upper triangle
        worst = np.maximum(worst, [np.abs(pin.rnea(model, data, q, qd, qdd) - tau).max(),
                                   np.abs(B - lagrange.B(q)).max(),
                                   np.abs(pin.computeGeneralizedGravity(model, data, q) - lagrange.g(q)).max()])
    assert np.all(worst < 1e-10 * max(scale, 1.0)), worst
