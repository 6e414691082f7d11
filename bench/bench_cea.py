"""Benchmark of the CEA engine and tables: one solve, a 1,000-point sweep, one predictor lookup (prints results).

Run: `source scripts/env.sh && python bench/bench_cea.py`. Goals (issue 5): solve < 5 ms, 1,000-point sweep < 10 s,
lookup < 1 ms, on the 2-core bench PC. Medians of repeated runs, so a busy machine shows its typical figure.
"""

from __future__ import annotations

import os

os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')  # before numpy: small matrices, threads only cost

import statistics
import sys
import time

import cea_predictor  # noqa: F401  (sets the BLAS threads before numpy loads)
from cea_predictor.conditions import OperatingConditions
from cea_predictor.engine import default_model, solve, solve_many
from cea_predictor.table import sweep


def timed(fn, repeats: int) -> list[float]:
    """Wall times [s] of repeats calls of fn."""
    out = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return out


def main() -> int:
    """Print the benchmark lines."""
    model = default_model()
    base = OperatingConditions(4.0, 45.0, 0.4)
    fresh = iter(OperatingConditions(4.0 + 1e-7 * i, 45.0, 0.4) for i in range(10**6))  # distinct: no cache hits
    timed(lambda: solve(next(fresh)), 50)  # warm-up
    one = timed(lambda: solve(next(fresh)), 300)
    cached = timed(lambda: solve(base), 2000)
    damped = timed(lambda: solve(next(fresh), {'material_damping': 0.001, 'disc_gyroscopic': 1.0}), 50)
    points = [OperatingConditions(1.0 + 0.009 * i, 45.0, 0.4) for i in range(1000)]
    many = timed(lambda: solve_many(points), 3)
    axes = {
        'pressure_bar': [1.0 + 0.25 * i for i in range(25)],
        'speed_rpm': [0.0, 100.0],
        'mu': [0.2, 0.3, 0.4, 0.5, 0.6],
        'disc_temperature_c': [20.0, 35.0, 60.0, 100.0],
    }
    n_sweep = 25 * 2 * 5 * 4
    t0 = time.perf_counter()
    table = sweep(axes)
    t_sweep = time.perf_counter() - t0
    table.lookup(3.3, 45.0, 40.0, 0.42, unstable_only=True)
    look = timed(lambda: table.lookup(3.3, 45.0, 40.0, 0.42, unstable_only=True), 2000)
    look_all = timed(lambda: table.lookup(3.3, 45.0, 40.0, 0.42), 500)
    load = os.getloadavg()[0]
    print(f'load average {load:.1f} on this machine while measuring')
    print(
        f'cea model: {model.ndof} DOFs ({os.cpu_count()} CPUs, OPENBLAS_NUM_THREADS='
        f'{os.environ.get("OPENBLAS_NUM_THREADS")})'
    )
    print(
        f'solve (baseline, undamped)        median {1e3 * statistics.median(one):7.2f} ms   '
        f'p90 {1e3 * sorted(one)[int(0.9 * len(one))]:7.2f} ms   min {1e3 * min(one):5.2f} ms   goal < 5 ms'
    )
    print(f'solve (repeated point, cached)    median {1e3 * statistics.median(cached):7.3f} ms')
    print(f'solve (damped + gyroscopic)       median {1e3 * statistics.median(damped):7.2f} ms')
    print(
        f'solve_many, 1000 points           median {statistics.median(many):7.2f} s    '
        f'({1e3 * statistics.median(many) / 1000:.2f} ms/point)'
    )
    print(f'sweep to a table, {n_sweep} points      {t_sweep:7.2f} s    goal < 10 s')
    print(f'lookup (unstable modes, node path) median {1e3 * statistics.median(look):7.3f} ms   goal < 1 ms')
    print(f'lookup (all {table.shape[4]} modes)            median {1e3 * statistics.median(look_all):7.3f} ms')
    return 0


if __name__ == '__main__':
    sys.exit(main())
