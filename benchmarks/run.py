"""robmod against its peer (Pinocchio) on the same machine, side by side, with ratios; and the notebooks' wall time.

Prints a table; asserts nothing. Run: python benchmarks/run.py  (needs requirements-crosscheck.txt; --quick skips
the notebooks). The ratio is robmod's time over the peer's: below 1, robmod is faster.
"""

import glob
import subprocess
import sys
import time
import timeit

import numpy as np

from robmod import clik, dynamics, peers, robots, symbolic
from robmod import trajectory as traj

PI = np.pi


def best(f, number, repeat=5):
    """Best time of one call of f (seconds)."""
    return min(timeit.repeat(f, number=number, repeat=repeat)) / number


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


def pinocchio_clik(pin, model, ref, q0, K, T=4.0, dt=1e-3):
    """The same closed-loop inverse-Jacobian scheme with Pinocchio's kinematics, in a Python loop."""
    data, tool = model.createData(), model.getFrameId("tool")
    t = np.arange(int(round(T / dt)) + 1) * dt
    xd, xdot, _ = ref.sample(t)
    q = np.array(q0, dtype=float)
    for k in range(len(t)):
        J = pin.computeFrameJacobian(model, data, q, tool, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        M = data.oMf[tool]
        x = np.array([M.translation[0], M.translation[1], np.arctan2(M.rotation[1, 0], M.rotation[0, 0])])
        e = xd[k] - x
        e[2] = (e[2] + PI) % (2 * PI) - PI
        q = q + np.linalg.solve(J[[0, 1, 5]], xdot[k] + K @ e) * dt
    return q


def rows(pin):
    puma = robots.load("puma560")
    pm = peers.pinocchio_model(puma, with_dynamics=False)
    pd, tool = pm.createData(), pm.getFrameId("tool")
    Q = puma.random_q(10_000, seed=0)
    q = Q[0]

    def pin_fk(q):
        pin.framesForwardKinematics(pm, pd, q)
        return pd.oMf[tool].homogeneous

    fast = symbolic.compile_kinematics(puma)
    yield "import (robmod + load puma560 | pinocchio)", import_time(
        "import robmod; from robmod import robots; robots.load('puma560')"), import_time("import pinocchio")
    yield "fkine PUMA 560, 1 configuration", best(lambda: puma.fkine(q), 2000), best(lambda: pin_fk(q), 2000)
    yield "  … robmod generated code (fkine + J)", best(lambda: fast(q), 5000), best(lambda: pin_fk(q), 2000)
    yield "jacobian PUMA 560, 1 configuration", best(lambda: puma.jacobian(q), 2000), best(
        lambda: pin.computeFrameJacobian(pm, pd, q, tool, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED), 2000)
    yield "fkine PUMA 560, 10,000 configurations", best(lambda: puma.fkine(Q), 3), best(
        lambda: [pin_fk(row) for row in Q], 1, 3)
    arm = robots.load("three_link_planar")
    K = np.diag([500.0, 500.0, 100.0])
    ref, q0 = comparison_reference(), [PI, -PI / 2, -PI / 2]
    clik.simulate(arm, ref, q0, "inverse", "planar_pose", K, T=0.01)  # generate the code once
    yield "CLIK three-link comparison, 4000 steps", best(
        lambda: clik.simulate(arm, ref, q0, "inverse", "planar_pose", K), 1, 3), best(
        lambda: pinocchio_clik(pin, peers.pinocchio_model(arm, with_dynamics=False), ref, q0, K), 1, 3)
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
    ratio = f"{ours / peer:8.2f}" if peer else "       –"
    print(f"{label:44s} {unit(ours)}  {unit(peer) if peer else '            –'}  {ratio}")


def main():
    import pinocchio as pin

    print(f"{'':44s} {'robmod':>13s}  {'pinocchio ' + pin.__version__:>13s}  {'ratio':>8s}")
    for row in rows(pin):
        show(*row)
    if "--quick" not in sys.argv:
        for row in notebook_rows():
            show(*row)


if __name__ == "__main__":
    main()
