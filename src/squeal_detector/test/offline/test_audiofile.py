"""Tests of WAV/FLAC analysis: calibration, volts and sensitivity, clipping, channels, unreadable files."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from squeal_detector.errors import DetectorError
from squeal_detector.offline.audiofile import analyze_audio_file, write_audio_file
from squeal_detector.synthetic import Tone, synthesize

FS = 20000.0


def test_calibrated_float_wav_gives_the_tone_spl(tmp_path: Path) -> None:
    """A float WAV in Pa: one squeal at the tone's frequency and SPL, no clipping flagged."""
    x = synthesize(3.0, FS, [Tone(3400.0, 88.0, 0.5, 2.5)], noise_spl_db=45.0)
    path = tmp_path / 'pa.wav'
    write_audio_file(path, x, FS)
    a = analyze_audio_file(path)
    (e,) = a.sound_events
    assert e.frequency_hz == pytest.approx(3400.0, rel=1e-3)
    assert e.peak_spl_db == pytest.approx(88.0, abs=0.5)
    assert not e.clipped
    assert a.duration_s == pytest.approx(3.0)
    assert a.channels['audio'].sample_rate_hz == FS


def test_volts_with_sensitivity(tmp_path: Path) -> None:
    """A 24-bit FLAC of volts from a 50 mV/Pa microphone reads back in Pa with --sensitivity-mv-per-pa 50."""
    x = synthesize(3.0, FS, [Tone(3400.0, 94.0, 0.5, 2.5)], noise_spl_db=45.0)
    path = tmp_path / 'volts.flac'
    write_audio_file(path, x * 0.050, FS, subtype='PCM_24')
    (e,) = analyze_audio_file(path, sensitivity_mv_per_pa=50.0).sound_events
    assert e.peak_spl_db == pytest.approx(94.0, abs=0.5)
    assert analyze_audio_file(path).sound_events == []  # read as Pa the level is 26 dB lower: no squeal


def test_pcm_full_scale_flags_clipping(tmp_path: Path) -> None:
    """A 16-bit file driven into full scale: the event is marked clipped and the frames counted.

    (Clipping makes odd harmonics; the 3rd, 10.2 kHz, aliases to 9.8 kHz and may be an event of its own.)
    """
    x = synthesize(2.0, FS, [Tone(3400.0, 94.0, 0.5, 1.5)], noise_spl_db=40.0)
    path = tmp_path / 'clipped.wav'
    write_audio_file(path, np.clip(x, -1.0, 1.0), FS, subtype='PCM_16')  # 1.41 Pa peak > 1.0 full scale
    a = analyze_audio_file(path)
    (e,) = [e for e in a.sound_events if abs(e.frequency_hz - 3400.0) < 5.0]
    assert e.clipped
    assert a.channels['audio'].clipped_frames > 10


def test_two_channels_are_audio_and_vibration(tmp_path: Path) -> None:
    """A 2-channel file is microphone + accelerometer; agreeing tones are confirmed."""
    mic = synthesize(3.0, FS, [Tone(3400.0, 85.0, 0.5, 2.5)], noise_spl_db=45.0, seed=1)
    acc = synthesize(
        3.0, FS, [Tone(3400.0, 50.0, 0.5, 2.5, reference=1.0)], noise_spl_db=0.0, noise_reference=1.0, seed=2
    )
    path = tmp_path / 'both.wav'
    write_audio_file(path, np.stack([mic, acc], axis=1), FS)
    a = analyze_audio_file(path)
    assert set(a.channels) == {'audio', 'vibration'}
    assert a.channels['vibration'].kind == 'vibration'
    (e,) = a.sound_events
    assert e.confirmed
    (v,) = a.vibration_events
    assert v.peak_spl_db == pytest.approx(50.0, abs=0.5)


def test_unreadable_file_names_the_file(tmp_path: Path) -> None:
    """A file that is not audio raises DetectorError with its path."""
    path = tmp_path / 'broken.wav'
    path.write_text('not audio')
    with pytest.raises(DetectorError, match=r'broken\.wav'):
        analyze_audio_file(path)


def test_bad_sensitivity_is_refused(tmp_path: Path) -> None:
    """A zero or negative sensitivity names the channel and the value."""
    path = tmp_path / 'pa.wav'
    write_audio_file(path, np.zeros(20000), FS)
    with pytest.raises(DetectorError, match=r"'audio'.*-5"):
        analyze_audio_file(path, sensitivity_mv_per_pa=-5.0)
