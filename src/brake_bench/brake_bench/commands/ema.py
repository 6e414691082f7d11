"""`brake-bench ema analyze INPUT... --out DIR`: experimental modal analysis of impact-hammer tests.

An INPUT is a file (UFF 58, WAV/FLAC with its channel-role file, CSV) or a bench recording (rosbag2 folder or
.mcap) of the live ema mode: the force channel 'force@POINT' on /bench/force, the response points on
/bench/vibration.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from modal_analysis.records import HammerRecording

FORCE_TOPIC = '/bench/force'
RESPONSE_TOPIC = '/bench/vibration'

HELP = 'Experimental modal analysis: FRFs from hammer hits (UFF 58, WAV/FLAC, CSV), LSCF modes, MAC'


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Register analyze and simulate."""
    sub = parser.add_subparsers(dest='ema_action', metavar='ACTION', required=True)
    a = sub.add_parser('analyze', help='FRFs and modes of hammer-test files -> modes.csv, frf.npz, plots, report.md')
    a.add_argument(
        'inputs', nargs='+', type=Path, metavar='INPUT', help='.uff/.unv (58), .wav/.flac, .csv, or a recording'
    )
    a.add_argument('--out', type=Path, required=True, help='output directory')
    a.add_argument('--lower-hz', type=float, default=200.0, help='band start [Hz] (default 200)')
    a.add_argument('--upper-hz', type=float, default=9000.0, help='band end [Hz] (default 9000)')
    a.add_argument('--max-order', type=int, default=60, help='highest LSCF model order (default 60)')
    a.add_argument('--estimator', choices=['H1', 'H2'], default='H1')
    a.add_argument('--pretrigger-s', type=float, default=0.005, help='kept before the trigger [s]')
    a.add_argument('--exponential-end', type=float, default=0.01, help='exponential window at record end (1 = off)')
    a.add_argument(
        '--trigger-n', type=float, default=None, help='force that starts a hit [N] (default: 5 %% of the peak)'
    )
    a.add_argument(
        '--record-s', type=float, default=None, help='record length of a hit [s] (default: as long as hits allow)'
    )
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


def read_recording(path: Path) -> HammerRecording:
    """The hammer test in a bench recording: the force@POINT channel of /bench/force, the points of /bench/vibration."""
    import numpy as np

    from brake_bench.bag import read_messages
    from modal_analysis.errors import EmaError
    from modal_analysis.live import driving_point_of
    from modal_analysis.stream import Chunk, recording_from_chunks

    chunks: list[Chunk] = []
    force: list[str] = []
    points: list[str] = []
    try:
        for m in read_messages(path, [FORCE_TOPIC, RESPONSE_TOPIC]):
            msg = m.msg
            names = force if m.topic == FORCE_TOPIC else points
            if msg.channel not in names:
                names.append(msg.channel)
            chunks.append(
                Chunk(
                    msg.channel,
                    msg.unit,
                    int(msg.first_sample_index),
                    float(msg.sample_rate_hz),
                    float(msg.full_scale),
                    np.asarray(msg.data, dtype=np.float32).astype(np.float64),
                )
            )
    except (OSError, ValueError) as exc:
        msg_ = f'{path}: cannot read the recording ({exc})'
        raise EmaError(msg_) from exc
    hammers = [c for c in force if driving_point_of(c)]
    if len(hammers) != 1 or not points:
        msg_ = (
            f'{path}: a hammer test needs one force@POINT channel on {FORCE_TOPIC} (found {force or "none"}) and '
            f'response channels on {RESPONSE_TOPIC} (found {points or "none"})'
        )
        raise EmaError(msg_)
    return recording_from_chunks(chunks, hammers[0], points, driving_point_of(hammers[0]), path.name)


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
    for name in ('trigger_n', 'record_s'):
        value = getattr(args, name)
        if value is not None and not (math.isfinite(value) and value > 0.0):
            msg = f'--{name.replace("_", "-")} = {value} must be a positive number'
            raise EmaError(msg)
    fs = FrfSettings(
        pretrigger_s=args.pretrigger_s,
        exponential_end=args.exponential_end,
        estimator=args.estimator,
        trigger_n=args.trigger_n,
        record_s=args.record_s,
    )
    st = StabilitySettings(lower_hz=args.lower_hz, upper_hz=args.upper_hz, max_order=args.max_order)
    inputs = [read_recording(p) if p.is_dir() or p.suffix.lower() == '.mcap' else p for p in args.inputs]
    result = analyze(inputs, fs, st)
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
