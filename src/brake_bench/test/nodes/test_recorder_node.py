"""The recorder node over real DDS: every message recorded, closed complete on SIGINT, readable after SIGKILL."""

from __future__ import annotations

import array
import signal
import time
from pathlib import Path

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray

from brake_bench.bag import read_messages, topics_in
from brake_bench.errors import BenchError
from brake_bench.recording.runlog import read_index
from brake_bench_msgs.msg import BenchStatus, SignalChunk
from brake_bench_ros.testing import Collector, wait_until

pytestmark = pytest.mark.dds

CHUNK_TYPE = 'brake_bench_msgs/msg/SignalChunk'


def _chunk(index: int, n: int = 2000) -> SignalChunk:
    msg = SignalChunk(channel='audio', unit='Pa', sample_rate_hz=20000.0, first_sample_index=index, full_scale=200.0)
    msg.data = array.array('f', np.sin(np.arange(index, index + n, dtype=np.float32)).tobytes())
    return msg


def _params(out: Path, split_s: float = 0.5) -> dict[str, object]:
    return {
        'output': str(out),
        'split_s': split_s,
        'topics': [f'/bench/audio={CHUNK_TYPE}', '/bench/status=brake_bench_msgs/msg/BenchStatus'],
        'topic_prefixes': ['/bench/'],
    }


def _publish_chunks(ros, start: int, count: int, n: int = 2000) -> None:
    for i in range(start, start + count):
        ros.publish('/bench/audio', _chunk(i * n, n))
        time.sleep(0.005)  # the pace under test: 200 chunks/s, 400,000 samples/s


def _written(msgs: list[DiagnosticArray]) -> list[int]:
    """messages_written of each writer report of the recorder, in arrival order."""
    out = []
    for report in msgs:
        for status in report.status:
            if status.name == 'bench_recorder: writer':
                out += [int(kv.value) for kv in status.values if kv.key == 'messages_written']
    return out


def _wait_written(diagnostics: Collector, count: int) -> None:
    """Until the recorder reports `count` messages written, and once more after that (its callbacks all ran)."""

    def settled(msgs: list[DiagnosticArray]) -> bool:
        written = _written(msgs)
        return any(w >= count for w in written[:-1])

    diagnostics.wait_for(settled, timeout=60.0)


def _closed_messages(out: Path) -> int:
    """Messages in the recording's closed splits, as its index lists them (0 before the first split closes)."""
    try:
        return sum(s['messages'] for s in read_index(out)['splits'])
    except BenchError:
        return 0


@pytest.mark.parametrize('stop_signal', [signal.SIGINT, signal.SIGTERM])
def test_recorder_records_every_chunk_and_closes_on_signal(
    ros,
    nodes,
    tmp_path: Path,
    stop_signal: int,
) -> None:
    """1000 chunks of 2000 samples, sent quickly: all in the bag, in order, gap-free; closed on SIGINT/SIGTERM."""
    out = tmp_path / 'rec'
    proc = nodes.start('brake_bench.nodes.recorder', 'bench_recorder', params=_params(out))
    diagnostics = ros.subscribe('/diagnostics', DiagnosticArray)
    ros.wait_publisher_matched('/bench/audio', SignalChunk)
    ros.wait_publisher_matched('/bench/status', BenchStatus, subscribers=2)  # recorded, and read for the run log
    ros.publish('/bench/audio', _chunk(0))
    status = BenchStatus(
        state=BenchStatus.STATE_HOLDING, state_name='HOLDING', run_id='r1', matrix_name='m', step_index=0, step_count=2
    )
    status.header.stamp.sec = 5
    ros.publish('/bench/status', status)
    _publish_chunks(ros, 1, 1000)
    status2 = BenchStatus(
        state=BenchStatus.STATE_DONE,
        state_name='DONE',
        run_id='r1',
        matrix_name='m',
        step_index=0,
        step_count=2,
        message='done',
    )
    status2.header.stamp.sec = 6
    ros.publish('/bench/status', status2)
    _wait_written(diagnostics, 1 + 1000 + 2)
    proc.signal(stop_signal)
    assert proc.popen.wait(timeout=20) == 0
    assert topics_in(out)['/bench/audio'] == CHUNK_TYPE
    indices = [m.msg.first_sample_index for m in read_messages(out, ['/bench/audio'])]
    assert indices[-1] == 1000 * 2000
    tail = [i for i in indices if i >= 2000]
    assert tail == [2000 * i for i in range(1, 1001)]
    index = read_index(out)
    assert index['complete'] is True
    assert len(index['splits']) >= 2
    assert index['steps'][0]['run_id'] == 'r1'
    assert index['steps'][0]['outcome'] == 'DONE: done'


def test_recorder_killed_hard_leaves_a_readable_recording(ros, nodes, tmp_path: Path) -> None:
    """After SIGKILL every closed split reads with rosbags; what was lost is at most the open split."""
    out = tmp_path / 'rec'
    proc = nodes.start('brake_bench.nodes.recorder', 'bench_recorder', params=_params(out, split_s=0.5))
    ros.wait_publisher_matched('/bench/audio', SignalChunk)
    ros.publish('/bench/audio', _chunk(0))
    _publish_chunks(ros, 1, 400)
    wait_until(lambda: _closed_messages(out) >= 401, 60.0, 'the 401 chunks in closed splits')
    _publish_chunks(ros, 401, 20)  # these go into the split open at the kill
    nodes.kill(proc)
    assert proc.returncode == -signal.SIGKILL
    indices = [m.msg.first_sample_index for m in read_messages(out, ['/bench/audio'])]
    tail = [i for i in indices if i >= 2000]
    assert tail[:400] == [2000 * i for i in range(1, 401)]
    assert np.all(np.diff(tail) == 2000)
    index = read_index(out)
    assert index['complete'] is False
