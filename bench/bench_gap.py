"""Benchmark of the gap diagnosis: 200 runs with every candidate and the bench chain (goal < 60 s), 2,000 (< 120 s).

Simulates (event level) a 200-application campaign over 5 pressures x 4 speeds x 5 disc temperatures x 2
repeats with one effect injected, then times `diagnose` with the default settings (every candidate effect
and the observation and measurement accounts, coarse grid refined, 5 folds, 300 bootstrap resamples,
forward selection); then the same over 20 repeats: 2,000 applications, the size of a full SAE J2521
schedule. Also times one engine solve, since the diagnosis's time is mostly CEA solves. Not a test: prints
numbers.

Usage: python bench/bench_gap.py [--repeats 2] [--large-repeats 20] [--effect pad_modulus_temperature=-0.005]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time


def main(argv: list[str]) -> int:
    """Run the benchmark and print its numbers."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--repeats', type=int, default=2)
    parser.add_argument('--large-repeats', type=int, default=20, help='0: skip the 2,000-application campaign')
    parser.add_argument('--effect', default='pad_modulus_temperature=-0.005')
    args = parser.parse_args(argv)

    from cea_predictor.conditions import OperatingConditions
    from gap_diagnosis.diagnosis import DiagnosisConfig, diagnose
    from gap_diagnosis.prediction import engine_solver
    from gap_diagnosis.simulation.campaign import grid_steps, simulate_campaign

    solve, effects = engine_solver()
    name, value = args.effect.split('=')
    t = time.perf_counter()
    n = 50
    for i in range(n):
        solve(OperatingConditions(pressure_bar=3.0 + 0.02 * i, speed_rpm=45.0, disc_temperature_c=35.0), {})
    solve_ms = (time.perf_counter() - t) / n * 1e3

    rev = subprocess.run(['git', 'rev-parse', '--short', 'HEAD'], capture_output=True, text=True, check=False).stdout
    print(f'revision {rev.strip() or "?"}, {os.cpu_count()} cores, load average {_load()} (1, 5, 15 min)')
    print(f'engine solve (one operating point, baseline): {solve_ms:.2f} ms')
    for repeats, goal in ((args.repeats, 60), (args.large_repeats, 120)):
        if repeats <= 0:
            continue
        steps = grid_steps([2.0, 3.0, 3.5, 4.0, 5.0], [120, 80, 50, 30], [30, 50, 70, 90, 110], repeats=repeats)
        campaign = simulate_campaign(steps, {name: float(value)}, solve, effects, seed=1)
        config = DiagnosisConfig()
        t, cpu = time.perf_counter(), time.process_time()
        d = diagnose(campaign, solve, effects, config)
        elapsed, cpu = time.perf_counter() - t, time.process_time() - cpu
        verdict = ' + '.join(d.decision.identified) or 'none'
        squeal = int(campaign.squeal().sum())
        print(f'campaign: {len(campaign)} runs, {squeal} with squeal, injected {name} = {value}')
        print(
            f'  diagnosis, {len(d.ranked)} candidates (physics, observation, measurement), grid '
            f'{config.grid_size}+{config.refine}, {config.folds} folds, {config.bootstrap} bootstrap, forward '
            f'selection: {elapsed:.1f} s (goal < {goal} s; {cpu:.1f} s CPU), '
            f'{d.n_solves} solves ({1e3 * elapsed / max(d.n_solves, 1):.2f} ms per solve incl. matching), load '
            f'average {_load()}'
        )
        fitted = [(p.effect, round(p.value, 6), p.unit) for p in d.model.parameters] if d.model else None
        print(f'  answer: {d.answer.get("class")}: {verdict}; fitted {fitted}', flush=True)
    return 0


def _load() -> str:
    return ' '.join(f'{x:.2f}' for x in os.getloadavg())


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
