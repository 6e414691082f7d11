"""`brake-bench up`: bring up the bench's node graph from the parameter file, each node its own process."""

from __future__ import annotations

import argparse
import signal
import sys
import threading
from collections.abc import Sequence
from pathlib import Path
from typing import Any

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
    """Start the graph, wait for every node, supervise; exit 0 on Ctrl-C/SIGTERM, 1 naming the node that died.

    Either way the graph stops in order: the controller first (it exits once the drivers report the brake
    released), the drivers last; what the controller confirmed is printed before the drivers are signalled.
    """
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
    probe = GraphProbe()
    try:
        missing = graph.wait_ready(probe.nodes_up, config.startup_timeout_s)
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
                f'{died.returncode}; stopping the others, the controller first (log: {died.log_path})',
                file=sys.stderr,
            )
            return 1
        print(f'brake-bench up: {signal.Signals(received[0]).name} received, stopping the controller first', flush=True)
        return 0
    finally:
        codes = graph.stop(after_stage=lambda procs: _report_stage(procs, config.stop_first, probe))
        probe.close()
        for sig, handler in previous.items():
            signal.signal(sig, handler)
        print('brake-bench up: stopped (' + ', '.join(f'{n}: {c}' for n, c in codes.items()) + ')', flush=True)


def _report_stage(procs: Sequence[Any], controllers: Sequence[str], probe: GraphProbe) -> None:
    """After the controller's stage: say whether it confirmed the release, and the pressure last reported."""
    from brake_bench.nodes.controller import RELEASE_NOT_CONFIRMED

    pressure = probe.last_pressure_bar()
    seen = 'no pressure reported' if pressure is None else f'last pressure reported by the drivers {pressure:.3f} bar'
    for proc in procs:
        if proc.spec.name not in controllers:
            continue
        code = proc.returncode
        if code == 0:
            print(f'brake-bench up: {proc.spec.name} exited after confirming the release ({seen})', flush=True)
        elif code == RELEASE_NOT_CONFIRMED:
            print(
                f'brake-bench up: {proc.spec.name} could NOT confirm the release ({seen}; see {proc.log_path})',
                file=sys.stderr,
            )
        else:
            print(
                f'brake-bench up: {proc.spec.name} exited with code {code}; release not confirmed ({seen})',
                file=sys.stderr,
            )


class GraphProbe:
    """An rclpy node of `up`'s own, spun in a thread: which nodes are on the graph, the last /bench/pressure."""

    def __init__(self) -> None:
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.node import Node
        from rclpy.signals import SignalHandlerOptions
        from sensor_msgs.msg import FluidPressure

        from brake_bench_ros import QOS_EVENTS, Topics
        from brake_bench_ros.dds import apply_dds_profile

        apply_dds_profile()
        # Our own SIGINT/SIGTERM handlers stop the graph; rclpy's would shut this probe down first.
        rclpy.init(args=[], signal_handler_options=SignalHandlerOptions.NO)
        self._node = Node('brake_bench_up')
        self._pressure_pa: float | None = None
        self._node.create_subscription(FluidPressure, Topics.PRESSURE, self._on_pressure, QOS_EVENTS)
        self._executor = SingleThreadedExecutor()
        self._executor.add_node(self._node)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._spin, name='up-probe', daemon=True)
        self._thread.start()

    def _on_pressure(self, msg: Any) -> None:
        self._pressure_pa = float(msg.fluid_pressure)

    def _spin(self) -> None:
        while not self._stop.is_set():
            self._executor.spin_once(timeout_sec=0.05)

    def nodes_up(self, names: set[str]) -> set[str]:
        """Which of the names are nodes on the graph."""
        return names & set(self._node.get_node_names())

    def last_pressure_bar(self) -> float | None:
        """The last brake-line pressure the drivers reported [bar], None before any."""
        from bench_config.units import PA_PER_BAR

        return None if self._pressure_pa is None else self._pressure_pa / PA_PER_BAR

    def close(self) -> None:
        """Stop spinning, destroy the node, shut rclpy down."""
        import rclpy

        self._stop.set()
        self._thread.join(timeout=2.0)
        self._executor.shutdown(timeout_sec=1.0)
        self._node.destroy_node()
        rclpy.try_shutdown()
