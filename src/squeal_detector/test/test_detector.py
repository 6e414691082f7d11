"""Tests of the multi-channel detector: confirmation, operating point, restarts, gaps, NaN and clipping."""

from __future__ import annotations

import numpy as np
import pytest

from squeal_detector.detector import Chunk, Detector, detect
from squeal_detector.events import EventState
from squeal_detector.operating_point import OperatingPoint
from squeal_detector.synthetic import Tone, synthesize

FS = 20000.0


def _chunks(
    channel: str,
    unit: str,
    x: np.ndarray,
    fs: float = FS,
    size: int = 400,
    t0: float = 0.0,
    i0: int = 0,
    full_scale: float = 0.0,
) -> list[Chunk]:
    return [Chunk(channel, unit, fs, i0 + i, t0 + i / fs, x[i : i + size], full_scale) for i in range(0, len(x), size)]


def _interleave(*streams: list[Chunk]) -> list[Chunk]:
    return sorted((c for s in streams for c in s), key=lambda c: c.stamp_s)


def _mic_and_accel(mic_hz: float, accel_hz: float) -> list[Chunk]:
    mic = synthesize(3.0, FS, [Tone(mic_hz, 85.0, 0.5, 2.5)], noise_spl_db=45.0, seed=1)
    acc = synthesize(
        3.0, FS, [Tone(accel_hz, 50.0, 0.5, 2.5, reference=1.0)], noise_spl_db=0.0, noise_reference=1.0, seed=2
    )
    return _interleave(_chunks('audio', 'Pa', mic), _chunks('vibration', 'm/s^2', acc))


def test_microphone_and_accelerometer_agreeing_confirm_the_event() -> None:
    """The same tone on both channels: both events confirmed."""
    events = detect(_mic_and_accel(3400.0, 3400.0)).events
    assert {e.channel for e in events} == {'audio', 'vibration'}
    assert all(e.confirmed for e in events)


def test_channels_disagreeing_do_not_confirm() -> None:
    """Microphone at 3400 Hz, accelerometer at 4300 Hz: nothing confirmed."""
    events = detect(_mic_and_accel(3400.0, 4300.0)).events
    assert len(events) == 2
    assert not any(e.confirmed for e in events)


def test_event_carries_operating_point_at_its_peak() -> None:
    """The operating point at the peak frame (sample and hold) is the event's."""
    x = synthesize(3.0, FS, [Tone(3400.0, 75.0, 0.5, 2.5), Tone(3400.0, 85.0, 1.5, 1.7)], noise_spl_db=40.0)
    ops = [(t, OperatingPoint(3.0 + t, 45.0, 35.0)) for t in np.arange(0.0, 3.0, 0.05)]
    (e,) = detect(_chunks('audio', 'Pa', x), operating_points=ops).events
    assert 1.5 <= e.peak_time_s <= 1.7
    assert e.operating_point.pressure_bar == pytest.approx(3.0 + e.peak_time_s, abs=0.051)
    assert e.operating_point.speed_rpm == 45.0


def test_ended_event_waits_for_the_operating_point_of_its_peak() -> None:
    """Operating points arriving 1 s behind the audio (their own topic, live): ENDED waits, same point as offline."""
    x = synthesize(3.0, FS, [Tone(3400.0, 75.0, 0.5, 2.5), Tone(3400.0, 85.0, 2.2, 2.4)], noise_spl_db=40.0)
    ops = [(t, OperatingPoint(3.0 + t, 45.0, 35.0)) for t in np.arange(0.0, 3.0, 0.05)]
    (reference,) = detect(_chunks('audio', 'Pa', x), operating_points=ops).events
    det = Detector()
    pending = list(ops)
    ended = []
    for c in _chunks('audio', 'Pa', x):
        while pending and pending[0][0] <= c.stamp_s - 1.0:
            det.add_operating_point(*pending.pop(0))
        ended += [u.event for u in det.feed(c).updates if u.state is EventState.ENDED]
    assert ended == []  # the tone ended at 2.5 s; the point of its peak (2.2-2.4 s) is not in
    for t, op in pending:
        det.add_operating_point(t, op)
    ended += [u.event for u in det.finish() if u.state is EventState.ENDED]
    (e,) = ended
    assert e.operating_point == reference.operating_point
    assert e.operating_point.pressure_bar == pytest.approx(3.0 + e.peak_time_s, abs=0.051)


def test_ended_event_without_operating_points_is_not_held() -> None:
    """A file with no operating point at all (a WAV): ENDED comes as soon as the tone is over."""
    x = synthesize(3.0, FS, [Tone(3400.0, 80.0, 0.5, 2.0)], noise_spl_db=40.0)
    det = Detector()
    ended = [u for c in _chunks('audio', 'Pa', x) for u in det.feed(c).updates if u.state is EventState.ENDED]
    assert len(ended) == 1


def test_updates_onset_ongoing_ended_share_one_id() -> None:
    """One tone: ONSET once, ONGOING updates, ENDED once, all with the same event id."""
    x = synthesize(3.0, FS, [Tone(3400.0, 80.0, 0.5, 2.0)], noise_spl_db=40.0)
    det = Detector()
    updates = [u for c in _chunks('audio', 'Pa', x) for u in det.feed(c).updates] + det.finish()
    states = [u.state for u in updates]
    assert states.count(EventState.ONSET) == 1
    assert states.count(EventState.ENDED) == 1
    assert states.count(EventState.ONGOING) > 10
    assert states[0] is EventState.ONSET
    assert states[-1] is EventState.ENDED
    assert len({u.event.event_id for u in updates}) == 1
    onset = updates[0]
    assert onset.time_s - onset.event.start_s < 0.25  # the onset is reported soon after it happens


def test_sample_rate_change_restarts_cleanly() -> None:
    """20 kHz then 48 kHz: the event at 20 kHz ends at the switch, the one at 48 kHz is found too."""
    a = synthesize(2.0, FS, [Tone(3400.0, 80.0, 0.5, 2.0)], noise_spl_db=40.0)
    b = synthesize(2.0, 48000.0, [Tone(12000.0, 85.0, 0.5, 1.5)], noise_spl_db=40.0)
    det = Detector()
    chunks = _chunks('audio', 'Pa', a) + _chunks('audio', 'Pa', b, fs=48000.0, t0=2.0)
    events = detect(chunks).events
    assert len(events) == 2
    assert events[0].frequency_hz == pytest.approx(3400.0, rel=1e-3)
    assert events[0].end_s <= 2.0
    assert events[1].frequency_hz == pytest.approx(12000.0, rel=1e-3)
    assert events[1].start_s == pytest.approx(2.5, abs=0.02)
    for c in chunks:
        det.feed(c)
    assert det.channels['audio'].restarts == 1
    assert det.channels['audio'].plan.sample_rate_hz == 48000.0


def test_dropped_chunks_split_nothing_short_and_invent_nothing() -> None:
    """A 50 ms drop inside a 2 s tone keeps one event; a 1 s drop makes two, with no frame inside the gap."""
    x = synthesize(4.0, FS, [Tone(3400.0, 80.0, 0.5, 3.5)], noise_spl_db=40.0)
    chunks = _chunks('audio', 'Pa', x)
    short = [c for c in chunks if not (1.5 <= c.stamp_s < 1.55)]
    long = [c for c in chunks if not (1.5 <= c.stamp_s < 2.5)]
    assert len(detect(short).events) == 1
    events = detect(long).events
    assert len(events) == 2
    assert events[0].end_s <= 1.5
    assert events[1].start_s >= 2.5


def test_nan_block_does_not_create_an_event_and_clipping_is_flagged() -> None:
    """NaN samples never start events; a clipped tone is still an event, marked clipped."""
    x = synthesize(3.0, FS, [Tone(3400.0, 80.0, 0.5, 2.5)], noise_spl_db=40.0)
    peak = float(np.max(np.abs(x)))
    (e,) = detect(_chunks('audio', 'Pa', x, full_scale=0.9 * peak)).events
    assert e.clipped
    (e2,) = detect(_chunks('audio', 'Pa', x, full_scale=2.0 * peak)).events
    assert not e2.clipped
    y = synthesize(3.0, FS, [], noise_spl_db=40.0)
    y[20000:40000] = np.nan
    det = Detector()
    results = [det.feed(c) for c in _chunks('audio', 'Pa', y)]
    assert detect(_chunks('audio', 'Pa', y)).events == []
    flagged = np.concatenate([r.frames.quality for r in results])
    assert np.count_nonzero(flagged == 1) >= 30


def test_bad_chunk_is_refused_and_changes_nothing() -> None:
    """A chunk in volts, or at 0 Hz, inside a squeal is refused by name; the event goes on as one event."""
    from squeal_detector.errors import DetectorError

    x = synthesize(3.0, FS, [Tone(3400.0, 80.0, 0.5, 2.5)], noise_spl_db=40.0)
    det = Detector()
    ended = []
    for i, c in enumerate(_chunks('audio', 'Pa', x)):
        if i == 75:
            with pytest.raises(DetectorError, match="'V'"):
                det.feed(Chunk('audio', 'V', FS, c.first_sample_index, c.stamp_s, c.data))
            with pytest.raises(DetectorError, match='sample_rate_hz'):
                det.feed(Chunk('audio', 'Pa', 0.0, c.first_sample_index, c.stamp_s, c.data))
        ended += [u for u in det.feed(c).updates if u.state is EventState.ENDED]
    ended += det.finish()
    assert len(ended) == 1
    assert det.channels['audio'].restarts == 0
    assert ended[0].event.start_s == pytest.approx(0.5, abs=0.03)
    assert ended[0].event.end_s == pytest.approx(2.5, abs=0.03)
