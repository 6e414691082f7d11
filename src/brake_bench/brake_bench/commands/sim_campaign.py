"""`brake-bench sim campaign`: simulate a test campaign at event level (the tables `brake-bench analyze` writes).

Registered by `brake_bench.commands.sim` as its `campaign` action: `add_arguments(parser)` and `run(args)`.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

HELP = 'Simulate a campaign at event level: truth = CEA + effects, noise, pad scatter -> events.csv, runs.csv'


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of `sim campaign`."""
    parser.add_argument('--matrix', type=Path, required=True,
                        help='test matrix YAML (config/matrices/*.yaml or config/gap/validation_matrix.yaml)')
    parser.add_argument('--effects', default='',
                        help='truth effects NAME=VALUE,... in their physical units (see `brake-bench sim effects`); '
                        'default: none (truth = baseline CEA)')
    parser.add_argument('--truth', type=Path, default=None,
                        help="the simulated bench's truth file (config/sim/truth.yaml): its cea_engine effects, "
                        'growth law and radiation by disc participation (overrides --effects)')
    parser.add_argument('--seed', type=int, default=0, help='random seed (default: %(default)s)')
    parser.add_argument('--repeats', type=int, default=None, help='repeat every step this many times')
    parser.add_argument('--out', type=Path, required=True, help='output directory (events.csv, runs.csv)')


def parse_effects(text: str) -> dict[str, float]:
    """Parse NAME=VALUE,NAME=VALUE into a dict; raises GapError naming the bad item."""
    from cea_predictor.gap.errors import GapError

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
    from dataclasses import replace

    from cea_predictor.errors import CeaError
    from cea_predictor.gap.campaign import BenchModel, load_matrix, simulate_campaign
    from cea_predictor.gap.model import engine_solver
    from cea_predictor.gap.tables import write_events_csv, write_runs_csv

    try:
        steps = load_matrix(args.matrix)
        if args.repeats is not None:
            steps = [replace(s, repeats=args.repeats) for s in steps]
        solve, effects = engine_solver()
        bench = BenchModel()
        truth = parse_effects(args.effects)
        mu = 0.4
        if args.truth is not None:
            from cea_predictor.gap.campaign import truth_from_file

            truth, bench, mu = truth_from_file(args.truth, bench)
        campaign = simulate_campaign(steps, truth, solve, effects, bench, seed=args.seed, mu=mu)
    except CeaError as exc:
        print(f'brake-bench sim campaign: {exc}', file=sys.stderr)
        return 2
    out: Path = args.out
    out.mkdir(parents=True, exist_ok=True)
    write_events_csv(out / 'events.csv', campaign.events)
    write_runs_csv(out / 'runs.csv', campaign)
    meta = {'matrix': str(args.matrix), 'seed': args.seed, 'truth_effects': truth, 'mu': mu,
            'n_runs': len(campaign), 'n_squeal_runs': int(campaign.squeal().sum()), 'n_events': len(campaign.events),
            'level': 'event', 'note': 'truth effects are for scoring only; the diagnosis never reads this file'}
    (out / 'campaign.json').write_text(json.dumps(meta, indent=2) + '\n')
    print(f'{len(campaign)} brake applications, {meta["n_squeal_runs"]} with squeal, {len(campaign.events)} events '
          f'-> {out}/events.csv, runs.csv')
    return 0
