"""`brake-bench status`: the bench controller's state, run, step and progress, in one line (or one per change)."""

from __future__ import annotations

import argparse
from typing import Any

HELP = "Print the bench controller's state, run, step and progress (--watch: a line at each change)."


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of `status`."""
    parser.add_argument(
        '--watch', action='store_true', help='print a line at every change of /bench/status until Ctrl-C'
    )


def status_line(s: Any) -> str:
    """One line of a BenchStatus: state, run, matrix, step, progress, setpoints, message."""
    step = f'step {s.step_index + 1}/{s.step_count}' if s.step_count else 'no step'
    return (
        f'{s.state_name}  run {s.run_id or "-"}  matrix {s.matrix_name or "-"}  {step}  '
        f'{100 * s.progress:.1f} %  {s.speed_setpoint_rpm:.1f} rpm  {s.pressure_setpoint_bar:.2f} bar  {s.message}'
    )


def run(args: argparse.Namespace) -> int:
    """Print one status line; 1 when the controller does not answer. --watch: lines until Ctrl-C (0)."""
    if args.watch:
        return watch()
    from brake_bench.campaign.session import BenchSession
    from brake_bench_msgs.srv import GetBenchStatus
    from brake_bench_ros import Topics

    session = BenchSession()
    try:
        s = session.call(Topics.GET_STATUS, GetBenchStatus, GetBenchStatus.Request()).status
    finally:
        session.close()
    print(status_line(s))
    return 0


def watch() -> int:
    """Print the status line whenever it changes, until SIGINT/SIGTERM (the last status is latched: one at once)."""
    import signal
    import threading

    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from rclpy.signals import SignalHandlerOptions

    from brake_bench_msgs.msg import BenchStatus
    from brake_bench_ros import QOS_STATE, Topics

    stop = threading.Event()
    previous = {s: signal.signal(s, lambda _n, _f: stop.set()) for s in (signal.SIGINT, signal.SIGTERM)}
    last = ['']

    def on_status(msg: Any) -> None:
        line = status_line(msg)
        if line != last[0]:
            print(line, flush=True)
            last[0] = line

    rclpy.init(args=[], signal_handler_options=SignalHandlerOptions.NO)
    node = Node('bench_status_watch')
    node.create_subscription(BenchStatus, Topics.STATUS, on_status, QOS_STATE)
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    try:
        while not stop.is_set():
            executor.spin_once(timeout_sec=0.1)
    finally:
        executor.shutdown(timeout_sec=1.0)
        node.destroy_node()
        rclpy.try_shutdown()
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    return 0
