"""Audio files the detector cannot analyse are refused with the reason; a truncated WAV is named truncated.

Before, each of these became a silent brake application with exit code 0 (issue 13, Found 8).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from squeal_detector.errors import DetectorError
from squeal_detector.offline.audiofile import MAX_PLAUSIBLE_PA, analyze_audio_file, wav_truncation, write_audio_file
from squeal_detector.synthetic import Tone, synthesize

FS = 20000.0


def test_a_file_shorter_than_one_stft_window_is_refused(tmp_path: Path) -> None:
    path = tmp_path / 'short.wav'
    write_audio_file(path, np.zeros(round(0.05 * FS)), FS)
    with pytest.raises(DetectorError) as info:
        analyze_audio_file(path)
    assert str(info.value) == (
        f'{path}: too short to analyse: 1000 samples (0.050 s) is less than one STFT window of '
        'window_length_s = 0.1 s (2000 samples)'
    )


def test_a_file_without_a_finite_sample_is_refused(tmp_path: Path) -> None:
    path = tmp_path / 'nan.wav'
    write_audio_file(path, np.full(round(1.0 * FS), np.nan), FS)
    with pytest.raises(DetectorError, match=r"nan\.wav: channel 'audio' has no finite sample \(20000 samples"):
        analyze_audio_file(path)


def test_a_squeal_band_above_nyquist_is_refused(tmp_path: Path) -> None:
    path = tmp_path / 'slow.wav'
    write_audio_file(path, np.zeros(2000), 2000.0)
    with pytest.raises(DetectorError) as info:
        analyze_audio_file(path)
    assert str(info.value) == (
        f'{path}: sample rate 2000 Hz: the squeal band from squeal_f_min_hz = 1250 Hz lies above its Nyquist '
        'frequency 1000 Hz'
    )


def test_a_level_above_194_db_spl_is_refused_as_a_wrong_scale(tmp_path: Path) -> None:
    """A WAV scaled by 1e30 used to give a 686 dB(A) 'squeal'."""
    path = tmp_path / 'loud.wav'
    write_audio_file(path, synthesize(1.0, FS, [Tone(3400.0, 85.0, 0.2, 0.8)]) * 1e30, FS)
    with pytest.raises(DetectorError, match=r'above 194 dB SPL, the loudest sound air carries') as info:
        analyze_audio_file(path)
    assert "loud.wav: channel 'audio' at 0." in str(info.value)
    assert 'dB SPL tone' in str(info.value)
    # the bound itself: the peak of a 194 dB SPL tone, about 1.4 atmospheres
    assert pytest.approx(np.sqrt(2) * 20e-6 * 10 ** (194 / 20)) == MAX_PLAUSIBLE_PA
    assert pytest.approx(141_757, rel=1e-3) == MAX_PLAUSIBLE_PA


def test_a_loud_but_possible_level_is_analysed(tmp_path: Path) -> None:
    """140 dB SPL (a jet engine nearby) is loud but real: analysed, not refused."""
    path = tmp_path / 'jet.wav'
    write_audio_file(path, synthesize(1.0, FS, [Tone(3400.0, 140.0, 0.2, 0.8)]), FS)
    analysis = analyze_audio_file(path)
    assert analysis.damage == []
    (event,) = [e for e in analysis.sound_events if e.is_squeal]
    assert event.peak_spl_db == pytest.approx(140.0, abs=0.5)


def test_a_truncated_wav_is_named_truncated_and_its_intact_part_analysed(tmp_path: Path) -> None:
    """A cut WAV used to be analysed as if complete."""
    path = tmp_path / 'cut.wav'
    write_audio_file(path, synthesize(2.0, FS, [Tone(3400.0, 85.0, 0.2, 0.8)]), FS, subtype='PCM_16')
    assert wav_truncation(path) is None
    blob = path.read_bytes()
    path.write_bytes(blob[: 44 + 2 * round(1.0 * FS)])  # header + the first second
    assert wav_truncation(path) == (40000, 20000)
    analysis = analyze_audio_file(path, sensitivity_mv_per_pa=None)
    (damage,) = analysis.damage
    assert damage.what == (
        'cut.wav: truncated: its header declares 40000 frames (2.000 s), the file holds 20000 (1.000 s)'
    )
    assert (damage.start_s, damage.end_s) == (1.0, 2.0)
    assert analysis.duration_s == pytest.approx(1.0, abs=0.01)
