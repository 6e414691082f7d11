"""The squeal_detector node as a real process over DDS reports the events the offline core finds."""

from __future__ import annotations

import time

import numpy as np
import pytest

from squeal_detector.detector import Chunk, detect
from squeal_detector.operating_point import OperatingPoint
from squeal_detector.synthetic import Tone, synthesize

pytestmark = pytest.mark.dds

FS = 20000.0
T0 = 1000.0  # stamp of the first sample [s]
CHUNK = 400  # 20 ms


def _chunks(channel: str, unit: str, x: np.ndarray, skip: tuple[float, float] | None = None) -> list[Chunk]:
    out = []
    for i in range(0, len(x), CHUNK):
        t = T0 + i / FS
        if skip is not None and skip[0] <= t - T0 < skip[1]:
            continue  # dropped chunks: the index jumps
        out.append(Chunk(channel, unit, FS, i, t, x[i : i + CHUNK].astype(np.float32), 0.0))
    return out


def _scenario() -> tuple[list[Chunk], list[tuple[float, OperatingPoint]]]:
    """4 s: a 3400 Hz squeal with its 2nd harmonic, a second tone, a drop of 1.0 s, NaN samples; accelerometer."""
    audio = synthesize(
        5.0,
        FS,
        [Tone(3400.0, 85.0, 0.3, 1.6), Tone(6800.0, 76.0, 0.3, 1.6), Tone(2450.0, 80.0, 0.8, 4.5)],
        noise_spl_db=45.0,
        seed=1,
    )
    audio[int(3.0 * FS) : int(3.1 * FS)] = np.nan
    accel = synthesize(
        5.0, FS, [Tone(3400.0, 50.0, 0.3, 1.6, reference=1.0)], noise_spl_db=0.0, noise_reference=1.0, seed=2
    )
    chunks = _chunks('audio', 'Pa', audio, skip=(2.0, 2.2)) + _chunks('vibration', 'm/s^2', accel)
    chunks.sort(key=lambda c: (c.stamp_s, c.channel))
    ops = [(T0 + t, OperatingPoint(2.0 + t, 45.0, 35.0)) for t in np.arange(0.0, 5.0, 0.05)]
    return chunks, ops


def _chunk_msg(c: Chunk):
    import array

    from brake_bench_msgs.msg import SignalChunk
    from squeal_detector.nodes.detector import to_time

    msg = SignalChunk()
    msg.header.stamp = to_time(c.stamp_s)
    msg.channel = c.channel
    msg.unit = c.unit
    msg.sample_rate_hz = c.sample_rate_hz
    msg.first_sample_index = c.first_sample_index
    msg.full_scale = c.full_scale
    msg.data = array.array('f', np.asarray(c.data, dtype=np.float32).tobytes())
    return msg


def test_node_reports_the_offline_events(ros, nodes) -> None:
    """Chunks published over DDS: the node's ENDED events equal the offline detection of the same chunks."""
    from brake_bench_msgs.msg import OperatingPoint as OperatingPointMsg
    from brake_bench_msgs.msg import SignalChunk, SpectrumPeaks, SquealEvent
    from brake_bench_ros import QOS_EVENTS, QOS_SIGNAL, Topics
    from squeal_detector.nodes.detector import from_time, to_time

    chunks, ops = _scenario()
    expected = detect(chunks, operating_points=ops).events
    assert {round(e.frequency_hz, -1) for e in expected} >= {3400.0, 6800.0, 2450.0}

    proc = nodes.start('squeal_detector.nodes.detector', 'squeal_detector', params={'ongoing_period_s': 0.25})
    ros.wait_for_subscriber(Topics.AUDIO, timeout=30.0)
    ros.wait_for_subscriber(Topics.OPERATING_POINT, timeout=30.0)
    events = ros.subscribe(Topics.EVENTS, SquealEvent, QOS_EVENTS)
    peaks = ros.subscribe(Topics.PEAKS, SpectrumPeaks, QOS_EVENTS)
    # Discovery done both ways before the first chunk: no chunk, peak or event can be lost to it.
    events.wait_matched(1, timeout=30.0)
    peaks.wait_matched(1, timeout=30.0)
    ros.wait_publisher_matched(Topics.AUDIO, SignalChunk, QOS_SIGNAL, timeout=30.0)
    ros.wait_publisher_matched(Topics.VIBRATION, SignalChunk, QOS_SIGNAL, timeout=30.0)
    ros.wait_publisher_matched(Topics.OPERATING_POINT, OperatingPointMsg, QOS_EVENTS, timeout=30.0)
    op_iter = iter(ops)
    next_op = next(op_iter, None)
    for c in chunks:
        while next_op is not None and next_op[0] <= c.stamp_s:
            t, op = next_op
            m = OperatingPointMsg(
                pressure_bar=op.pressure_bar, speed_rpm=op.speed_rpm, disc_temperature_c=op.disc_temperature_c
            )
            m.header.stamp = to_time(t)
            ros.publish(Topics.OPERATING_POINT, m, QOS_EVENTS)
            next_op = next(op_iter, None)
        ros.publish(Topics.AUDIO if c.channel == 'audio' else Topics.VIBRATION, _chunk_msg(c), QOS_SIGNAL)
        time.sleep(0.004)  # the pace under test: a live stream's, not a burst that overruns the queue
    # The last tone ends at 4.5 s, before the data does: every event ends without a shutdown.
    got = events.wait_for(lambda ms: sum(m.state == SquealEvent.STATE_ENDED for m in ms) >= len(expected), 60.0)
    ended = sorted(
        (m for m in got if m.state == SquealEvent.STATE_ENDED), key=lambda m: (from_time(m.start), m.frequency_hz)
    )
    assert len(ended) == len(expected)
    for m, e in zip(ended, expected, strict=True):
        assert m.channel == e.channel
        assert from_time(m.start) == pytest.approx(e.start_s, abs=1e-6)
        assert from_time(m.end) == pytest.approx(e.end_s, abs=1e-6)
        assert m.frequency_hz == pytest.approx(e.frequency_hz, rel=1e-6)
        assert m.peak_spl_db == pytest.approx(e.peak_spl_db, abs=1e-3)
        assert m.harmonic_order == e.harmonic_order
        assert m.confirmed == e.confirmed
        assert m.operating_point.pressure_bar == pytest.approx(e.operating_point.pressure_bar)
    # The whole life of each event was published: onset first, ended last, one id.
    for m in ended:
        life = [x for x in got if x.event_id == m.event_id]
        assert life[0].state == SquealEvent.STATE_ONSET
        assert life[-1].state == SquealEvent.STATE_ENDED
    # 3400 Hz is on both channels (confirmed); its 2nd harmonic is labelled.
    audio = [m for m in ended if m.channel == 'audio']
    squeal = next(m for m in audio if abs(m.frequency_hz - 3400.0) < 5.0)
    assert squeal.confirmed
    assert next(m for m in audio if abs(m.frequency_hz - 6800.0) < 5.0).harmonic_order == 2
    # Peaks: one message per frame, the drop and the NaN block flagged.
    n_frames = detect(chunks).frames
    msgs = peaks.wait_for(n_frames, 30.0)
    assert len(msgs) == n_frames
    qualities = {m.quality for m in msgs if m.channel == 'audio'}
    assert {SpectrumPeaks.QUALITY_GAP, SpectrumPeaks.QUALITY_NAN} <= qualities
    assert all(np.isnan(m.overall_dba) for m in msgs if m.channel == 'vibration')
    assert proc.stop(10.0) == 0


def test_node_restarts_on_a_new_rate_ends_events_when_samples_stop_and_counts_bad_chunks(ros, nodes) -> None:
    """20 kHz then 48 kHz: the first squeal ends at the switch, the STFT restarts, the second is found.

    The 48 kHz squeal still sounding when the samples stop is ENDED after idle_end_s; a chunk in volts is refused.
    """
    from diagnostic_msgs.msg import DiagnosticArray

    from brake_bench_msgs.msg import SignalChunk, SpectrumPeaks, SquealEvent
    from brake_bench_ros import QOS_EVENTS, QOS_SIGNAL, Topics
    from squeal_detector.nodes.detector import from_time

    x = synthesize(2.0, FS, [Tone(3400.0, 85.0, 0.5, 5.0)], noise_spl_db=45.0, seed=3)
    fs2 = 48000.0
    y = synthesize(1.5, fs2, [Tone(12000.0, 85.0, 0.3, 5.0)], noise_spl_db=45.0, seed=4)
    t1 = T0 + 2.0
    chunks = _chunks('audio', 'Pa', x)
    chunks += [
        Chunk('audio', 'Pa', fs2, i, t1 + i / fs2, y[i : i + 960].astype(np.float32), 0.0)
        for i in range(0, len(y), 960)
    ]
    bad = Chunk('audio', 'V', fs2, len(y), t1 + len(y) / fs2, np.zeros(960, dtype=np.float32), 0.0)
    nodes.start('squeal_detector.nodes.detector', 'squeal_detector', params={'idle_end_s': 1.0})
    ros.wait_for_subscriber(Topics.AUDIO, timeout=30.0)
    events = ros.subscribe(Topics.EVENTS, SquealEvent, QOS_EVENTS)
    peaks = ros.subscribe(Topics.PEAKS, SpectrumPeaks, QOS_EVENTS)
    diagnostics = ros.subscribe(Topics.DIAGNOSTICS, DiagnosticArray, QOS_EVENTS)
    ros.wait_for_topic(Topics.EVENTS)
    for collector in (events, peaks, diagnostics):
        collector.wait_matched(1, timeout=30.0)
    ros.wait_publisher_matched(Topics.AUDIO, SignalChunk, QOS_SIGNAL, timeout=30.0)
    for c in [*chunks, bad]:
        ros.publish(Topics.AUDIO, _chunk_msg(c), QOS_SIGNAL)
        time.sleep(0.004)  # the pace under test: a live stream's, not a burst that overruns the queue
    got = events.wait_for(lambda ms: sum(m.state == SquealEvent.STATE_ENDED for m in ms) >= 2, 30.0)
    first, second = sorted((m for m in got if m.state == SquealEvent.STATE_ENDED), key=lambda m: from_time(m.start))
    assert first.frequency_hz == pytest.approx(3400.0, rel=1e-3)
    assert from_time(first.start) - T0 == pytest.approx(0.5, abs=0.03)
    assert from_time(first.end) - T0 == pytest.approx(2.0 - 0.05, abs=0.06)  # its last frame before the switch
    assert second.frequency_hz == pytest.approx(12000.0, rel=1e-3)
    assert from_time(second.start) - t1 == pytest.approx(0.3, abs=0.03)
    assert from_time(second.end) - t1 == pytest.approx(1.5 - 0.05, abs=0.06)
    # Peaks above the 10 kHz Nyquist frequency of 20 kHz come only from the restarted 48 kHz STFT.
    peaks.wait_for(
        lambda ms: any(from_time(m.header.stamp) > t1 and any(f > 11000.0 for f in m.frequencies_hz) for m in ms), 10.0
    )

    def restarted_and_refused(ms: list) -> bool:
        for m in ms:
            for st in m.status:
                if st.name == 'squeal_detector: input':
                    v = {kv.key: kv.value for kv in st.values}
                    if v.get('bad_chunks') == '1' and v.get('audio.stft_restarts') == '1':
                        return v.get('audio.sample_rate_hz') == '48000' and "'V'" in st.message
        return False

    diagnostics.wait_for(restarted_and_refused, 10.0)


def test_bad_parameter_exits_2_naming_it() -> None:
    """A refused setting ends the node at start-up with exit code 2 and one line naming field and value."""
    import os
    import subprocess
    import sys

    proc = subprocess.run(
        [sys.executable, '-m', 'squeal_detector.nodes.detector', '--ros-args', '-p', 'overlap:=1.5'],
        capture_output=True,
        text=True,
        timeout=120,
        env=dict(os.environ),
        check=False,
    )
    assert proc.returncode == 2, proc.stderr
    assert 'squeal_detector: overlap must be in [0, 1), got 1.5' in proc.stderr
    assert 'Traceback' not in proc.stderr
