"""Tests of the tonal peaks: frequency, level, dB(A), prominence, leakage and harmonics."""

from __future__ import annotations

import numpy as np
import pytest

from squeal_detector.aweighting import a_weighting_db
from squeal_detector.levels import SOUND_REFERENCE, reference_for_unit
from squeal_detector.peaks import PeakFinder, PeakTable
from squeal_detector.settings import DetectorSettings
from squeal_detector.stft import StftPlan
from squeal_detector.synthetic import Tone, synthesize

FS = 20000.0


def _loudest_per_frame(table: PeakTable, n_frames: int) -> np.ndarray:
    b = table.frame_slices(n_frames)
    assert np.all(np.diff(b) >= 1), 'every frame must hold a peak'
    return b[:-1]  # sorted loudest first within a frame


def _find(x: np.ndarray, settings: DetectorSettings | None = None) -> tuple[PeakTable, int]:
    s = settings or DetectorSettings()
    plan = StftPlan.build(s, FS)
    power = plan.power(x)
    return PeakFinder(plan, s, SOUND_REFERENCE).find(power), power.shape[0]


# Tones of known frequency in 1.3-9.5 kHz and known SPL in 60-100 dB, in broadband noise.
TONES = [
    (1300.0, 60.0, 45.0),
    (2417.3, 72.5, 50.0),
    (3412.7, 85.0, 55.0),
    (4325.9, 100.0, 60.0),
    (6804.4, 66.0, 50.0),
    (9500.0, 93.0, 60.0),
    (5003.1, 61.0, 50.0),
    (8123.6, 78.0, 45.0),
]


@pytest.mark.parametrize(('freq', 'spl', 'noise'), TONES)
def test_tone_in_noise_frequency_and_spl(freq: float, spl: float, noise: float) -> None:
    """Every frame finds the tone within 0.1 % in frequency and 0.5 dB in SPL."""
    x = synthesize(1.5, FS, [Tone(freq, spl)], noise_spl_db=noise, seed=int(freq))
    table, n = _find(x)
    top = _loudest_per_frame(table, n)
    f_err = np.abs(table.frequency_hz[top] - freq) / freq
    l_err = np.abs(table.level_db[top] - spl)
    assert f_err.max() < 1e-3
    assert l_err.max() < 0.5
    np.testing.assert_allclose(table.level_dba[top], table.level_db[top] + a_weighting_db(table.frequency_hz[top]))
    # Prominence: well above the threshold, and never above the peak bin's true SNR
    # (noise spread over FS/2 / 10 Hz = 1000 bins; the peak bin holds at most 1/1.36 of a Hamming tone).
    assert np.all(table.prominence_db[top] > 30.0)
    assert np.median(table.prominence_db[top]) < spl - (noise - 30.0) - 1.0


def test_prominence_over_noise_floor() -> None:
    """A 60 dB tone over noise of 20 dB per bin stands 37-39 dB above it (Hamming peak-bin loss 1.3-3.1 dB)."""
    x = synthesize(2.0, FS, [Tone(3412.7, 60.0)], noise_spl_db=50.0, seed=11)
    table, n = _find(x)
    top = _loudest_per_frame(table, n)
    assert np.median(table.prominence_db[top]) == pytest.approx(38.0, abs=1.5)


def test_overall_level_of_noise() -> None:
    """Overall SPL of white noise over 200 Hz-10 kHz is its total level less the missing 2 %."""
    x = synthesize(2.0, FS, [], noise_spl_db=80.0)
    table, _ = _find(x)
    expected = 80.0 + 10 * np.log10((10000.0 - 200.0) / 10000.0)
    assert np.median(table.overall_db) == pytest.approx(expected, abs=0.3)
    assert np.all(table.overall_dba < table.overall_db + 1.3)


def test_loud_tone_leakage_is_not_reported_as_tones() -> None:
    """A 100 dB tone in very quiet noise gives one peak per frame, not its Hamming side lobes."""
    x = synthesize(1.0, FS, [Tone(3412.7, 100.0)], noise_spl_db=0.0)
    table, n = _find(x)
    assert len(table) == n
    assert np.all(np.abs(table.frequency_hz - 3412.7) < 0.5)


def test_weaker_second_tone_is_kept() -> None:
    """A tone 30 dB under another, 300 Hz away, is a tone of its own."""
    x = synthesize(1.0, FS, [Tone(3400.0, 95.0), Tone(3700.0, 65.0)], noise_spl_db=20.0)
    table, n = _find(x)
    b = table.frame_slices(n)
    for i in range(n):
        freqs = np.sort(table.frequency_hz[b[i] : b[i + 1]])
        assert len(freqs) == 2
        np.testing.assert_allclose(freqs, [3400.0, 3700.0], atol=1.0)


def test_max_peaks_keeps_the_loudest() -> None:
    """With max_peaks=2, of four tones the two loudest are kept in each frame."""
    tones = [Tone(2000.0, 70.0), Tone(3000.0, 90.0), Tone(4000.0, 75.0), Tone(5000.0, 85.0)]
    x = synthesize(0.5, FS, tones, noise_spl_db=30.0)
    table, n = _find(x, DetectorSettings(max_peaks=2))
    assert len(table) == 2 * n
    assert set(np.round(table.frequency_hz, -2)) == {3000.0, 5000.0}


def test_harmonics_are_labelled_per_frame() -> None:
    """3400 Hz with 6800 and 10200 Hz: orders 1, 2, 3, fundamental 3400 Hz."""
    s = DetectorSettings(f_max_hz=10500.0)
    x = synthesize(0.5, 24000.0, [Tone(3400.0, 85.0), Tone(6800.0, 75.0), Tone(10200.0, 70.0)], noise_spl_db=30.0)
    plan = StftPlan.build(s, 24000.0)
    table = PeakFinder(plan, s, SOUND_REFERENCE).find(plan.power(x))
    by_order = {int(o): f for o, f in zip(table.harmonic_order, table.frequency_hz, strict=True)}
    assert by_order[1] == pytest.approx(3400.0, abs=1.0)
    assert by_order[2] == pytest.approx(6800.0, abs=1.0)
    assert by_order[3] == pytest.approx(10200.0, abs=1.0)
    np.testing.assert_allclose(table.fundamental_hz, 3400.0, atol=1.0)


def test_unrelated_tones_are_not_harmonics() -> None:
    """3400 and 7100 Hz (ratio 2.09) are two fundamentals."""
    x = synthesize(0.5, FS, [Tone(3400.0, 85.0), Tone(7100.0, 80.0)], noise_spl_db=30.0)
    table, _ = _find(x)
    assert np.all(table.harmonic_order == 1)


def test_vibration_levels_have_no_a_weighting() -> None:
    """An accelerometer tone of 10 m/s^2 RMS is 20 dB re 1 m/s^2 and 140 dB re 1 um/s^2; dB(A) is NaN."""
    x = synthesize(0.5, FS, [Tone(3400.0, 20.0, reference=1.0)], noise_spl_db=-20.0, noise_reference=1.0)
    s = DetectorSettings()
    plan = StftPlan.build(s, FS)
    power = plan.power(x)
    t1 = PeakFinder(plan, s, reference_for_unit('m/s^2', 1.0)).find(power)
    t2 = PeakFinder(plan, s, reference_for_unit('m/s^2', 1e-6)).find(power)
    assert np.all(np.isnan(t1.level_dba))
    assert np.all(np.isnan(t1.overall_dba))
    np.testing.assert_allclose(t1.level_db, 20.0, atol=0.2)
    np.testing.assert_allclose(t2.level_db, 140.0, atol=0.2)
