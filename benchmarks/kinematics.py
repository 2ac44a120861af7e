"""Speed of the kinematics core: import time of robmod, and batched vs single fkine of the PUMA 560.

Prints numbers; asserts nothing. Run: python benchmarks/kinematics.py
"""

import statistics
import subprocess
import sys
import timeit

import numpy as np

from robmod import robots


def import_time(statement, repeats=7):
    """Median wall time of ``statement`` (imports) in a fresh interpreter."""
    code = f"import time; t = time.perf_counter(); {statement}; print(time.perf_counter() - t)"
    runs = [subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
            for _ in range(repeats)]
    return statistics.median(float(out) for out in runs)


LOAD = "import robmod; from robmod import robots; robots.load('puma560')"


def per_call(stmt, number, repeat=5):
    """Best time of one call of ``stmt`` over ``repeat`` runs of ``number`` calls."""
    return min(timeit.repeat(stmt, number=number, repeat=repeat)) / number


def main():
    arm = robots.load("puma560")
    q = arm.random_q(10_000, seed=0)
    batched = per_call(lambda: arm.fkine(q), number=5)
    single = per_call(lambda: arm.fkine(q[0]), number=2000)
    print(f"import numpy alone                 {import_time('import numpy') * 1e3:8.1f} ms")
    print(f"import robmod + load puma560       {import_time(LOAD) * 1e3:8.1f} ms  (numpy included)")
    print(f"fkine puma560, 1 configuration     {single * 1e6:8.1f} µs")
    each = batched / len(q) * 1e6
    print(f"fkine puma560, 10,000 batched      {batched * 1e3:8.1f} ms  ({each:.2f} µs per configuration)")
    print(f"speed-up of batching               {single / (batched / len(q)):8.1f} ×")
    assert np.allclose(arm.fkine(q)[123], arm.fkine(q[123]))  # the batched result is the looped one


if __name__ == "__main__":
    main()
