"""`brake-bench ema analyze INPUT... --out DIR`: experimental modal analysis of impact-hammer tests."""

from __future__ import annotations

import argparse
from pathlib import Path

HELP = 'Experimental modal analysis: FRFs from hammer hits (UFF 58, WAV/FLAC, CSV), LSCF modes, MAC'


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Register analyze and simulate."""
    sub = parser.add_subparsers(dest='ema_action', metavar='ACTION', required=True)
    a = sub.add_parser('analyze', help='FRFs and modes of hammer-test files -> modes.csv, frf.npz, plots, report.md')
    a.add_argument('inputs', nargs='+', type=Path, metavar='INPUT', help='.uff/.unv (58), .wav/.flac, .csv')
    a.add_argument('--out', type=Path, required=True, help='output directory')
    a.add_argument('--lower-hz', type=float, default=200.0, help='band start [Hz] (default 200)')
    a.add_argument('--upper-hz', type=float, default=9000.0, help='band end [Hz] (default 9000)')
    a.add_argument('--max-order', type=int, default=60, help='highest LSCF model order (default 60)')
    a.add_argument('--estimator', choices=['H1', 'H2'], default='H1')
    a.add_argument('--pretrigger-s', type=float, default=0.005, help='kept before the trigger [s]')
    a.add_argument('--exponential-end', type=float, default=0.01, help='exponential window at record end (1 = off)')
    s = sub.add_parser('simulate', help='simulated hammer tests of a brake model file (UFF 58 + WAV per test)')
    s.add_argument('--model', type=Path, default=None, help='brake model file (default: the thesis brake)')
    s.add_argument('--pressure-bar', type=float, default=2.0, help='brake pressure of the assembly test')
    s.add_argument('--out', type=Path, required=True, help='output directory (one folder per test)')


def run(args: argparse.Namespace) -> int:
    """Run the chosen action (errors become one line and exit 2 in the CLI's main)."""
    if args.ema_action == 'analyze':
        _analyze(args)
    else:
        _simulate(args)
    return 0


def _simulate(args: argparse.Namespace) -> None:
    from brake_bench.commands.analyze import check_out_dir

    check_out_dir(args.out)
    from cea_predictor.hammer_campaign import write_tests
    from cea_predictor.model import BrakeModel

    model = BrakeModel.load(args.model)
    for name, path in write_tests(model.params, args.out, args.pressure_bar).items():
        print(f'{name}: {path} (and .wav with its .channels.yaml)')


def _analyze(args: argparse.Namespace) -> None:
    from brake_bench.commands.analyze import check_out_dir
    from modal_analysis.analysis import analyze
    from modal_analysis.errors import EmaError
    from modal_analysis.frf import FrfSettings
    from modal_analysis.outputs import write_all
    from modal_analysis.poles import StabilitySettings

    check_out_dir(args.out)
    if not 0.0 < args.exponential_end <= 1.0:
        msg = f'--exponential-end = {args.exponential_end} is not in (0, 1]'
        raise EmaError(msg)
    fs = FrfSettings(pretrigger_s=args.pretrigger_s, exponential_end=args.exponential_end, estimator=args.estimator)
    st = StabilitySettings(lower_hz=args.lower_hz, upper_hz=args.upper_hz, max_order=args.max_order)
    result = analyze(args.inputs, fs, st)
    write_all(result, args.out)
    points = args.inputs[0].with_name('points.yaml')
    if points.is_file():  # the disc angles of the points travel with the modes (read by `model calibrate`)
        import shutil

        shutil.copy(points, args.out / 'points.yaml')
    f = result.frfs
    print(f'{len(f.hits_used)} hits averaged, {len(f.rejected)} rejected')
    for r in f.rejected:
        print(f'  rejected {r.hit}: {r.reason}')
    print(f'{"frequency [Hz]":>14s} {"damping [%]":>11s} {"complexity":>10s}')
    for m in result.modal.modes:
        print(f'{m.frequency_hz:14.1f} {100 * m.damping_ratio:11.3f} {m.complexity:10.3f}')
    print(f'wrote {args.out}/modes.csv, frf.npz, frf.png, stabilisation.png, mac.png, report.md')
