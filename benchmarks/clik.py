"""Speed of the CLIK loop: the slides' three-link comparison, 4000 steps (T = 4 s, Δt = 1 ms).

Prints numbers; asserts nothing. Run: python benchmarks/clik.py
"""

import time

import numpy as np

from robmod import clik, robots
from robmod import trajectory as traj

PI = np.pi
REF = traj.Reference(
    x=lambda t: np.stack([0.25 * (1 - np.cos(PI * t)), 0.25 * (2 + np.sin(PI * t)), np.sin(PI * t / 24)], -1),
    xdot=lambda t: np.stack([0.25 * PI * np.sin(PI * t), 0.25 * PI * np.cos(PI * t),
                             PI / 24 * np.cos(PI * t / 24)], -1))
Q0 = [PI, -PI / 2, -PI / 2]
K = np.diag([500, 500, 100])


def best_of(f, repeat=5):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def main():
    arm = robots.load("three_link_planar")
    t0 = time.perf_counter()
    clik.simulate(arm, REF, Q0, "inverse", "planar_pose", K, T=0.001)
    compile_time = time.perf_counter() - t0
    fast = best_of(lambda: clik.simulate(arm, REF, Q0, "inverse", "planar_pose", K))
    generic = best_of(lambda: clik.simulate(arm, REF, Q0, "inverse", "planar_pose", K, fast=False), repeat=2)
    arm6 = robots.load("anthropomorphic_spherical_wrist")
    q6 = np.array([0.2, 0.5, -0.3, 0.4, 0.8, 0.1])
    T6 = arm6.fkine(q6)
    target = np.r_[T6[:3, 3], 0.0, 0.8, 0.0]
    ref6 = traj.Reference(x=lambda t: np.broadcast_to(target, np.shape(t) + (6,)),
                          xdot=lambda t: np.zeros(np.shape(t) + (6,)))
    clik.simulate(arm6, ref6, q6, "inverse", "pose", 10.0, T=0.001, orientation_error="quaternion")
    six = best_of(lambda: clik.simulate(arm6, ref6, q6, "inverse", "pose", 10.0, orientation_error="quaternion"), 2)
    print(f"generate the three-link kinematics code (once per arm)   {compile_time * 1e3:8.1f} ms")
    per_step = fast / 4001 * 1e6
    print(f"three-link comparison, 4000 steps, generated kinematics  {fast * 1e3:8.1f} ms  ({per_step:.1f} µs/step)")
    print(f"three-link comparison, 4000 steps, generic DH chain      {generic * 1e3:8.1f} ms")
    print(f"6-DOF pose with quaternion error, 4000 steps             {six * 1e3:8.1f} ms")


if __name__ == "__main__":
    main()
