"""Run a node until SIGINT or SIGTERM, then shut it down cleanly and exit 0.

rclpy's own signal handlers shut the context down and raise KeyboardInterrupt wherever the process happens
to be (even in an import or a finally clause), so a node interrupted early dies by the signal. Here the signals
only set a flag; the spin loop sees it, the node's `close()` (if it has one) runs, e.g. to close a bag; a close()
that returns a non-zero int makes it the exit code (the controller's when it could not confirm the release).
Every callback runs under the guard (brake_bench_ros.guard): an exception refuses that call, the node lives.
DDS starts with the bench's profile (brake_bench_ros.dds): shared memory and loopback only.
A node that refuses its configuration (an error of the package's type while it is built) exits 2 with one line
on stderr, the same way for every node, instead of a traceback.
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

from brake_bench_ros.dds import apply_dds_profile
from brake_bench_ros.guard import guard_node


def run_node(
    factory: Callable[[], Node | Sequence[Node]],
    args: Sequence[str] | None = None,
    *,
    name: str = '',
    config_errors: tuple[type[Exception], ...] = (),
) -> int:
    """Init rclpy, build the node(s), spin until SIGINT/SIGTERM, call close() on each node, shut down.

    Returns 0, or the first non-zero int a node's close() returned.

    An exception of a type in `config_errors` raised by `factory` is bad configuration: its message (which names
    the field and the value) is printed as `name: message` on stderr and 2 is returned, with rclpy shut down.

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
    rclpy.init(args=list(args) if args is not None else sys.argv, signal_handler_options=SignalHandlerOptions.NO)
    try:
        made = factory()
    except config_errors as exc:
        print(f'{name or "node"}: {exc}', file=sys.stderr)
        rclpy.try_shutdown()
        return 2
    nodes = [made] if isinstance(made, Node) else list(made)
    executor = SingleThreadedExecutor()
    for node in nodes:
        guard_node(node)
        executor.add_node(node)
    code = 0
    try:
        while not stop.is_set() and rclpy.ok():
            executor.spin_once(timeout_sec=0.1)
            for node in nodes:
                guard_node(node)
    except ExternalShutdownException:
        pass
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
