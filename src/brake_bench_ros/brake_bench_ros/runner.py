"""Run a node until SIGINT or SIGTERM, then shut it down cleanly and exit 0.

rclpy's own signal handlers shut the context down and raise KeyboardInterrupt wherever the process happens
to be (even in an import or a finally clause), so a node interrupted early dies by the signal. Here the signals
only set a flag; the spin loop sees it, the node's `close()` (if it has one) runs, e.g. to close a bag; a close()
that returns a non-zero int makes it the exit code (the controller's when it could not confirm the release).
Every callback runs under the guard (brake_bench_ros.guard): an unexpected exception refuses that call and the
node lives. DDS starts with the bench's profile (brake_bench_ros.dds): shared memory and loopback only.
A node that refuses its configuration (a BenchError, the workspace's one error base, while it is built or
spun) exits with the error's code (2 bad input, 1 a failure of the bench) and one line on stderr, the same way
for every node, instead of a traceback.
"""

from __future__ import annotations

import signal
import sys
import threading
from collections.abc import Callable, Sequence

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions

from bench_config.errors import BenchError
from brake_bench_ros.dds import apply_dds_profile
from brake_bench_ros.guard import guard_node


def run_node(
    factory: Callable[[], Node | Sequence[Node]],
    args: Sequence[str] | None = None,
    *,
    name: str = '',
    until: Callable[[Sequence[Node]], bool] | None = None,
) -> int:
    """Init rclpy, build the node(s), spin until SIGINT/SIGTERM, call close() on each node, shut down.

    Returns 0, or the first non-zero int a node's close() returned.

    A BenchError raised by `factory` or out of a callback is bad configuration or a failure of the bench: its
    message (which names the field and the value) is printed as `name: message` on stderr and its exit_code
    (2 or 1) returned, after the nodes are closed and rclpy is shut down. `until(nodes)` true ends the spin too
    (a node with a finite job, the player).

    One executor thread: callbacks stay short and heavy work has threads of its own (plant, DAQ reader, CAN
    receiver). rclpy's multi-threaded executor busy-loops on ready entities whose callback group is busy and
    takes the GIL from exactly those threads.
    """
    stop = threading.Event()

    def on_signal(_signum: int, _frame: object) -> None:
        stop.set()

    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, on_signal)
    apply_dds_profile()  # before rclpy.init: every way of starting a node keeps DDS on this machine
    try:
        rclpy.init(args=list(args) if args is not None else sys.argv, signal_handler_options=SignalHandlerOptions.NO)
    except RuntimeError as exc:  # rclpy's RCLError: e.g. a --params-file rcl cannot parse (rcl logs the detail)
        print(f'{name or "node"}: cannot start: {exc}', file=sys.stderr)
        return 2
    try:
        made = factory()
    except BenchError as exc:
        print(f'{name or "node"}: {exc}', file=sys.stderr)
        rclpy.try_shutdown()
        return exc.exit_code
    nodes = [made] if isinstance(made, Node) else list(made)
    executor = SingleThreadedExecutor()
    for node in nodes:
        guard_node(node)
        executor.add_node(node)
    code = 0
    try:
        while not stop.is_set() and rclpy.ok() and not (until is not None and until(nodes)):
            executor.spin_once(timeout_sec=0.1)
            for node in nodes:
                guard_node(node)
    except ExternalShutdownException:
        pass
    except BenchError as exc:
        print(f'{name or "node"}: {exc}', file=sys.stderr)
        code = exc.exit_code
    finally:
        for node in nodes:
            close = getattr(node, 'close', None)
            if callable(close):
                result = close()
                if isinstance(result, int) and not isinstance(result, bool) and result and not code:
                    code = result
        executor.shutdown(timeout_sec=2.0)
        for node in nodes:
            node.destroy_node()
        rclpy.try_shutdown()
    return code
