"""`brake-bench demo`: the whole system in one command, on the simulated bench.

Brings up the node graph (simulated bench with its CAN and DAQ drivers, detector, predictor, controller,
recorder) from config/bench.yaml with sim time running faster than real time, runs the short test matrix with
progress, records every topic, analyses the recording (`brake-bench analyze`), appends the CEA prediction and
the sim-to-real gap diagnosis to the report, and prints where everything is.
"""

from __future__ import annotations

import argparse
import copy
import math
import time
from collections.abc import Mapping
from pathlib import Path
from typing import Any

HELP = (
    'Run the short matrix on the simulated bench faster than real time: whole graph, recording, analysis '
    'and report, in a few minutes.'
)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of `demo`."""
    from brake_bench.bringup import default_config_path

    parser.add_argument(
        '--out',
        type=Path,
        default=Path('demo_out') / time.strftime('demo_%Y%m%d_%H%M%S'),
        help='output folder to create: recording/, analysis/, logs/, report (default: %(default)s)',
    )
    parser.add_argument(
        '--matrix', default='demo', help='test matrix under config/matrices/ or a YAML path (default: %(default)s)'
    )
    parser.add_argument(
        '--rate',
        type=float,
        default=2.0,
        help='simulated seconds per wall second (default: %(default)s; 0 = as fast as possible)',
    )
    parser.add_argument('--seed', type=int, default=0, help="the simulated bench's random seed (default: 0)")
    parser.add_argument(
        '--config',
        type=Path,
        default=default_config_path(),
        help='ROS parameter file of the graph (default: %(default)s)',
    )
    parser.add_argument(
        '--timeout-s',
        type=float,
        default=900.0,
        help='give up (stop the run) after this much wall time [s] (default: %(default)s)',
    )
    parser.add_argument(
        '--model',
        type=Path,
        default=None,
        help='brake model file of the simulated bench and the predictor (default: thesis)',
    )
    parser.add_argument('--no-analysis', action='store_true', help='record only; skip analysis and report')
    parser.add_argument('--verbose', action='store_true', help="copy every node's output to the console")


THESIS_GAP_KEYS = ('effects', 'frequency_shift_hz', 'occasional')
"""Keys of the truth's cea_engine section that hold the thesis bench's gap, fitted to the thesis brake."""


def model_truth(truth: Mapping[str, Any], model: Path) -> dict[str, Any]:
    """The simulated bench's truth on another brake: that brake's CEA through the bench's own terms.

    The bench terms (growth law, pressure loss, speed windows) stay; the thesis bench's gap stays only on the thesis
    brake's own file: its effects damp the thesis brake's clip modes (on a brake whose unstable modes are all clip
    modes they damp every one), and its frequency shifts and occasional pads name modes of the thesis brake.
    """
    from cea_predictor.model import default_model_path

    out = copy.deepcopy(dict(truth))
    out['model'] = 'cea_engine'
    engine = out.setdefault('cea_engine', {})
    engine['brake_model'] = str(model)
    if Path(model).expanduser().resolve() != default_model_path().resolve():
        for key in THESIS_GAP_KEYS:
            engine.pop(key, None)
    return out


def _model_overrides(model: Path, out: Path) -> dict[str, dict[str, str]]:
    """Node parameters that put the simulated bench's truth and the predictor on another brake model file."""
    import yaml

    from brake_bench_drivers.plant.truth import default_truth_path
    from cea_predictor.model import BrakeModel

    path = model.expanduser().resolve()
    BrakeModel.load(path)  # refuse a bad file before any node starts
    truth = model_truth(yaml.safe_load(default_truth_path().read_text()), path)
    out.mkdir(parents=True, exist_ok=True)
    truth_file = out / 'truth.yaml'
    truth_file.write_text(yaml.safe_dump(truth, sort_keys=False))
    return {'bench_drivers': {'truth_path': str(truth_file)}, 'cea_predictor': {'model_path': str(path)}}


def run(args: argparse.Namespace) -> int:
    """Run the demo; returns 0 when the matrix ran to completion and the report was written."""
    import signal
    import sys
    import threading

    from brake_bench.bringup import Graph, load_bringup
    from brake_bench.campaign.session import BenchSession, prepare_params, recording_summary
    from brake_bench.errors import BenchError, BenchFailedError

    wall0 = time.monotonic()
    out: Path = args.out.expanduser().resolve()
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        msg = f'{out} exists and is not an empty folder; choose a new --out'
        raise BenchError(msg)
    if not (0 <= args.rate < math.inf):
        msg = f'--rate must be a finite number >= 0, got {args.rate}'
        raise BenchError(msg)
    if not (0 < args.timeout_s < math.inf):
        msg = f'--timeout-s must be a finite number of seconds > 0, got {args.timeout_s}'
        raise BenchError(msg)
    matrix = args.matrix
    overrides: dict[str, dict[str, Any]] = {}
    if Path(matrix).suffix in {'.yaml', '.yml'}:  # a file of the operator's: its folder joins the controller's
        folder = Path(matrix).expanduser().resolve().parent
        matrix, overrides = Path(matrix).stem, {'bench_controller': {'matrix_dirs': [str(folder), '']}}
    if args.model is not None:
        for node, values in _model_overrides(args.model, out).items():
            overrides.setdefault(node, {}).update(values)
    params, skipped = prepare_params(args.config, out, rate=args.rate, seed=args.seed, overrides=overrides or None)
    config = load_bringup(params)
    for name, module in skipped:
        print(f'brake-bench demo: node {name} ({module}) is not installed: running without it')

    stop = threading.Event()
    previous = {s: signal.signal(s, lambda _n, _f: stop.set()) for s in (signal.SIGINT, signal.SIGTERM)}
    names = [n.name for n in config.nodes]
    print(
        f'brake-bench demo: starting {len(names)} nodes ({", ".join(names)}), sim time at {args.rate:g}x '
        f'real time; logs in {out / "logs"}',
        flush=True,
    )
    graph = Graph(
        config, out / 'logs', echo=sys.stdout if args.verbose else None, extra_ros_args=['-p', 'use_sim_time:=true']
    )
    session = BenchSession()
    code = 1
    final = None
    try:
        graph.start()
        missing = graph.wait_ready(session.nodes_up, config.startup_timeout_s + 20.0)
        if missing or graph.dead():
            dead = ', '.join(f'{p.spec.name} (exit {p.returncode}, log {p.log_path})' for p in graph.dead())
            msg = f'graph did not come up: missing {", ".join(missing) or "-"}; dead {dead or "-"}'
            raise BenchFailedError(msg)
        final = session.run_matrix(
            matrix,
            run_id=f'demo_{time.strftime("%Y%m%d_%H%M%S")}',
            timeout_s=args.timeout_s,
            stop=stop,
            alive=lambda: not graph.dead(),
            log=lambda line: print(line, flush=True),
        )
        time.sleep(1.0)  # the recorder receives the last messages
    finally:
        session.close()
        codes = graph.stop()
        for sig, handler in previous.items():
            signal.signal(sig, handler)
        if any(c not in (0, -signal.SIGINT) for c in codes.values()):
            print('brake-bench demo: node exit codes: ' + ', '.join(f'{n}: {c}' for n, c in codes.items()))
    if stop.is_set():
        print('brake-bench demo: interrupted; the run was stopped safely', file=sys.stderr)
        return 130
    bench_wall = time.monotonic() - wall0
    recording = out / 'recording'
    print(recording_summary(recording), flush=True)
    ok = final is not None and final.state_name == 'DONE'
    if not ok:
        print(
            f'brake-bench demo: the run ended {final.state_name if final else "without status"}: '
            f'{final.message if final else ""}',
            file=sys.stderr,
        )
    if args.no_analysis:
        return 0 if ok else 1
    report = _analyse(recording, out, args, final)
    wall = time.monotonic() - wall0
    print(
        f'\nbrake-bench demo: done in {wall:.0f} s wall ({bench_wall:.0f} s for bring-up and run, '
        f'{wall - bench_wall:.0f} s for analysis and report)'
    )
    print(f'  recording : {recording}   (play: brake-bench play {recording})')
    print(f'  analysis  : {out / "analysis"}')
    if report is not None:
        print(f'  report    : {report}  (and {report.with_name("report.html")}: one page to hand on)')
    print(f'  node logs : {out / "logs"}')
    code = 0 if ok and report is not None else 1
    return code


def _analyse(recording: Path, out: Path, args: argparse.Namespace, final: object) -> Path | None:
    """Run `brake-bench analyze` on the recording, then append CEA and gap sections; returns the report."""
    import importlib.util
    import sys

    from brake_bench.campaign.report import append_cea_section, append_gap_section, find_report, write_html

    analysis = out / 'analysis'
    if importlib.util.find_spec('brake_bench.commands.analyze') is None:
        print('brake-bench demo: `brake-bench analyze` is not installed: no analysis', file=sys.stderr)
        return None
    from brake_bench.cli import main as cli_main

    print(f'\nbrake-bench demo: analysing {recording} ...', flush=True)
    code = cli_main(['analyze', str(recording), '--out', str(analysis)])
    if code != 0:
        print(f'brake-bench demo: analyze exited with {code}', file=sys.stderr)
        return None
    report = find_report(analysis)
    append_cea_section(report, analysis, args.matrix)
    append_gap_section(report, analysis)
    write_html(analysis)
    return report
