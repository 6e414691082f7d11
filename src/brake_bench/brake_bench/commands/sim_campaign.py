"""`brake-bench sim campaign`: simulate a test campaign as the tables `brake-bench analyze` writes.

Three levels: `event` (the gap package's event-level simulator over the CEA engine: fastest), `plant`
(the simulated bench plant of brake_bench_drivers, its ground-truth tones), `signal` (the plant renders
the microphone in volts, calibrated to Pa, and the real squeal detector finds the events).
Registered by `brake_bench.commands.sim` as its `campaign` action: `add_arguments(parser)` and `run(args)`.
"""

from __future__ import annotations

import argparse
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from gap_diagnosis.inputs import Campaign
    from gap_diagnosis.simulation.campaign import Step

HELP = 'Simulate a campaign at event level: truth = CEA + effects, noise, pad scatter -> events.csv, runs.csv'


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of `sim campaign`."""
    parser.add_argument(
        '--matrix',
        type=Path,
        required=True,
        help='test matrix YAML (config/matrices/*.yaml or config/gap/validation_matrix.yaml)',
    )
    parser.add_argument(
        '--effects',
        default='',
        help='truth effects NAME=VALUE,... in their physical units (see `brake-bench sim effects`); '
        'default: none (truth = baseline CEA)',
    )
    parser.add_argument(
        '--truth',
        type=Path,
        default=None,
        help="the simulated bench's truth file (config/sim/truth.yaml): its cea_engine effects, "
        'growth law and radiation by disc participation (overrides --effects)',
    )
    parser.add_argument('--seed', type=int, default=0, help='random seed (default: %(default)s)')
    parser.add_argument('--model', type=Path, default=None, help='brake model file (default: the thesis brake)')
    parser.add_argument('--repeats', type=int, default=None, help='repeat every step this many times')
    parser.add_argument('--out', type=Path, required=True, help='output directory (events.csv, runs.csv)')
    parser.add_argument(
        '--level',
        choices=('event', 'plant', 'signal'),
        default='event',
        help='event: gap simulator over the CEA engine; plant: the simulated bench plant; '
        'signal: plant audio in volts through the squeal detector (default: %(default)s)',
    )
    parser.add_argument(
        '--hold-s',
        type=float,
        default=5.0,
        help='pressure hold per application at plant/signal level (default: %(default)s)',
    )


def parse_effects(text: str) -> dict[str, float]:
    """Parse NAME=VALUE,NAME=VALUE into a dict; raises GapError naming the bad item."""
    from gap_diagnosis.errors import GapError

    out: dict[str, float] = {}
    for item in (x.strip() for x in text.split(',')):
        if not item:
            continue
        name, sep, value = item.partition('=')
        if not sep:
            msg = f'--effects item {item!r} is not NAME=VALUE'
            raise GapError(msg)
        try:
            out[name.strip()] = float(value)
        except ValueError:
            msg = f'--effects {name.strip()} = {value!r} is not a number'
            raise GapError(msg) from None
    return out


def plant_campaign(
    steps: Sequence[Step],
    *,
    seed: int = 0,
    truth: object | None = None,
    level: str = 'plant',
    hold_s: float = 5.0,
    source: str = 'plant',
) -> Campaign:
    """A campaign on the simulated bench plant: ground-truth tones (plant) or detector events (signal).

    Steps run in order on one plant (its disc heats and cools as on the bench); a step's
    disc_temperature_c is not imposed (the plant's thermal model decides). truth: a
    brake_bench_drivers TruthModel (default: the plant's configured truth, config/sim/truth.yaml).
    """
    from brake_bench_drivers.plant import SimulatedBench, run_application
    from gap_diagnosis.comparison.matching import DEFAULT_TOLERANCE_REL
    from gap_diagnosis.inputs import Event, Run, build_campaign
    from squeal_detector.aweighting import a_weighting_db
    from squeal_detector.detector import detect_samples

    if level not in ('plant', 'signal'):
        msg = f"level = {level!r} is not 'plant' or 'signal'"
        raise ValueError(msg)
    bench = SimulatedBench(seed=seed, truth=truth)  # type: ignore[arg-type]
    run_id = f'{source}-{seed}'
    runs: list[Run] = []
    events: list[Event] = []
    k = 0
    for step in steps:
        for _ in range(step.repeats):
            r = run_application(bench, step.pressure_bar, step.speed_rpm, hold_s, render=level == 'signal')
            t_meas = bench.read_disc_temperature_c()
            p_meas, v_meas = r.pressure_bar, r.speed_rpm
            runs.append(Run(source, run_id, k, r.start_s, r.end_s, p_meas, v_meas, t_meas))
            if level == 'plant':
                for tone in r.tones:
                    dba = float(tone.peak_spl_db + a_weighting_db(tone.frequency_hz))
                    events.append(
                        Event(
                            source,
                            'audio',
                            tone.onset_s,
                            tone.end_s,
                            tone.frequency_hz,
                            dba,
                            1,
                            run_id,
                            k,
                            tone.peak_spl_db,
                            float('nan'),
                            p_meas,
                            v_meas,
                            t_meas,
                        )
                    )
            else:
                pa = r.audio_v / bench.config.acoustics.microphone_v_per_pa
                for e in detect_samples(pa, r.sample_rate_hz, channel='audio', unit='Pa', start_s=r.start_s).events:
                    events.append(
                        Event(
                            source,
                            e.channel,
                            e.start_s,
                            e.end_s,
                            e.frequency_hz,
                            e.peak_spl_dba,
                            e.harmonic_order,
                            run_id,
                            k,
                            e.peak_spl_db,
                            e.prominence_db,
                            p_meas,
                            v_meas,
                            t_meas,
                        )
                    )
            k += 1
    return build_campaign(runs, events, DEFAULT_TOLERANCE_REL)


def cea_truth(effects: Mapping[str, float], truth_path: Path | None = None) -> object:
    """A plant truth from the CEA engine with these effects, the growth law taken from the truth file."""
    import yaml

    from brake_bench_drivers.plant.truth import CeaTruth, default_truth_path

    data = yaml.safe_load(Path(truth_path or default_truth_path()).read_text()) or {}
    section = data.get('cea_engine') or {}
    return CeaTruth(
        dict(effects),
        mu=float(section.get('mu', 0.4)),
        growth_scale=float(section.get('growth_scale', 1.0)),
        growth_offset_per_s=float(section.get('growth_offset_per_s', 0.0)),
        frequency_limit_hz=float(section.get('frequency_limit_hz', 10000.0)),
    )


def run(args: argparse.Namespace) -> int:
    """Simulate and write the tables; 2 on bad input."""
    import json
    from dataclasses import replace

    from brake_bench.commands.analyze import check_out_dir
    from gap_diagnosis.inputs import write_events_csv, write_runs_csv
    from gap_diagnosis.prediction import engine_solver
    from gap_diagnosis.simulation.campaign import BenchModel, load_matrix, simulate_campaign

    check_out_dir(args.out)
    steps = load_matrix(args.matrix)
    if args.repeats is not None:
        steps = [replace(s, repeats=args.repeats) for s in steps]
    solve, effects = engine_solver(args.model)
    bench = BenchModel()
    truth = parse_effects(args.effects)
    mu = 0.4
    if args.level == 'event':
        if args.truth is not None:
            from gap_diagnosis.simulation.campaign import truth_from_file

            truth, bench, mu = truth_from_file(args.truth, bench)
        campaign = simulate_campaign(steps, truth, solve, effects, bench, seed=args.seed, mu=mu)
    else:
        if truth:
            from cea_predictor.effects import check_effects

            check_effects(truth)
        model = cea_truth(truth, args.truth) if truth else None
        if model is None and args.truth is not None:
            from brake_bench_drivers.plant.truth import load_truth

            model = load_truth(args.truth)
        campaign = plant_campaign(steps, seed=args.seed, truth=model, level=args.level, hold_s=args.hold_s)
    out: Path = args.out
    out.mkdir(parents=True, exist_ok=True)
    write_events_csv(out / 'events.csv', campaign.events)
    write_runs_csv(out / 'runs.csv', campaign)
    meta = {
        'matrix': str(args.matrix),
        'seed': args.seed,
        'level': args.level,
        'truth_effects': truth,
        'mu': mu,
        'truth_file': None if args.truth is None else str(args.truth),
        'n_runs': len(campaign),
        'n_squeal_runs': int(campaign.squeal().sum()),
        'n_events': len(campaign.events),
        'note': 'the truth is for scoring only; the diagnosis never reads this file',
    }
    (out / 'campaign.json').write_text(json.dumps(meta, indent=2) + '\n')
    print(
        f'{len(campaign)} brake applications, {meta["n_squeal_runs"]} with squeal, {len(campaign.events)} events '
        f'-> {out}/events.csv, runs.csv'
    )
    return 0
