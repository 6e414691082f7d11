"""`brake-bench sim campaign`: simulate a test campaign as the tables `brake-bench analyze` writes.

Three levels: `event` (the gap package's event-level simulator over the CEA engine: fastest), `plant`
(the simulated bench plant of brake_bench_drivers, its ground-truth tones), `signal` (the plant renders
the microphone in volts, calibrated to Pa, and the real squeal detector finds the events). At signal level
the plant runs the applications in order here (one disc, one thermal history) and the detector's work on each
application's signal, independent of the others, runs as Dask tasks (`brake_bench.batch`: --workers, --scheduler).
Registered by `brake_bench.commands.sim` as its `campaign` action: `add_arguments(parser)` and `run(args)`.
"""

from __future__ import annotations

import argparse
from pathlib import Path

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
        'signal: plant audio in volts through the squeal detector, the detector on Dask workers '
        '(--workers, --scheduler; default: %(default)s)',
    )
    parser.add_argument(
        '--hold-s',
        type=float,
        default=5.0,
        help='pressure hold per application at plant/signal level (default: %(default)s)',
    )
    from brake_bench.batch import add_batch_arguments

    # Signal level: where the detector runs on each application's signal. The plant runs the applications in
    # order in this process and dominates (the detector was 3 s of a 23 s campaign), so in process by default.
    add_batch_arguments(parser, default_workers=1)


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


def run(args: argparse.Namespace) -> int:
    """Simulate and write the tables; 2 on bad input."""
    import json

    from brake_bench.batch import Batch, BatchOptions, batch_options
    from brake_bench.commands.analyze import check_out_dir
    from gap_diagnosis.inputs import write_events_csv, write_runs_csv
    from gap_diagnosis.simulation.campaign import load_matrix
    from gap_diagnosis.simulation.levels import simulate_at_level, with_repeats

    options = batch_options(args)  # refuses --workers 0 before any work
    check_out_dir(args.out)
    steps = with_repeats(load_matrix(args.matrix), args.repeats)
    if args.level != 'signal':  # event and plant level have no independent pieces worth a cluster
        options = BatchOptions(workers=1)
    with Batch(options.for_tasks(sum(s.repeats for s in steps))) as batch:
        sim = simulate_at_level(
            steps,
            args.level,
            parse_effects(args.effects),
            truth_file=args.truth,
            seed=args.seed,
            hold_s=args.hold_s,
            model=args.model,
            map_stream=batch.map_stream,
        )
    campaign, truth, mu = sim.campaign, sim.truth_effects, sim.mu
    out: Path = args.out
    out.mkdir(parents=True, exist_ok=True)
    write_events_csv(out / 'events.csv', campaign.events)
    write_runs_csv(out / 'runs.csv', campaign, [(s.pressure_bar, s.speed_rpm) for s in steps for _ in range(s.repeats)])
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
    from squeal_detector.offline.html_report import write_html_report

    write_html_report(out, title=f'Simulated campaign: {Path(args.matrix).stem} ({args.level} level, seed {args.seed})')
    print(
        f'{len(campaign)} brake applications, {meta["n_squeal_runs"]} with squeal, {len(campaign.events)} events '
        f'-> {out}/events.csv, runs.csv, report.html'
    )
    return 0
