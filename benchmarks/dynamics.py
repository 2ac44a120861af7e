"""Speed of the dynamics: the symbolic derivation (once per robot) and the numeric model it generates.

Prints numbers; asserts nothing. Run: python benchmarks/dynamics.py
"""

import time
import timeit

import numpy as np

from robmod import dynamics, robots


def per_call(f, number):
    """Best time of one call of f over three runs of ``number`` calls."""
    return min(timeit.repeat(f, number=number, repeat=3)) / number


def report(name):
    """One line of numbers for the robot ``name``."""
    arm = robots.load(name)
    t0 = time.perf_counter()
    model = dynamics.lagrange(arm)
    derive = time.perf_counter() - t0
    q = arm.random_q(10_000, seed=0)
    qd, qdd = np.ones_like(q), np.ones_like(q)
    single = per_call(lambda: model.inverse(q[0], qd[0], qdd[0]), 500)
    batched = per_call(lambda: model.inverse(q, qd, qdd), 3)
    rne = per_call(lambda: dynamics.newton_euler(arm, q[0], qd[0], qdd[0]), 200)
    print(f"{name}: derive B, C, g, Y in sympy {derive:6.2f} s; inverse dynamics {single * 1e6:6.1f} µs single, "
          f"{batched / len(q) * 1e6:5.2f} µs per state over 10,000; Newton–Euler {rne * 1e6:6.1f} µs")


def main():
    for name in ("two_link_planar", "three_link_planar"):
        report(name)


if __name__ == "__main__":
    main()
