"""robmod against its peer (Pinocchio) on the same machine, side by side, with ratios; and the notebooks' wall time.

Prints a table; asserts nothing. Run: python benchmarks/run.py  (Pinocchio from requirements-crosscheck.txt; without it
its rows are skipped and said so; --quick skips the notebooks). The ratio is the peer's time over robmod's: above 1,
robmod is faster. The CLIK targets (issue 12): ≥ 8× the plain numpy DH loop and ≥ 2× the Pinocchio-driven loop.
"""

import glob
import subprocess
import sys
import time
import timeit

import numpy as np

from robmod import clik, dynamics, peers, robots
from robmod import orientation as ori
from robmod import trajectory as traj

PI = np.pi


def best(f, number, repeat=5):
    """Best time of one call of f (seconds)."""
    return min(timeit.repeat(f, number=number, repeat=repeat)) / number


def side_by_side(ours, peer, repeat=5):
    """Best CPU times of two functions measured in alternation: what other processes do to the machine hits
    both alike, and CPU time (time.process_time) does not count the time the process waited for a core."""
    a, b = [], []
    for _ in range(repeat):
        for f, out in ((ours, a), (peer, b)):
            t0 = time.process_time()
            f()
            out.append(time.process_time() - t0)
    return min(a), min(b)


def import_time(statement):
    code = f"import time; t = time.perf_counter(); {statement}; print(time.perf_counter() - t)"
    return min(float(subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout)
               for _ in range(5))


def comparison_reference():
    """The slides' three-link comparison: p_d(t), φ_d(t), 0 ≤ t ≤ 4 s."""
    x = lambda t: np.stack([0.25 * (1 - np.cos(PI * t)), 0.25 * (2 + np.sin(PI * t)), np.sin(PI * t / 24)], -1)  # noqa: E731
    xd = lambda t: np.stack([0.25 * PI * np.sin(PI * t), 0.25 * PI * np.cos(PI * t),  # noqa: E731
                             PI / 24 * np.cos(PI * t / 24)], -1)
    return traj.Reference(x=x, xdot=xd)


def three_link_loop(kinematics, ref, q0, K, T=4.0, dt=1e-3):
    """The slides' closed-loop inverse-Jacobian scheme in a plain Python loop, for any kinematics f(q) → (T_e, J)."""
    t = np.arange(int(round(T / dt)) + 1) * dt
    xd, xdot, _ = ref.sample(t)
    q = np.array(q0, dtype=float)
    for k in range(len(t)):
        Te, J = kinematics(q)
        x = np.array([Te[0, 3], Te[1, 3], np.arctan2(Te[1, 0], Te[0, 0])])
        e = xd[k] - x
        e[2] = (e[2] + PI) % (2 * PI) - PI
        q = q + np.linalg.solve(J[[0, 1, 5]], xdot[k] + K @ e) * dt
    return q


def quaternion_loop(kinematics, quaternion, p_d, Q_d, q0, K, T=4.0, dt=1e-3):
    """A 6-D set-point by the inverse Jacobian with the quaternion error (eq. 3.91), in a plain Python loop."""
    q, eta_d, eps_d = np.array(q0, dtype=float), Q_d[0], Q_d[1:]
    for _ in range(int(round(T / dt)) + 1):
        Te, J = kinematics(q)
        Q_e = quaternion(Te)
        if Q_e @ Q_d < 0:
            Q_e = -Q_e
        e_o = Q_e[0] * eps_d - eta_d * Q_e[1:] - np.cross(eps_d, Q_e[1:])
        q = q + np.linalg.solve(J, K @ np.r_[p_d - Te[:3, 3], e_o]) * dt
    return q


def numpy_kinematics(arm):
    """robmod's numpy DH chain: what a plain loop written in a notebook would call."""
    return lambda q: (arm.fkine(q), arm.jacobian(q))


def pinocchio_kinematics(pin, arm):
    """Pinocchio's frame placement and Jacobian (LOCAL_WORLD_ALIGNED: the base-frame geometric Jacobian)."""
    model = peers.pinocchio_model(arm, with_dynamics=False)
    data, tool = model.createData(), model.getFrameId("tool")

    def kinematics(q):
        J = pin.computeFrameJacobian(model, data, q, tool, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        return data.oMf[tool].homogeneous, J
    return kinematics


def pinocchio_quaternion(pin):
    """Pinocchio's (Eigen's) rotation → quaternion, scalar first."""
    def quaternion(Te):
        Q = pin.Quaternion(Te[:3, :3])
        return np.array([Q.w, Q.x, Q.y, Q.z])
    return quaternion


def clik_rows(pin):
    """The two runs the live gain sliders need fast, each against a plain numpy DH loop and a Pinocchio-driven loop."""
    arm = robots.load("three_link_planar")
    K = np.diag([500.0, 500.0, 100.0])
    ref, q0 = comparison_reference(), [PI, -PI / 2, -PI / 2]
    clik.simulate(arm, ref, q0, "inverse", "planar_pose", K, T=0.01)  # generate the code once
    def ours():
        return clik.simulate(arm, ref, q0, "inverse", "planar_pose", K)

    res = ours()
    final = res.q[-1] + res.qdot[-1] * 1e-3  # the plain loops below take one more Euler step after t = T
    others = {"plain numpy DH loop": numpy_kinematics(arm)}
    if pin is not None:
        others["Pinocchio-driven loop"] = pinocchio_kinematics(pin, arm)
    for name, kin in others.items():
        assert np.allclose(three_link_loop(kin, ref, q0, K), final, atol=1e-9), name  # the same algorithm
        yield (f"CLIK three-link comparison, 4000 steps / {name}",
               *side_by_side(ours, lambda kin=kin: three_link_loop(kin, ref, q0, K)))
    arm6 = robots.load("anthropomorphic_spherical_wrist")
    q6 = np.array([0.2, 0.5, -0.3, 0.4, 0.8, 0.1])
    p_d, phi_d = arm6.fkine(q6)[:3, 3], np.array([0.0, 0.8, 0.0])
    target, Q_d = np.r_[p_d, phi_d], ori.rot_to_quat(ori.euler_zyz_to_rot(phi_d))

    def run6():
        return clik.simulate(arm6, traj.constant(target), q6, "inverse", "pose", 10.0, orientation_error="quaternion")

    run6()
    res6 = run6()
    final6 = res6.q[-1] + res6.qdot[-1] * 1e-3
    others6 = {"plain numpy DH loop": (numpy_kinematics(arm6), lambda Te: ori.rot_to_quat(Te[:3, :3]))}
    if pin is not None:
        others6["Pinocchio-driven loop"] = (pinocchio_kinematics(pin, arm6), pinocchio_quaternion(pin))
    for name, (kin, quat) in others6.items():
        assert np.allclose(quaternion_loop(kin, quat, p_d, Q_d, q6, 10.0 * np.eye(6)), final6, atol=1e-9), name
        yield (f"CLIK 6-DOF quaternion set-point, 4000 steps / {name}",
               *side_by_side(run6, lambda kin=kin, quat=quat: quaternion_loop(kin, quat, p_d, Q_d, q6,
                                                                              10.0 * np.eye(6)), 3))


def rows(pin):
    yield from clik_rows(pin)
    if pin is None:
        return
    puma = robots.load("puma560")
    pm = peers.pinocchio_model(puma, with_dynamics=False)
    pd, tool = pm.createData(), pm.getFrameId("tool")
    Q = puma.random_q(10_000, seed=0)
    q = Q[0]

    def pin_fk(q):
        pin.framesForwardKinematics(pm, pd, q)
        return pd.oMf[tool].homogeneous

    fast = puma.compiled()
    yield "import (robmod + load puma560 | pinocchio)", import_time(
        "import robmod; from robmod import robots; robots.load('puma560')"), import_time("import pinocchio")
    yield "fkine PUMA 560, 1 configuration", best(lambda: puma.fkine(q), 2000), best(lambda: pin_fk(q), 2000)
    yield "  … robmod generated code (fkine + J)", best(lambda: fast(q), 5000), best(lambda: pin_fk(q), 2000)
    yield "jacobian PUMA 560, 1 configuration", best(lambda: puma.jacobian(q), 2000), best(
        lambda: pin.computeFrameJacobian(pm, pd, q, tool, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED), 2000)
    yield "fkine PUMA 560, 10,000 configurations", best(lambda: puma.fkine(Q), 3), best(
        lambda: [pin_fk(row) for row in Q], 1, 3)
    two = robots.load("two_link_planar", Im1=0.0, Im2=0.0)
    model, pmd = dynamics.lagrange(two), peers.pinocchio_model(two)
    dd = pmd.createData()
    S = two.random_q(10_000, seed=1)
    yield "inverse dynamics two-link, 1 state", best(lambda: model.inverse(S[0], S[0], S[0]), 500), best(
        lambda: pin.rnea(pmd, dd, S[0], S[0], S[0]), 2000)
    yield "inverse dynamics two-link, 10,000 states", best(lambda: model.inverse(S, S, S), 3), best(
        lambda: [pin.rnea(pmd, dd, s, s, s) for s in S], 1, 3)
    t0 = time.perf_counter()
    dynamics.lagrange(robots.load("three_link_planar"))
    yield "symbolic B, C, g, Y of the three-link arm", time.perf_counter() - t0, None


def notebook_rows():
    import nbformat
    from nbclient import NotebookClient

    for path in sorted(glob.glob("notebooks/*.ipynb")):
        nb = nbformat.read(path, as_version=4)
        t0 = time.perf_counter()
        NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": "notebooks"}}).execute()
        yield f"execute {path.split('/')[-1]}", time.perf_counter() - t0, None


def show(label, ours, peer):
    unit = lambda s: f"{s * 1e6:10.1f} µs" if s < 1e-3 else (f"{s * 1e3:10.1f} ms" if s < 1 else f"{s:10.2f} s ")  # noqa: E731
    ratio = f"{peer / ours:10.2f}×" if peer else "          –"
    print(f"{label:68s} {unit(ours)}  {unit(peer) if peer else '            –'}  {ratio}")


def main():
    try:
        import pinocchio as pin
    except ImportError:
        pin = None
        print("pinocchio is not installed (pip install -r requirements-crosscheck.txt): its rows are skipped; "
              "the CLIK runs are compared with the plain numpy DH loop only\n")
    peer = f"pinocchio {pin.__version__}" if pin else "none"
    print(f"{'':68s} {'robmod':>13s}  {'peer':>13s}  {'peer/robmod':>11s}   (Pinocchio: {peer})")
    for row in rows(pin):
        show(*row)
    if "--quick" not in sys.argv:
        for row in notebook_rows():
            show(*row)


if __name__ == "__main__":
    main()
