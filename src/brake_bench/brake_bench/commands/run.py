"""`brake-bench run`: start a test matrix on the running bench (after `brake-bench up`) and follow it to its end."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

HELP = 'Start a test matrix on the running bench and follow it to its end (Ctrl-C stops the run safely).'


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of `run`."""
    parser.add_argument(
        'matrix', help="name of a test matrix in the controller's matrix folders (config/matrices/ by default)"
    )
    parser.add_argument('--run-id', default='', help='id of the run (default: <matrix>_<date>_<time>)')
    parser.add_argument(
        '--timeout-s',
        type=float,
        default=24 * 3600.0,
        help='stop the run after this much wall time [s] (default: %(default)g)',
    )
    parser.add_argument(
        '--wait-s',
        type=float,
        default=30.0,
        help='how long to wait for the controller to answer [s] (default: %(default)g)',
    )


def run(args: argparse.Namespace) -> int:
    """0: the matrix ran to DONE; 1: it ended STOPPED or FAULT; 2: refused; 130: interrupted (run stopped)."""
    import signal
    import threading

    from brake_bench.campaign.session import BenchSession
    from brake_bench.errors import BenchError

    if not args.timeout_s > 0:
        msg = f'--timeout-s must be > 0 s, got {args.timeout_s}'
        raise BenchError(msg)
    stop = threading.Event()
    previous = {s: signal.signal(s, lambda _n, _f: stop.set()) for s in (signal.SIGINT, signal.SIGTERM)}
    run_id = args.run_id or f'{Path(args.matrix).stem}_{time.strftime("%Y%m%d_%H%M%S")}'
    session = BenchSession()
    try:
        run_id = session.start(args.matrix, run_id, ready_timeout_s=args.wait_s)
        print(f'run {run_id}: matrix {args.matrix!r} started', flush=True)
        final = session.wait_final(run_id, args.timeout_s, stop=stop, log=lambda line: print(line, flush=True))
    finally:
        session.close()
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    if final is None:
        print(f'brake-bench run: interrupted; run {run_id} was stopped safely', file=sys.stderr)
        return 130
    print(f'run {run_id}: {final.state_name}: {final.message}')
    return 0 if final.state_name == 'DONE' else 1
