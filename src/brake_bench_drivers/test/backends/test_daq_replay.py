"""Tests of the file replay DAQ backend (soundfile)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import soundfile

from brake_bench_drivers.backends.daq import make_daq_backend
from brake_bench_drivers.errors import DriverError


def _wav(path: Path, rate: int = 20000, channels: int = 2, seconds: float = 0.25) -> np.ndarray:
    n = int(rate * seconds)
    t = np.arange(n) / rate
    data = np.column_stack([0.05 * np.sin(2 * np.pi * 3400 * t + k) for k in range(channels)])
    soundfile.write(str(path), data, rate, subtype='FLOAT')
    return data


def test_replay_as_fast_as_possible_delivers_the_file_in_chunks(tmp_path: Path) -> None:
    """All samples come back in order, in chunks of the configured size, with running indices."""
    data = _wav(tmp_path / 'run.wav')
    backend = make_daq_backend(
        'replay',
        path=str(tmp_path / 'run.wav'),
        sample_rate_hz=20000.0,
        n_channels=2,
        chunk_samples=1000,
        realtime=False,
        start_time_s=100.0,
    )
    backend.start()
    blocks = []
    while (block := backend.read(0.1)) is not None:
        blocks.append(block)
    backend.close()
    assert backend.finished
    assert [b.first_sample_index for b in blocks] == [0, 1000, 2000, 3000, 4000]
    assert blocks[1].start_time_s == pytest.approx(100.05)
    np.testing.assert_allclose(np.concatenate([b.volts for b in blocks]), data, atol=1e-7)


def test_wrong_rate_is_refused_naming_file_and_rates(tmp_path: Path) -> None:
    """A 48 kHz file for a 20 kHz DAQ is refused with both rates and the file named."""
    _wav(tmp_path / 'r48.wav', rate=48000)
    backend = make_daq_backend('replay', path=str(tmp_path / 'r48.wav'), sample_rate_hz=20000.0, n_channels=2)
    with pytest.raises(DriverError, match=r'r48\.wav: sample rate 48000 Hz, configured sample_rate_hz = 20000'):
        backend.start()


def test_wrong_channel_count_is_refused(tmp_path: Path) -> None:
    """A mono file for two channels is refused naming both counts."""
    _wav(tmp_path / 'mono.wav', channels=1)
    backend = make_daq_backend('replay', path=str(tmp_path / 'mono.wav'), sample_rate_hz=20000.0, n_channels=2)
    with pytest.raises(DriverError, match=r'1 channel\(s\), configured 2'):
        backend.start()


def test_missing_file_and_unknown_backend(tmp_path: Path) -> None:
    """A missing file and an unknown backend kind are clear errors."""
    backend = make_daq_backend('replay', path=str(tmp_path / 'none.flac'), sample_rate_hz=20000.0)
    with pytest.raises(DriverError, match=r'none\.flac: cannot open'):
        backend.start()
    with pytest.raises(DriverError, match=r"'nidaq' is unknown"):
        make_daq_backend('nidaq')


def test_mdf4_replay_gives_back_the_volts_of_each_named_channel(tmp_path: Path) -> None:
    """An MDF4 file's channels, matched by name, come back as the DAQ volts of their sensitivities."""
    from brake_bench_drivers.calibration import accelerometer, microphone
    from squeal_detector.offline.mdf4file import Mdf4Channel, Mdf4Recording, write_mdf4

    fs, n = 20000.0, 5000
    t = 1000.0 + np.arange(n) / fs
    pa = (2.0 * np.sin(2 * np.pi * 3400 * (t - 1000.0))).astype(np.float32)
    ms2 = (9.80665 * np.cos(2 * np.pi * 3400 * (t - 1000.0))).astype(np.float32)
    path = write_mdf4(
        tmp_path / 'run.mf4',
        Mdf4Recording(
            'run',
            [
                Mdf4Channel('vibration', 'm/s^2', fs, 980.665, 'accelerometer', t, ms2),
                Mdf4Channel('audio', 'Pa', fs, 200.0, 'microphone', t, pa),
            ],
        ),
    )
    cals = [microphone(), accelerometer()]
    backend = make_daq_backend(
        'replay', path=str(path), sample_rate_hz=fs, chunk_samples=1000, realtime=False, calibrations=cals
    )
    backend.start()
    blocks = []
    while (block := backend.read(0.1)) is not None:
        blocks.append(block)
    assert backend.finished
    assert [b.first_sample_index for b in blocks] == [0, 1000, 2000, 3000, 4000]
    assert blocks[0].start_time_s == pytest.approx(1000.0, abs=1e-6)
    volts = np.concatenate([b.volts for b in blocks])
    np.testing.assert_allclose(volts[:, 0], 0.050 * pa, rtol=1e-5, atol=1e-7)  # 50 mV/Pa
    np.testing.assert_allclose(volts[:, 1], 0.100 * ms2 / 9.80665, rtol=1e-5, atol=1e-7)  # 100 mV/g
    wrong = make_daq_backend(
        'replay', path=str(path), sample_rate_hz=51200.0, chunk_samples=1000, realtime=False, calibrations=cals
    )
    with pytest.raises(DriverError, match=r'run.mf4: channel audio at 20000 Hz, configured sample_rate_hz = 51200'):
        wrong.start()
    missing = make_daq_backend(
        'replay', path=str(path), sample_rate_hz=fs, realtime=False, calibrations=[microphone(channel='mic_rear')]
    )
    with pytest.raises(DriverError, match=r"no channel 'mic_rear' \(it has audio, vibration\)"):
        missing.start()
