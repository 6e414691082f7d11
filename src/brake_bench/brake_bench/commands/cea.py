"""`brake-bench cea ACTION`: sweep CEA tables, query one point, import Abaqus results, plot as the thesis."""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

HELP = 'Complex eigenvalue analysis: sweep a table, query a point, import Abaqus results, plot (thesis figures)'


def _effects(text: str) -> dict[str, float]:
    """Parse NAME=VALUE,... (physical units of `brake-bench sim effects`)."""
    out: dict[str, float] = {}
    for item in (x.strip() for x in text.split(',') if x.strip()):
        name, sep, value = item.partition('=')
        if not sep:
            msg = f'--effects item {item!r} is not NAME=VALUE'
            raise argparse.ArgumentTypeError(msg)
        try:
            out[name.strip()] = float(value)
        except ValueError:
            msg = f'--effects {name.strip()} = {value!r} is not a number'
            raise argparse.ArgumentTypeError(msg) from None
    return out


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Register sweep, query, import and plot."""
    sub = parser.add_subparsers(dest='cea_action', metavar='ACTION', required=True)
    sw = sub.add_parser('sweep', help='solve the engine over a grid and save the table (progress on stderr)')
    sw.add_argument('--pressure-bar', default=None, help='axis START:STOP:STEP or V1,V2 (default 0.5:10:0.25)')
    sw.add_argument('--speed-rpm', default=None, help='axis (default 0,400)')
    sw.add_argument('--mu', default=None, help='axis (default 0.2:0.6:0.1)')
    sw.add_argument('--temperature-c', default=None, help='disc temperature axis (default 20,35,60,100)')
    sw.add_argument('--pad-set', default='A', choices=['A', 'B', 'C', 'D'])
    sw.add_argument('--slot', default='none', choices=['none', 'center', 'double'])
    sw.add_argument('--effects', type=_effects, default={}, help='NAME=VALUE,... applied at every point')
    sw.add_argument(
        '--out',
        type=Path,
        default=Path('cea_sweep.npz'),
        help="NPZ table file to write (default: %(default)s; the predictor's config/cea/tables/baseline.npz "
        'is replaced only when named here)',
    )
    sw.add_argument('--quiet', action='store_true', help='no progress bar')
    from brake_bench.batch import add_batch_arguments

    add_batch_arguments(sw)
    sw.add_argument('--model', type=Path, default=None, help='brake model file (default config/brakes/thesis_lcv.yaml)')
    q = sub.add_parser('query', help='the modes at one operating point (engine, or a table with --table)')
    q.add_argument('--pressure-bar', type=float, required=True)
    q.add_argument('--speed-rpm', type=float, required=True)
    q.add_argument('--mu', type=float, default=0.4)
    q.add_argument('--temperature-c', type=float, default=35.0, help='disc temperature [degC]')
    q.add_argument('--pad-set', default='A', choices=['A', 'B', 'C', 'D'])
    q.add_argument('--slot', default='none', choices=['none', 'center', 'double'])
    q.add_argument('--effects', type=_effects, default={}, help='NAME=VALUE,... (engine only)')
    q.add_argument('--table', type=Path, default=None, help='look up this table instead of solving')
    q.add_argument('--all', action='store_true', help='list every mode, not only the unstable ones')
    q.add_argument('--json', action='store_true', help='print JSON')
    q.add_argument('--model', type=Path, default=None, help='brake model file (default config/brakes/thesis_lcv.yaml)')
    im = sub.add_parser('import', help='build a table from Abaqus .dat complex eigenvalue output (manifest CSV)')
    im.add_argument(
        '--manifest', type=Path, required=True, help='CSV: file,pressure_bar,speed_rpm,mu,disc_temperature_c'
    )
    im.add_argument('--out', type=Path, required=True, help='table file to write')
    pl = sub.add_parser('plot', help='the thesis figures 5.8, 5.9, 6.1, 6.2, 6.4 from the engine, as PNG')
    pl.add_argument('--out', type=Path, required=True, help='output directory')
    pl.add_argument('--model', type=Path, default=None, help='brake model file (default config/brakes/thesis_lcv.yaml)')


def _mode_dict(m) -> dict[str, float | str]:
    return {
        'frequency_hz': m.frequency_hz,
        'real_part_per_s': m.real_part_per_s,
        'damping_ratio': m.damping_ratio,
        'label': m.label,
        'disc_participation': m.disc_participation,
    }


def _print_modes(modes, header: str) -> None:
    print(header)
    print(f'  {"frequency [Hz]":>14s} {"real part [1/s]":>15s} {"damping ratio":>13s}  {"disc share":>10s}  label')
    for m in modes:
        damping = m.damping_ratio + 0.0  # -0.0 prints as '-0.00e+00'
        print(
            f'  {m.frequency_hz:14.1f} {m.real_part_per_s:15.3f} {damping:13.2e}  '
            f'{m.disc_participation:10.2f}  {m.label}'
        )


def _model(args: argparse.Namespace):
    """The --model brake file loaded, or None for the default brake."""
    from cea_predictor.model import BrakeModel

    return BrakeModel.load(args.model) if getattr(args, 'model', None) is not None else None


def _sweep(args: argparse.Namespace) -> int:
    from brake_bench.batch import Batch, batch_options
    from brake_bench.progress import Progress
    from cea_predictor.errors import CeaError
    from cea_predictor.grid import DEFAULT_AXES, parse_axis
    from cea_predictor.table import SWEEP_CHUNK, sweep

    if args.out.suffix != '.npz':
        msg = f'--out {args.out}: a CEA table is an NPZ archive; name it *.npz'
        raise CeaError(msg)
    axes = dict(DEFAULT_AXES)
    for name, text in (
        ('pressure_bar', args.pressure_bar),
        ('speed_rpm', args.speed_rpm),
        ('mu', args.mu),
        ('disc_temperature_c', args.temperature_c),
    ):
        if text is not None:
            try:
                axes[name] = parse_axis(text)
            except ValueError as exc:
                msg = f'axis {name} = {text!r}: {exc}'
                raise CeaError(msg) from exc
    total = 1
    for v in axes.values():
        total *= len(v)
    start = time.perf_counter()
    options = batch_options(args).for_tasks(-(-total // SWEEP_CHUNK))
    with Progress('sweep', total, 'point', quiet=args.quiet) as bar, Batch(options) as batch:
        bar.say(f'sweep of {total} points in {options.describe()}')
        table = sweep(
            axes,
            args.pad_set,
            args.slot,
            args.effects or None,
            model=_model(args),
            progress=bar.set,
            map_chunks=batch.map,
        )
    path = table.save(args.out)
    print(
        f'wrote {path} ({total} points, {table.shape[4]} modes per point, id {table.table_id}) '
        f'in {time.perf_counter() - start:.1f} s'
    )
    return 0


def _warn_extrapolation(reasons: list[str], pressure_bar: float) -> None:
    """One stderr line when a query lies outside the calibration or above the bench's pressure limit."""
    from bench_config.limits import load_limits

    try:
        limit = load_limits().max_pressure_bar
    except Exception:  # no limits file: the calibration alone is checked
        limit = math.inf
    if pressure_bar > limit:
        reasons = [*reasons, f"above the bench's {limit:g} bar limit (config/limits.yaml max_pressure_bar)"]
    if reasons:
        print(f'brake-bench cea query: warning: {"; ".join(reasons)}: the answer is an extrapolation', file=sys.stderr)


def _query(args: argparse.Namespace) -> int:
    if args.table is not None:
        from cea_predictor.table import CeaTable

        table = CeaTable.load(args.table)
        pred = table.lookup(args.pressure_bar, args.speed_rpm, args.temperature_c, args.mu)
        modes = pred.modes if args.all else pred.unstable
        if args.json:
            json.dump(
                {
                    'table_id': pred.table_id,
                    'grid_distance': pred.grid_distance,
                    'outside_grid': pred.outside_grid,
                    'pressure_bar': pred.pressure_bar,
                    'speed_rpm': pred.speed_rpm,
                    'mu': pred.mu,
                    'disc_temperature_c': pred.disc_temperature_c,
                    'modes' if args.all else 'unstable_modes': [_mode_dict(m) for m in modes],
                },
                sys.stdout,
                indent=2,
            )
            print()
        else:
            flag = (
                'OUTSIDE the grid: no modes (never extrapolated)'
                if pred.outside_grid
                else f'{pred.grid_distance:.2f} grid steps from the nearest grid point'
            )
            _print_modes(modes, f'{pred.table_id}: {flag}; {len(pred.unstable)} unstable')
        return 0
    from cea_predictor.conditions import OperatingConditions, outside_calibration
    from cea_predictor.engine import default_model, solve

    _warn_extrapolation(outside_calibration({'pressure_bar': args.pressure_bar, 'mu': args.mu}), args.pressure_bar)

    model = _model(args) or default_model()  # load the model first: solve_ms is the solve alone
    c = OperatingConditions(args.pressure_bar, args.speed_rpm, args.mu, args.temperature_c, args.pad_set, args.slot)
    t0 = time.perf_counter()
    result = solve(c, args.effects or None, model=model)
    ms = (time.perf_counter() - t0) * 1e3
    modes = result.modes if args.all else result.unstable
    if args.json:
        json.dump(
            {
                'conditions': c.as_dict(),
                'effects': dict(result.effects),
                'solve_ms': ms,
                'unstable_count': len(result.unstable),
                'modes' if args.all else 'unstable_modes': [_mode_dict(m) for m in modes],
            },
            sys.stdout,
            indent=2,
        )
        print()
    else:
        _print_modes(
            modes,
            f'{c.pressure_bar:g} bar, {c.speed_rpm:g} rpm, mu {c.mu:g}, {c.disc_temperature_c:g} '
            f'degC, set {c.pad_set}, slot {c.slot}: {len(result.unstable)} unstable ({ms:.1f} ms)',
        )
    return 0


def run(args: argparse.Namespace) -> int:
    """Run the chosen action; 2 on bad input (the message names the field)."""
    if args.cea_action == 'sweep':
        return _sweep(args)
    if args.cea_action == 'query':
        return _query(args)
    if args.cea_action == 'import':
        from cea_predictor.abaqus import import_manifest

        table = import_manifest(args.manifest)
        path = table.save(args.out)
        print(f'wrote {path}: {table.shape[:4]} grid from Abaqus, id {table.table_id}')
        return 0
    from cea_predictor.plots import thesis_figures

    for p in thesis_figures(args.out, _model(args)):
        print(p)
    return 0
