"""A bag written with BagWriter from rclpy-serialized bench messages reads back equal, values and units intact."""

from __future__ import annotations

import array
from pathlib import Path

import numpy as np
import pytest
from rclpy.serialization import serialize_message

from brake_bench.bag import BagWriter, bag_paths, read_messages, topics_in
from brake_bench.errors import BenchError
from brake_bench_msgs.msg import OperatingPoint, SignalChunk, SquealEvent


def _chunk(index: int) -> SignalChunk:
    msg = SignalChunk(channel='audio', unit='Pa', sample_rate_hz=20000.0, first_sample_index=index, full_scale=200.0)
    msg.header.stamp.sec = 12
    msg.data = array.array('f', np.linspace(-1.0, 1.0, 2000, dtype=np.float32).tobytes())
    return msg


def test_signal_chunks_and_nested_messages_round_trip(tmp_path: Path) -> None:
    path = tmp_path / 'run'
    with BagWriter(path, metadata={'run_id': 'r1'}) as bag:
        bag.add_topic('/bench/audio', 'brake_bench_msgs/msg/SignalChunk')
        bag.add_topic('/bench/squeal/events', 'brake_bench_msgs/msg/SquealEvent')
        for i in range(3):
            bag.write('/bench/audio', 1_000_000_000 + i, serialize_message(_chunk(2000 * i)))
        event = SquealEvent(
            event_id=7,
            frequency_hz=3412.5,
            harmonic_order=1,
            operating_point=OperatingPoint(pressure_bar=3.9, speed_rpm=45.0),
        )
        bag.write('/bench/squeal/events', 2_000_000_000, serialize_message(event))
    assert topics_in(path) == {
        '/bench/audio': 'brake_bench_msgs/msg/SignalChunk',
        '/bench/squeal/events': 'brake_bench_msgs/msg/SquealEvent',
    }
    messages = list(read_messages(path))
    chunks = [m.msg for m in messages if m.topic == '/bench/audio']
    assert [c.first_sample_index for c in chunks] == [0, 2000, 4000]
    assert chunks[0].unit == 'Pa'
    assert chunks[0].sample_rate_hz == 20000.0
    np.testing.assert_array_equal(chunks[1].data, np.linspace(-1.0, 1.0, 2000, dtype=np.float32))
    (ev,) = [m.msg for m in messages if m.topic == '/bench/squeal/events']
    assert ev.frequency_hz == 3412.5
    assert ev.operating_point.pressure_bar == 3.9


def test_existing_path_and_non_bag_are_refused_by_name(tmp_path: Path) -> None:
    (tmp_path / 'taken').mkdir()
    with pytest.raises(BenchError, match='taken: bag path exists'):
        BagWriter(tmp_path / 'taken')
    with pytest.raises(BenchError, match='not a rosbag2 recording'):
        bag_paths(tmp_path / 'taken')


def test_unknown_message_type_is_refused(tmp_path: Path) -> None:
    with BagWriter(tmp_path / 'b') as bag, pytest.raises(BenchError, match='NoSuchType'):
        bag.add_topic('/x', 'brake_bench_msgs/msg/NoSuchType')
