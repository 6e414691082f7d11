"""bench_live_bridge node: the bench's topics, read-only, to Foxglove over a WebSocket (foxglove-sdk).

Thin rclpy layer: every relayed topic is subscribed raw (CDR bytes) and passed on unchanged; the messages the
view model needs are also deserialized into it (bench_live.view), and the derived topics (rolling spectrogram,
levels, operating point beside setpoints, CEA modes beside tones, controller) are published from it. Log times are
the node clock (sim time when use_sim_time), so they line up with the messages' stamps. The node publishes
nothing on DDS and serves nothing; the WebSocket server advertises no capability, so no client can publish, call
services or set parameters through it.
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from typing import Any

import numpy as np
from rclpy.node import Node
from rclpy.qos import QoSProfile
from rclpy.serialization import deserialize_message

from bench_config.errors import BenchError
from bench_live import channels, convert
from bench_live.bridge import FoxgloveBridge
from bench_live.nodes.feeds import state_updaters
from bench_live.settings import BridgeSettings
from bench_live.spectrogram import RollingSpectrogram
from bench_live.view import BenchState
from brake_bench_ros import QOS_EVENTS, QOS_SIGNAL, QOS_STATE, Topics, run_node
from brake_bench_ros.message_types import bench_typestore, message_class
from brake_bench_ros.parameters import declare_settings
from squeal_detector.levels import reference_for_unit

QOS_BY_TOPIC: dict[str, QoSProfile] = {
    Topics.AUDIO: QOS_SIGNAL,
    Topics.VIBRATION: QOS_SIGNAL,
    Topics.STATUS: QOS_STATE,
}
"""QoS of the relayed topics that differ from QOS_EVENTS."""


class BridgeNode(Node):
    """Relays the bench topics and the live view's derived topics to Foxglove clients."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__('bench_live_bridge', **kwargs)
        self.settings = declare_settings(self, BridgeSettings)
        s = self.settings
        relayed = s.relayed()
        self.state = BenchState(s.max_events, s.match_tolerance)
        self.bridge = FoxgloveBridge(s.host, s.port, relayed, bench_typestore())
        self.spectrogram: RollingSpectrogram | None = None
        self._next_image_s = -np.inf
        self.refused: dict[str, int] = {}
        """Messages per topic that were relayed but could not be put into the view (bad values)."""
        updaters = state_updaters(self.state)
        after = {
            Topics.STATUS: self._publish_controller,
            Topics.OPERATING_POINT: self._publish_operating_point,
            Topics.PEAKS: self._publish_levels,
            Topics.CEA_PREDICTION: self._publish_modes,
        }
        self._views: dict[str, list[Callable[[Any], None]]] = {
            topic: [updaters[topic], *([after[topic]] if topic in after else [])] for topic in updaters
        }
        self._views.setdefault(s.spectrogram_topic, []).append(self._on_signal)
        self._classes = {topic: message_class(type_name) for topic, type_name in relayed.items()}
        for topic, cls in self._classes.items():
            qos = QOS_BY_TOPIC.get(topic, QOS_EVENTS)
            self.create_subscription(cls, topic, self._relay(topic), qos, raw=True)
        self.get_logger().info(
            f'Foxglove bridge on ws://{s.host}:{self.bridge.port} (read-only), relaying {len(relayed)} topics'
        )

    def _now_ns(self) -> int:
        return int(self.get_clock().now().nanoseconds)

    def _relay(self, topic: str) -> Callable[[bytes], None]:
        views = self._views.get(topic, [])
        cls = self._classes[topic]

        def on_message(data: bytes) -> None:
            self.bridge.relay(topic, data, self._now_ns())
            if not views:
                return
            msg = deserialize_message(data, cls)
            try:
                for view in views:
                    view(msg)
            except (BenchError, ValueError) as exc:  # a message the view cannot use: relayed, not shown, counted
                self.refused[topic] = self.refused.get(topic, 0) + 1
                self.get_logger().warning(f'{topic}: not shown: {exc}', throttle_duration_sec=5.0)

        return on_message

    def _publish(self, topic: str, payload: dict[str, Any] | None) -> None:
        if payload is not None:
            self.bridge.publish_json(topic, channels.compact(payload), self._now_ns())

    def _publish_controller(self, _msg: Any) -> None:
        self._publish(channels.CONTROLLER, channels.controller_payload(self.state.snapshot()))
        self._publish_operating_point(None)  # the setpoints changed

    def _publish_operating_point(self, _msg: Any) -> None:
        self._publish(channels.OPERATING_POINT, channels.operating_point_payload(self.state.snapshot()))

    def _publish_levels(self, msg: Any) -> None:
        view = self.state.snapshot()
        self._publish(channels.LEVELS, channels.levels_payload(view, str(msg.channel)))
        if msg.channel == 'audio':
            self._publish(channels.MODES, channels.modes_payload(view))

    def _publish_modes(self, _msg: Any) -> None:
        self._publish(channels.MODES, channels.modes_payload(self.state.snapshot()))

    def _on_signal(self, msg: Any) -> None:
        if self.spectrogram is None or self.spectrogram.sample_rate_hz != msg.sample_rate_hz:
            reference = reference_for_unit(msg.unit)
            self.spectrogram = RollingSpectrogram(
                self.settings, float(msg.sample_rate_hz), reference.value, reference.label
            )
        data = np.frombuffer(msg.data, dtype=np.float32) if len(msg.data) else np.empty(0, dtype=np.float32)
        stamp_s = convert.seconds(msg.header.stamp)
        self.spectrogram.feed(data, int(msg.first_sample_index), stamp_s)
        if stamp_s < self._next_image_s or not self.bridge.wanted(channels.SPECTROGRAM):
            return  # the history keeps filling, so a client that subscribes later sees it at once
        self._next_image_s = stamp_s + self.settings.image_period_s
        prediction = self.state.snapshot().prediction
        marks = [m.frequency_hz for m in prediction.modes] if prediction else []
        image = self.spectrogram.image(marks)
        now = self._now_ns()
        self.bridge.publish_image(image, now)
        self.bridge.publish_json(channels.SPECTROGRAM_SCALE, channels.scale_payload(image, self.settings.colormap), now)

    def close(self) -> None:
        """Stop the WebSocket server."""
        self.bridge.close()


def main(args: list[str] | None = None) -> int:
    """Run the bridge until SIGINT/SIGTERM; a bad setting exits 2 naming it."""
    return run_node(BridgeNode, args, name='bench_live_bridge')


if __name__ == '__main__':
    sys.exit(main())
