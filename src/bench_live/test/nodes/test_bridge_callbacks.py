"""The bridge node's callbacks survive messages the view cannot use: relayed still, counted, never fatal."""

from __future__ import annotations

import pytest
from rclpy.parameter import Parameter
from rclpy.serialization import serialize_message

from brake_bench_msgs.msg import SignalChunk

pytestmark = pytest.mark.dds


def test_a_chunk_with_no_sample_rate_is_relayed_and_counted_not_fatal(ros_context: None) -> None:
    from bench_live.nodes.bridge import BridgeNode
    from brake_bench_ros import Topics

    node = BridgeNode(parameter_overrides=[Parameter('port', value=0)])
    try:
        on_audio = node._relay(Topics.AUDIO)
        bad = SignalChunk(channel='audio', unit='Pa', sample_rate_hz=0.0, data=[0.0] * 1000)
        on_audio(serialize_message(bad))
        on_audio(serialize_message(bad))
        assert node.refused == {Topics.AUDIO: 2}
        good = SignalChunk(channel='audio', unit='Pa', sample_rate_hz=20000.0, data=[0.1] * 4000)
        on_audio(serialize_message(good))
        assert node.refused == {Topics.AUDIO: 2}
        assert node.spectrogram is not None and node.spectrogram.sample_rate_hz == 20000.0
    finally:
        node.close()
        node.destroy_node()
