"""Benchmark of the gap diagnosis: 200 runs with every candidate and the bench chain (goal < 60 s), 2,000 (< 120 s).

Simulates (event level) a 200-application campaign over 5 pressures x 4 speeds x 5 disc temperatures x 2
repeats with one effect injected, then times `diagnose` with the default settings (every candidate effect
and the observation and measurement accounts, coarse grid refined, 5 folds, 300 bootstrap resamples,
forward selection); then the same over 20 repeats: 2,000 applications, the size of a full SAE J2521
schedule. Each diagnosis runs in its own process, in process (1 worker) and with its CEA solves on a local
Dask cluster (2 workers: `gap diagnose --workers 2`, the default on 2 cores), so that no run reuses another's
solves; the speed-up is their ratio in one run of this script. Also times one engine solve. Not a test:
prints numbers.

Usage: python bench/bench_gap.py [--repeats 2] [--large-repeats 20] [--workers 1,2]
       [--effect pad_modulus_temperature=-0.005]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time


def main(argv: list[str]) -> int:
    """Run the benchmark and print its numbers."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--repeats', type=int, default=2)
    parser.add_argument('--large-repeats', type=int, default=20, help='0: skip the 2,000-application campaign')
    parser.add_argument('--workers', default='1,2', help='worker counts to time, comma-separated (1: in process)')
    parser.add_argument('--effect', default='pad_modulus_temperature=-0.005')
    parser.add_argument('--one', nargs=2, type=int, metavar=('REPEATS', 'WORKERS'), help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.one:
        print(json.dumps(_diagnosis(args.one[0], args.one[1], args.effect)))
        return 0

    from cea_predictor.conditions import OperatingConditions
    from gap_diagnosis.prediction import engine_solver

    solve, _ = engine_solver()
    t = time.perf_counter()
    n = 50
    for i in range(n):
        solve(OperatingConditions(pressure_bar=3.0 + 0.02 * i, speed_rpm=45.0, disc_temperature_c=35.0), {})
    solve_ms = (time.perf_counter() - t) / n * 1e3

    rev = subprocess.run(['git', 'rev-parse', '--short', 'HEAD'], capture_output=True, text=True, check=False).stdout
    print(f'revision {rev.strip() or "?"}, {os.cpu_count()} cores, load average {_load()} (1, 5, 15 min)')
    print(f'engine solve (one operating point, baseline): {solve_ms:.2f} ms')
    workers = [int(w) for w in args.workers.split(',') if w.strip()]
    for repeats, goal in ((args.repeats, 60), (args.large_repeats, 120)):
        if repeats <= 0:
            continue
        walls: dict[int, float] = {}
        for w in workers:
            cmd = [sys.executable, __file__, '--one', str(repeats), str(w), '--effect', args.effect]
            r = json.loads(subprocess.run(cmd, capture_output=True, text=True, check=True).stdout.splitlines()[-1])
            walls[w] = r['wall_s']
            print(
                f'{r["runs"]} runs ({r["squeal_runs"]} with squeal, injected {args.effect}), {w} worker(s): '
                f'{r["wall_s"]:.1f} s (goal < {goal} s; {r["cpu_s"]:.1f} s CPU in the main process), '
                f'{r["solves"]} solves, {r["candidates"]} candidates, answer {r["answer"]}, load average {_load()}',
                flush=True,
            )
        if 1 in walls and len(walls) > 1:
            ratios = ', '.join(f'{w} workers {walls[1] / s:.2f}x' for w, s in walls.items() if w != 1)
            print(f'  speed-up over in process: {ratios}')
    return 0


def _diagnosis(repeats: int, workers: int, effect: str) -> dict[str, object]:
    """One timed diagnosis of the benchmark campaign with its solves on `workers` (1: in process)."""
    from brake_bench.batch import Batch, BatchOptions
    from gap_diagnosis.batch_solve import BatchSolve
    from gap_diagnosis.diagnosis import DiagnosisConfig, diagnose
    from gap_diagnosis.prediction import CachedSolver, engine_solver
    from gap_diagnosis.simulation.campaign import grid_steps, simulate_campaign

    solve, effects = engine_solver()
    name, value = effect.split('=')
    steps = grid_steps([2.0, 3.0, 3.5, 4.0, 5.0], [120, 80, 50, 30], [30, 50, 70, 90, 110], repeats=repeats)
    campaign = simulate_campaign(steps, {name: float(value)}, solve, effects, seed=1)
    config = DiagnosisConfig()
    options = BatchOptions(workers=workers)
    t, cpu = time.perf_counter(), time.process_time()
    with Batch(options) as batch:
        many = None if options.in_process else BatchSolve(batch.map, batch.n_workers)
        solver = CachedSolver(solve, min_disc_participation=config.min_disc_participation, solve_many=many)
        d = diagnose(campaign, solve, effects, config, solver=solver)
    fitted = [(p.effect, round(p.value, 6), p.unit) for p in d.model.parameters] if d.model else []
    return {
        'runs': len(campaign),
        'squeal_runs': int(campaign.squeal().sum()),
        'wall_s': time.perf_counter() - t,
        'cpu_s': time.process_time() - cpu,
        'solves': d.n_solves,
        'candidates': len(d.ranked),
        'answer': f'{d.answer.get("class")}: {" + ".join(d.decision.identified) or "none"} {fitted}',
    }


def _load() -> str:
    return ' '.join(f'{x:.2f}' for x in os.getloadavg())


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
