"""Tests of the sounddevice DAQ backend where no audio hardware exists (as on CI machines)."""

from __future__ import annotations

import numpy as np
import pytest

from brake_bench_drivers.backends.daq import make_daq_backend
from brake_bench_drivers.backends.daq_hardware import SoundDeviceDaqBackend
from brake_bench_drivers.errors import DriverError


def _portaudio_missing() -> bool:
    try:
        import sounddevice  # noqa: F401
    except OSError:
        return True
    return False


@pytest.mark.skipif(not _portaudio_missing(), reason='PortAudio present: opening a device is a bench test')
def test_missing_portaudio_is_a_clear_driver_error() -> None:
    """Without PortAudio, start() raises DriverError saying sounddevice is unavailable (the node reports it)."""
    backend = make_daq_backend('hardware', sample_rate_hz=51200.0, n_channels=2, chunk_samples=2560)
    with pytest.raises(DriverError, match='sounddevice unavailable'):
        backend.start()


def test_callback_scales_to_volts_and_leaves_gaps_on_overflow() -> None:
    """The stream callback turns full-scale samples into volts; an input overflow leaves an index gap."""

    class Status:
        input_overflow = False

    backend = SoundDeviceDaqBackend(sample_rate_hz=20000.0, n_channels=2, chunk_samples=4, volts_per_full_scale=10.0)
    backend._callback(np.full((4, 2), 0.5, dtype=np.float32), 4, None, Status())
    overflow = Status()
    overflow.input_overflow = True
    backend._callback(np.zeros((4, 2), dtype=np.float32), 4, None, overflow)
    first, second = backend.read(0.1), backend.read(0.1)
    assert first.first_sample_index == 0
    np.testing.assert_allclose(first.volts, 5.0)
    assert second.first_sample_index == 8  # 4 samples lost in the overflow
    assert backend.overflows == 1


def test_callback_takes_n_channels() -> None:
    """Eight device columns come through as eight columns of volts, each scaled on its own."""

    class Status:
        input_overflow = False

    backend = SoundDeviceDaqBackend(sample_rate_hz=51200.0, n_channels=8, chunk_samples=4, volts_per_full_scale=10.0)
    frames = np.tile(np.linspace(-0.8, 0.8, 8, dtype=np.float32), (4, 1))
    backend._callback(frames, 4, None, Status())
    block = backend.read(0.1)
    assert block.volts.shape == (4, 8)
    np.testing.assert_allclose(block.volts[0], 10.0 * np.linspace(-0.8, 0.8, 8), rtol=1e-6)
