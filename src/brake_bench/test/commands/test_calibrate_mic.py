"""`brake-bench calibrate-mic`: a simulated 94 dB / 1 kHz calibrator recording gives back its sensitivity."""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml

from bench_config.paths import config_path
from brake_bench.cli import main
from squeal_detector.offline.audiofile import write_audio_file

FS = 48000.0
SENSITIVITY_V_PER_PA = 0.04731  # a 4189 whose sensitivity drifted from its nominal 50 mV/Pa


def _calibrator(path: Path, *, level_db: float = 94.0, f_hz: float = 1000.0, wobble_db: float = 0.0) -> None:
    """5 s of a calibrator tone in volts through the microphone (24-bit, 1 V full scale), with noise and hum."""
    rng = np.random.default_rng(1)
    t = np.arange(round(5.0 * FS)) / FS
    p_rms = 20e-6 * 10 ** (level_db / 20)
    envelope = 10 ** (wobble_db * np.sin(2 * np.pi * 0.7 * t) / 20)
    pa = math.sqrt(2) * p_rms * envelope * np.sin(2 * np.pi * f_hz * t)
    volts = SENSITIVITY_V_PER_PA * pa + 2e-3 * np.sin(2 * np.pi * 50.0 * t) + 2e-5 * rng.standard_normal(len(t))
    write_audio_file(path, volts, FS, subtype='PCM_24')


@pytest.fixture
def bench_yaml(tmp_path: Path) -> Path:
    path = tmp_path / 'bench.yaml'
    shutil.copy(config_path('bench.yaml'), path)
    return path


def test_sensitivity_is_recovered_within_a_tenth_of_a_db_and_stored_with_the_date(
    tmp_path: Path, bench_yaml: Path
) -> None:
    """47.31 mV/Pa comes back within 0.1 dB; the config holds it (comments kept) and a dated note."""
    wav = tmp_path / 'cal.wav'
    _calibrator(wav)
    before = bench_yaml.read_text()
    assert (
        main(['calibrate-mic', str(wav), '--level-db', '94', '--frequency-hz', '1000', '--config', str(bench_yaml)])
        == 0
    )
    params = yaml.safe_load(bench_yaml.read_text())['daq_driver']['ros__parameters']
    stored = params['audio_sensitivity_v_per_pa']
    assert abs(20 * math.log10(stored / SENSITIVITY_V_PER_PA)) < 0.1
    assert stored != pytest.approx(0.05, abs=1e-4)
    assert '94 dB at 1000 Hz' in params['audio_calibration']
    assert params['audio_calibration'][:4].isdigit()  # starts with the date
    after = bench_yaml.read_text()
    assert after.count('\n') == before.count('\n') + 1  # one line added, the rest (comments) kept
    assert '# B&K 4506: 100 mV/g' in after


@pytest.mark.parametrize(
    ('kwargs', 'reason'),
    [({'f_hz': 250.0}, 'not within 2 %'), ({'wobble_db': 1.0}, 'not steady')],
)
def test_a_wrong_or_unsteady_tone_is_refused_and_nothing_stored(
    tmp_path: Path, bench_yaml: Path, capsys: pytest.CaptureFixture[str], kwargs: dict[str, float], reason: str
) -> None:
    """A 250 Hz tone or a level wobbling +-1 dB: exit 2, one line why, the config untouched."""
    wav = tmp_path / 'cal.wav'
    _calibrator(wav, **kwargs)
    before = bench_yaml.read_text()
    assert main(['calibrate-mic', str(wav), '--config', str(bench_yaml)]) == 2
    err = capsys.readouterr().err
    assert reason in err and err.count('\n') == 1
    assert bench_yaml.read_text() == before
