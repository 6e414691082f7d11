"""Tests of the split recorder: one writer thread, complete bags per split, nothing dropped, kill-safe."""

from __future__ import annotations

import array
import itertools
import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
from rclpy.serialization import serialize_message

from brake_bench.bag import bag_paths, read_messages
from brake_bench.errors import BenchError
from brake_bench.recording.splitter import SplitInfo, SplitRecorder
from brake_bench_msgs.msg import SignalChunk
from brake_bench_ros.testing import wait_until

CHUNK = 'brake_bench_msgs/msg/SignalChunk'


def _chunk(index: int, n: int = 1000) -> bytes:
    msg = SignalChunk(channel='audio', unit='Pa', sample_rate_hz=20000.0, first_sample_index=index)
    msg.data = array.array('f', np.full(n, 0.5, dtype=np.float32).tobytes())
    return serialize_message(msg)


class FakeClock:
    """A monotonic clock the test advances by hand."""

    def __init__(self) -> None:
        self.t = 0.0

    def __call__(self) -> float:
        """The current fake time [s]."""
        return self.t


def test_every_message_is_written_in_order_across_splits(tmp_path: Path) -> None:
    """Messages split over several bags read back complete: no sample-index gap, none lost or duplicated."""
    clock = FakeClock()
    seen: list[SplitInfo] = []
    rec = SplitRecorder(tmp_path / 'rec', split_s=1.0, clock=clock, on_split=seen.append, metadata={'run_id': 'r1'})
    for i in range(300):
        rec.put('/bench/audio', CHUNK, 1_000_000 * i, _chunk(1000 * i))
        if i % 100 == 99:
            wait_until(lambda: rec.queue_depth == 0, 30.0, 'the writer to catch up')  # then wall time passes
            clock.t += 1.5
    splits = rec.close()
    assert len(splits) >= 3
    assert seen == splits
    assert sum(s.messages for s in splits) == 300
    assert rec.stats.written == rec.stats.received == 300
    assert bag_paths(tmp_path / 'rec') == [tmp_path / 'rec']  # the recording is one bag
    assert [s.path for s in splits] == [tmp_path / 'rec' / f'rec_{i}.mcap' for i in range(len(splits))]
    indices = [m.msg.first_sample_index for m in read_messages(tmp_path / 'rec')]
    assert indices == [1000 * i for i in range(300)]
    # split spans are contiguous and ordered
    for a, b in itertools.pairwise(splits):
        assert a.last_ns < b.first_ns


def test_split_by_size(tmp_path: Path) -> None:
    """A byte limit starts a new split once the current one holds that much payload."""
    rec = SplitRecorder(tmp_path / 'rec', split_s=1e6, split_bytes=20_000)
    for i in range(20):
        rec.put('/bench/audio', CHUNK, i, _chunk(1000 * i))  # ~4 kB each
    splits = rec.close()
    assert len(splits) >= 3
    assert all(s.bytes <= 20_000 + 5_000 for s in splits)
    assert sum(s.messages for s in splits) == 20


def test_metadata_lists_every_split(tmp_path: Path) -> None:
    """The bag's metadata.yaml lists every split file with its span and count, and carries the custom_data."""
    import yaml

    clock = FakeClock()
    rec = SplitRecorder(tmp_path / 'rec', split_s=1.0, clock=clock, metadata={'brake_bench.recording': 'x'})
    rec.put('/bench/audio', CHUNK, 1, _chunk(0))
    wait_until(lambda: rec.queue_depth == 0, 30.0, 'the writer to catch up')
    clock.t = 2.0
    rec.put('/bench/audio', CHUNK, 2, _chunk(1000))
    splits = rec.close()
    assert len(splits) == 2
    meta = yaml.safe_load((tmp_path / 'rec' / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert meta['custom_data']['brake_bench.recording'] == 'x'
    assert meta['relative_file_paths'] == ['rec_0.mcap', 'rec_1.mcap']
    assert [(f['path'], f['message_count'], f['starting_time']['nanoseconds_since_epoch']) for f in meta['files']] == [
        ('rec_0.mcap', 1, 1),
        ('rec_1.mcap', 1, 2),
    ]
    assert meta['message_count'] == 2
    assert meta['starting_time']['nanoseconds_since_epoch'] == 1
    assert meta['duration']['nanoseconds'] == 1
    (topic,) = meta['topics_with_message_count']
    assert (topic['topic_metadata']['name'], topic['message_count']) == ('/bench/audio', 2)
    assert sorted(p.name for p in (tmp_path / 'rec').iterdir()) == ['metadata.yaml', 'rec_0.mcap', 'rec_1.mcap']


def test_refusals(tmp_path: Path) -> None:
    """Existing folders, bad split settings, unknown types and puts after close are refused clearly."""
    (tmp_path / 'exists').mkdir()
    with pytest.raises(BenchError, match='exists already'):
        SplitRecorder(tmp_path / 'exists')
    with pytest.raises(BenchError, match='split_s must be > 0 s, got 0'):
        SplitRecorder(tmp_path / 'a', split_s=0.0)
    rec = SplitRecorder(tmp_path / 'b')
    rec.put('/x', 'nope_msgs/msg/Nope', 1, b'\x00\x01\x00\x00')
    with pytest.raises(BenchError, match=r"the bag writer failed: .*'nope_msgs/msg/Nope' is not known"):
        rec.close()
    with pytest.raises(BenchError, match='recorder is closed'):
        rec.put('/bench/audio', CHUNK, 1, _chunk(0))


SCRIPT = textwrap.dedent("""
    import array, sys, time
    from pathlib import Path
    import numpy as np
    from rclpy.serialization import serialize_message
    from brake_bench.recording.splitter import SplitRecorder
    from brake_bench_msgs.msg import SignalChunk
    rec = SplitRecorder(Path(sys.argv[1]), split_s=0.3)
    i = 0
    while True:
        msg = SignalChunk(channel='audio', unit='Pa', sample_rate_hz=20000.0, first_sample_index=2000 * i)
        msg.data = array.array('f', np.zeros(2000, dtype=np.float32).tobytes())
        rec.put('/bench/audio', 'brake_bench_msgs/msg/SignalChunk', 100_000_000 * i, serialize_message(msg))
        i += 1
        if len(rec.splits) >= 3:
            print('SPLITS', flush=True)
        time.sleep(0.01)  # the writer process's pace (100 chunks/s) until it is killed
""")


def test_hard_kill_leaves_closed_splits_readable(tmp_path: Path) -> None:
    """A writer process killed with SIGKILL leaves every closed split readable with rosbags, gap-free."""
    out = tmp_path / 'rec'
    proc = subprocess.Popen(
        [sys.executable, '-c', SCRIPT, str(out)], stdout=subprocess.PIPE, text=True, env=os.environ.copy()
    )
    try:
        assert proc.stdout is not None
        line = proc.stdout.readline()
        assert line.strip() == 'SPLITS'
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    import yaml

    meta = yaml.safe_load((out / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert len(meta['relative_file_paths']) >= 3
    assert bag_paths(out) == [out]
    indices = [m.msg.first_sample_index for m in read_messages(out)]
    assert indices[0] == 0
    assert np.all(np.diff(indices) == 2000)


def test_independent_reader_sees_one_bag(tmp_path: Path) -> None:
    """Rosbags' AnyReader opens the recording folder as one bag: every split's messages in order, format version 9."""
    from rosbags.highlevel import AnyReader

    from brake_bench.bag import BagWriter, bench_typestore

    clock = FakeClock()
    rec = SplitRecorder(tmp_path / 'rec', split_s=1.0, clock=clock)
    for i in range(90):
        rec.put('/bench/audio', CHUNK, 1_000_000 * (i + 1), _chunk(1000 * i))
        if i % 30 == 29:
            wait_until(lambda: rec.queue_depth == 0, 30.0, 'the writer to catch up')
            clock.t += 1.5
    splits = rec.close()
    assert len(splits) == 3
    import yaml

    meta = yaml.safe_load((tmp_path / 'rec' / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    with BagWriter(tmp_path / 'single') as single:  # the format a single bag of the bench has
        single.add_topic('/bench/audio', CHUNK)
    single_meta = yaml.safe_load((tmp_path / 'single' / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert (meta['version'], meta['storage_identifier']) == (single_meta['version'], 'mcap') == (9, 'mcap')
    assert meta['relative_file_paths'] == [s.path.name for s in splits]
    with AnyReader([tmp_path / 'rec'], default_typestore=bench_typestore()) as reader:
        assert len(reader.readers) == 1
        assert reader.message_count == 90
        assert reader.start_time == 1_000_000
        assert reader.end_time == 90_000_000 + 1
        got = [reader.deserialize(raw, c.msgtype).first_sample_index for c, _, raw in reader.messages()]
    assert got == [1000 * i for i in range(90)]


def test_earlier_layout_still_reads(tmp_path: Path) -> None:
    """A recording of split_NNNNN/ bags (the earlier layout) still reads as one recording, in split order."""
    from brake_bench.bag import BagWriter

    out = tmp_path / 'old'
    out.mkdir()
    for k in range(3):
        with BagWriter(out / f'split_{k:05d}') as bag:
            bag.add_topic('/bench/audio', CHUNK)
            for i in range(5):
                bag.write('/bench/audio', 1_000 * (5 * k + i + 1), _chunk(1000 * (5 * k + i)))
    assert bag_paths(out) == [out / f'split_{k:05d}' for k in range(3)]
    assert [m.msg.first_sample_index for m in read_messages(out)] == [1000 * i for i in range(15)]
