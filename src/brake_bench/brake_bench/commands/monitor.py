"""`brake-bench monitor`: the bench at a glance in the terminal of the bench PC (rich), refreshed live."""

from __future__ import annotations

import argparse
import sys

SETTLE_S = 1.0
"""--once: how long no new publisher may appear before the graph counts as discovered [s]."""

HELP = (
    'Watch the running bench in the terminal: state, step, operating point and setpoints, tones, '
    'the CEA prediction beside them, diagnostics and the last squeal events.'
)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of `monitor`."""
    parser.add_argument(
        '--refresh-hz', type=float, default=4.0, help='screen refreshes per second (default: %(default)g)'
    )
    parser.add_argument(
        '--once',
        action='store_true',
        help='print one screen once every bench topic with a publisher has been heard (or --wait-s passed)',
    )
    parser.add_argument(
        '--wait-s', type=float, default=10.0, help='with --once: wait at most this long [s] (default: %(default)g)'
    )
    parser.add_argument(
        '--expect',
        action='append',
        default=[],
        metavar='TOPIC',
        help='with --once: also wait for this topic (e.g. /bench/cea/prediction) even before its publisher is found',
    )


def run(args: argparse.Namespace) -> int:
    """Refresh the screen until Ctrl-C (0); with --once print one screen (0, or 1 if the bench was not heard)."""
    import signal
    import threading
    import time

    if not args.refresh_hz > 0:
        print(f'brake-bench monitor: --refresh-hz must be > 0, got {args.refresh_hz}', file=sys.stderr)
        return 2
    try:
        from rich.console import Console
        from rich.live import Live

        from bench_live.nodes.watcher import BenchWatcher
        from bench_live.screen import build_screen
        from bench_live.view import BenchState
    except ImportError as exc:
        print(f'brake-bench monitor: the bench_live package is not installed ({exc})', file=sys.stderr)
        return 2

    stop = threading.Event()
    previous = {s: signal.signal(s, lambda _n, _f: stop.set()) for s in (signal.SIGINT, signal.SIGTERM)}
    state = BenchState()
    console = Console()
    try:
        with BenchWatcher(state) as watcher:
            if args.once:
                # Discovery finds the other processes' publishers one by one: a topic counts once it has one, and
                # the screen is printed when every such topic has been heard and none was found for SETTLE_S.
                deadline = time.monotonic() + args.wait_s
                known: set[str] = set()
                found_at = time.monotonic()
                while not stop.is_set() and time.monotonic() < deadline:
                    published = watcher.published()
                    if published - known:
                        known |= published
                        found_at = time.monotonic()
                    settled = time.monotonic() - found_at >= SETTLE_S
                    if settled and state.snapshot().controller is not None and not watcher.unheard(args.expect):
                        break
                    stop.wait(0.1)
                view = state.snapshot()
                console.print(build_screen(view))
                return 0 if view.controller is not None else 1
            with Live(build_screen(state.snapshot()), console=console, refresh_per_second=args.refresh_hz) as live:
                while not stop.wait(1.0 / args.refresh_hz):
                    live.update(build_screen(state.snapshot()))
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    return 0
