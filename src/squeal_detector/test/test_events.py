"""Tests of squeal events on synthetic signals with known answers (SAE J2521 criterion)."""

from __future__ import annotations

import numpy as np
import pytest

from squeal_detector.detector import Chunk, detect, detect_samples
from squeal_detector.settings import DetectorSettings
from squeal_detector.stft import StftPlan
from squeal_detector.synthetic import Tone, synthesize

FS = 20000.0
HOP_S = StftPlan.build(DetectorSettings(), FS).hop_s


def test_one_tone_one_event_with_its_numbers() -> None:
    """An 80 dB tone at 3412.3 Hz from 1.0 to 3.0 s: one event, onset and offset within one hop."""
    x = synthesize(4.0, FS, [Tone(3412.3, 80.0, 1.0, 3.0)], noise_spl_db=50.0)
    events = detect_samples(x, FS).events
    assert len(events) == 1
    e = events[0]
    assert abs(e.start_s - 1.0) <= HOP_S
    assert abs(e.end_s - 3.0) <= HOP_S
    assert e.frequency_hz == pytest.approx(3412.3, rel=1e-3)
    assert e.peak_spl_db == pytest.approx(80.0, abs=0.5)
    assert e.peak_spl_dba == pytest.approx(80.0 + 1.16, abs=0.5)
    assert e.harmonic_order == 1
    assert e.is_squeal
    assert e.prominence_db > 30.0
    assert not e.confirmed  # no accelerometer
    assert not e.operating_point.known


@pytest.mark.parametrize(('start', 'end', 'spl'), [(0.5, 1.2, 75.0), (1.73, 3.31, 95.0), (2.0, 2.4, 71.5)])
def test_onset_and_offset_within_one_hop(start: float, end: float, spl: float) -> None:
    """Abrupt tones, loud or near the threshold, start and end within one hop of the truth."""
    x = synthesize(4.0, FS, [Tone(2800.0, spl, start, end)], noise_spl_db=45.0, seed=2)
    (e,) = detect_samples(x, FS).events
    assert abs(e.start_s - start) <= HOP_S
    assert abs(e.end_s - end) <= HOP_S


def test_noise_alone_gives_no_event() -> None:
    """Loud broadband noise (90 dB overall) has no tone: no event."""
    x = synthesize(5.0, FS, [], noise_spl_db=90.0, seed=3)
    assert detect_samples(x, FS).events == []


@pytest.mark.parametrize(('freq', 'spl'), [(3400.0, 68.0), (1500.0, 69.0), (9000.0, 70.5), (800.0, 80.0)])
def test_tones_below_70_dba_or_out_of_band_give_no_event(freq: float, spl: float) -> None:
    """68 dB at 3.4 kHz (69.2 dB(A)), 69 dB at 1.5 kHz (69.9 dB(A)), 70.5 dB at 9 kHz (69.2 dB(A)), 800 Hz."""
    x = synthesize(3.0, FS, [Tone(freq, spl, 0.5, 2.5)], noise_spl_db=40.0, seed=4)
    assert detect_samples(x, FS).events == []


def test_threshold_is_configurable() -> None:
    """The same 68 dB tone is an event at a 65 dB(A) onset level."""
    x = synthesize(3.0, FS, [Tone(3400.0, 68.0, 0.5, 2.5)], noise_spl_db=40.0, seed=4)
    assert len(detect_samples(x, FS, settings=DetectorSettings(onset_level_dba=65.0)).events) == 1


def test_too_short_tone_is_not_an_event() -> None:
    """A 50 ms burst is shorter than the 0.1 s minimum; a 0.3 s one counts."""
    short = synthesize(2.0, FS, [Tone(3400.0, 85.0, 1.0, 1.05)], noise_spl_db=40.0)
    longer = synthesize(2.0, FS, [Tone(3400.0, 85.0, 1.0, 1.3)], noise_spl_db=40.0)
    assert detect_samples(short, FS).events == []
    assert len(detect_samples(longer, FS).events) == 1


def test_hysteresis_keeps_a_dipping_tone_one_event() -> None:
    """A tone at 75 dB(A) that dips to 68 dB(A) (above 70 - 5) for 1 s stays one event."""
    tones = [Tone(3400.0, 74.0, 0.5, 1.5), Tone(3400.0, 67.0, 1.5, 2.5), Tone(3400.0, 74.0, 2.5, 3.5)]
    x = synthesize(4.0, FS, tones, noise_spl_db=40.0)
    events = detect_samples(x, FS).events
    assert len(events) == 1
    assert abs(events[0].start_s - 0.5) <= HOP_S
    assert abs(events[0].end_s - 3.5) <= HOP_S


def test_two_simultaneous_tones_two_events() -> None:
    """3400 Hz and 2450 Hz overlapping in time (VDA 303 style) are two squeals."""
    x = synthesize(5.0, FS, [Tone(3400.0, 80.0, 1.0, 3.0), Tone(2450.0, 78.0, 1.5, 3.5)], noise_spl_db=45.0)
    events = detect_samples(x, FS).events
    assert len(events) == 2
    by_f = sorted(events, key=lambda e: e.frequency_hz)
    assert by_f[0].frequency_hz == pytest.approx(2450.0, rel=1e-3)
    assert by_f[1].frequency_hz == pytest.approx(3400.0, rel=1e-3)
    assert abs(by_f[0].start_s - 1.5) <= HOP_S
    assert abs(by_f[1].end_s - 3.0) <= HOP_S
    assert all(e.is_squeal for e in events)


def test_tone_with_second_harmonic_is_one_squeal_with_labelled_harmonic() -> None:
    """3400 Hz + 6800 Hz: one squeal (order 1) and one event labelled 2nd harmonic of 3400 Hz."""
    x = synthesize(4.0, FS, [Tone(3400.0, 85.0, 1.0, 3.0), Tone(6800.0, 76.0, 1.0, 3.0)], noise_spl_db=45.0)
    events = detect_samples(x, FS).events
    squeals = [e for e in events if e.is_squeal]
    harmonics = [e for e in events if not e.is_squeal]
    assert len(squeals) == 1
    assert len(harmonics) == 1
    assert squeals[0].frequency_hz == pytest.approx(3400.0, rel=1e-3)
    assert harmonics[0].harmonic_order == 2
    assert harmonics[0].fundamental_hz == pytest.approx(3400.0, rel=1e-3)
    assert harmonics[0].frequency_hz == pytest.approx(6800.0, rel=1e-3)


def test_drifting_tone_is_one_event() -> None:
    """A tone drifting 3600 -> 3400 Hz over 10 s (thesis Fig. 5.4, section 7) is one event spanning both."""
    x = synthesize(12.0, FS, [Tone(3600.0, 82.0, 1.0, 11.0, drift_to_hz=3400.0)], noise_spl_db=45.0)
    events = detect_samples(x, FS).events
    assert len(events) == 1
    e = events[0]
    assert e.frequency_min_hz == pytest.approx(3400.0, abs=5.0)
    assert e.frequency_max_hz == pytest.approx(3600.0, abs=5.0)
    assert abs(e.start_s - 1.0) <= HOP_S
    assert abs(e.end_s - 11.0) <= HOP_S


def test_events_do_not_depend_on_chunk_size() -> None:
    """Live-sized chunks (20 ms) give the same events as one block."""
    x = synthesize(4.0, FS, [Tone(3400.0, 85.0, 1.0, 3.0), Tone(2450.0, 80.0, 0.7, 2.0)], noise_spl_db=45.0)
    whole = detect_samples(x, FS).events
    chunks = [Chunk('audio', 'Pa', FS, i, i / FS, x[i : i + 400]) for i in range(0, len(x), 400)]
    parts = detect(chunks).events
    assert len(parts) == len(whole) == 2
    for a, b in zip(whole, parts, strict=True):
        assert a.start_s == pytest.approx(b.start_s)
        assert a.end_s == pytest.approx(b.end_s)
        assert a.frequency_hz == pytest.approx(b.frequency_hz)
        assert a.peak_spl_dba == pytest.approx(b.peak_spl_dba)


def test_vibration_events_use_the_vibration_threshold() -> None:
    """An accelerometer tone of 50 dB re 1 m/s^2 is an event (threshold 40 dB); 30 dB is not; no dB(A)."""
    loud = synthesize(3.0, FS, [Tone(3400.0, 50.0, 0.5, 2.5, reference=1.0)], noise_spl_db=0.0, noise_reference=1.0)
    quiet = synthesize(3.0, FS, [Tone(3400.0, 30.0, 0.5, 2.5, reference=1.0)], noise_spl_db=0.0, noise_reference=1.0)
    (e,) = detect_samples(loud, FS, channel='vibration', unit='m/s^2').events
    assert e.peak_spl_db == pytest.approx(50.0, abs=0.5)
    assert np.isnan(e.peak_spl_dba)
    assert detect_samples(quiet, FS, channel='vibration', unit='m/s^2').events == []
