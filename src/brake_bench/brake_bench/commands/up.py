"""`brake-bench up`: bring up the bench's node graph from the parameter file, each node its own process."""

from __future__ import annotations

import argparse
import signal
import sys
import threading
from collections.abc import Callable
from pathlib import Path

HELP = 'Bring up the bench node graph from config/bench.yaml (each node its own process); Ctrl-C stops all.'


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of `up`."""
    from brake_bench.bringup import default_config_path

    parser.add_argument(
        '--config',
        type=Path,
        default=default_config_path(),
        help='ROS parameter file with a brake_bench_up section (default: %(default)s)',
    )
    parser.add_argument('--only', default='', help='comma-separated node names to start (default: all)')
    parser.add_argument('--exclude', default='', help='comma-separated node names not to start')
    parser.add_argument(
        '--log-dir',
        type=Path,
        default=Path('log/up'),
        help='one log file per node is written here (default: %(default)s)',
    )
    parser.add_argument(
        '--sim-time',
        action='store_true',
        help='run every node with use_sim_time:=true (the simulated bench publishes /clock)',
    )
    parser.add_argument('--quiet', action='store_true', help="do not copy the nodes' output to the console")


def _split(text: str) -> list[str]:
    return [part.strip() for part in text.split(',') if part.strip()]


def run(args: argparse.Namespace) -> int:
    """Start the graph, wait for every node, supervise; exit 0 on Ctrl-C/SIGTERM, 1 naming the node that died."""
    from brake_bench.bringup import Graph, load_bringup
    from brake_bench.errors import BenchError

    try:
        config = load_bringup(args.config, only=_split(args.only), exclude=_split(args.exclude))
    except BenchError as exc:
        print(f'brake-bench up: {exc}', file=sys.stderr)
        return 2
    ros_args = ['-p', 'use_sim_time:=true'] if args.sim_time else []
    graph = Graph(config, args.log_dir, echo=None if args.quiet else sys.stdout, extra_ros_args=ros_args)
    stop = threading.Event()
    received: list[int] = []

    def on_signal(signum: int, _frame: object) -> None:
        received.append(signum)
        stop.set()

    previous = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    names = ', '.join(n.name for n in config.nodes)
    print(f'brake-bench up: starting {len(config.nodes)} nodes ({names}); logs in {args.log_dir}/', flush=True)
    graph.start()
    is_up, close_probe = _graph_probe()
    try:
        missing = graph.wait_ready(is_up, config.startup_timeout_s)
        if missing and not graph.dead():
            print(
                f'brake-bench up: node(s) {", ".join(missing)} did not appear on the ROS graph within '
                f'{config.startup_timeout_s} s (see {args.log_dir}/)',
                file=sys.stderr,
            )
            return 1
        if not graph.dead():
            print('brake-bench up: all nodes running; Ctrl-C or SIGTERM stops them', flush=True)
        died = graph.supervise(stop)
        if died is not None:
            print(
                f'brake-bench up: node {died.spec.name!r} ({died.spec.module}) exited with code '
                f'{died.returncode}; stopping the others (log: {died.log_path})',
                file=sys.stderr,
            )
            return 1
        print(f'brake-bench up: {signal.Signals(received[0]).name} received, stopping all nodes', flush=True)
        return 0
    finally:
        close_probe()
        codes = graph.stop()
        for sig, handler in previous.items():
            signal.signal(sig, handler)
        print('brake-bench up: stopped (' + ', '.join(f'{n}: {c}' for n, c in codes.items()) + ')', flush=True)


def _graph_probe() -> tuple[Callable[[set[str]], set[str]], Callable[[], None]]:
    """A function telling which of the given node names are on the ROS graph, and one closing its rclpy node."""
    import rclpy
    from rclpy.node import Node
    from rclpy.signals import SignalHandlerOptions

    # Our own SIGINT/SIGTERM handlers stop the graph; rclpy's would shut this probe down first.
    rclpy.init(args=[], signal_handler_options=SignalHandlerOptions.NO)
    probe = Node('brake_bench_up')

    def is_up(names: set[str]) -> set[str]:
        rclpy.spin_once(probe, timeout_sec=0.05)
        return names & set(probe.get_node_names())

    def close() -> None:
        probe.destroy_node()
        rclpy.try_shutdown()

    return is_up, close
