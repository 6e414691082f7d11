"""The terminal monitor's ROS side: a node of its own that fills a BenchState from the bench's topics."""

from __future__ import annotations

import threading
from collections.abc import Iterable
from typing import Any

from bench_live.nodes.feeds import VIEW_TYPES, state_updaters
from bench_live.view import BenchState
from brake_bench_ros import QOS_EVENTS, QOS_STATE, Topics


class BenchWatcher:
    """Subscribes to the view topics on a node of its own, spun in a background thread, until close()."""

    def __init__(self, state: BenchState, name: str = 'bench_monitor') -> None:
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.node import Node
        from rclpy.signals import SignalHandlerOptions

        from brake_bench_ros.message_types import message_class

        if not rclpy.ok():
            rclpy.init(args=[], signal_handler_options=SignalHandlerOptions.NO)
        self.state = state
        self.node = Node(name)
        updaters = state_updaters(state)
        for topic, type_name in VIEW_TYPES.items():
            qos = QOS_STATE if topic == Topics.STATUS else QOS_EVENTS
            self.node.create_subscription(message_class(type_name), topic, updaters[topic], qos)
        self._executor = SingleThreadedExecutor()
        self._executor.add_node(self.node)
        self._running = True
        self._thread = threading.Thread(target=self._spin, name='monitor-spin', daemon=True)
        self._thread.start()

    def published(self) -> set[str]:
        """View topics with at least one publisher on the graph, as discovered so far."""
        return {t for t in VIEW_TYPES if self.node.count_publishers(t) > 0}

    def unheard(self, expected: Iterable[str] = ()) -> list[str]:
        """View topics not heard yet that have a publisher on the graph, or are `expected` (events aside).

        /diagnostics counts as heard once every node publishing it has reported a status named after it.
        """
        view = self.state.snapshot()
        parts = {
            Topics.STATUS: view.controller,
            Topics.OPERATING_POINT: view.operating_point,
            Topics.PEAKS: view.levels or None,
            Topics.CEA_PREDICTION: view.prediction,
            Topics.DIAGNOSTICS: view.diagnostics if not self.silent_diagnostic_sources() else None,
        }
        wanted = set(expected)
        return [t for t, part in parts.items() if part is None and (t in wanted or self.node.count_publishers(t) > 0)]

    def silent_diagnostic_sources(self) -> list[str]:
        """Nodes publishing /diagnostics (as discovered) with no status named '<node>: ...' heard yet."""
        names = list(self.state.snapshot().diagnostics)
        sources = {info.node_name for info in self.node.get_publishers_info_by_topic(Topics.DIAGNOSTICS)}
        return sorted(s for s in sources if not any(n == s or n.startswith(f'{s}:') for n in names))

    def _spin(self) -> None:
        while self._running:
            self._executor.spin_once(timeout_sec=0.05)

    def close(self) -> None:
        """Stop spinning and destroy the node (rclpy stays initialised for the caller)."""
        self._running = False
        self._thread.join(timeout=2.0)
        self._executor.shutdown(timeout_sec=1.0)
        self.node.destroy_node()

    def __enter__(self) -> BenchWatcher:
        return self

    def __exit__(self, *_exc: Any) -> None:
        self.close()
