"""Tests of the DAQ block checks: continuity, NaN, clipping, shape."""

from __future__ import annotations

import numpy as np
import pytest

from brake_bench_drivers.calibration import accelerometer, microphone
from brake_bench_drivers.daq import ChunkProcessor, DaqBlock
from brake_bench_drivers.errors import DriverError

FS = 20000.0


def _block(index: int, n: int = 1000, audio: float = 0.05) -> DaqBlock:
    volts = np.column_stack([np.full(n, audio), np.full(n, 0.1)])
    return DaqBlock(index, index / FS, FS, volts)


def test_calibrated_chunks_per_channel() -> None:
    """Each column becomes a float32 chunk in its unit with its full scale."""
    result = ChunkProcessor([microphone(), accelerometer()], FS).process(_block(0))
    audio, vib = result.chunks
    assert (audio.channel, audio.unit, vib.unit) == ('audio', 'Pa', 'm/s^2')
    assert audio.data.dtype == np.float32
    assert float(audio.data[0]) == pytest.approx(1.0)
    assert float(vib.data[0]) == pytest.approx(9.80665, rel=1e-6)
    assert audio.full_scale == pytest.approx(200.0)
    assert result.dropped_chunks == 0


def test_gap_in_sample_index_counts_dropped_chunks() -> None:
    """A block starting two chunks late counts two dropped chunks and 2000 samples."""
    proc = ChunkProcessor([microphone(), accelerometer()], FS)
    proc.process(_block(0))
    result = proc.process(_block(3000))
    assert result.dropped_samples == 2000
    assert result.dropped_chunks == 2


def test_nan_and_clipping_are_counted_not_hidden() -> None:
    """NaN samples stay NaN and are counted; samples at the range are counted as clipped."""
    block = _block(0)
    block.volts[5:8, 0] = np.nan
    block.volts[100:110, 0] = 10.0
    audio = ChunkProcessor([microphone(), accelerometer()], FS).process(block).chunks[0]
    assert audio.nan_samples == 3
    assert np.isnan(audio.data[5:8]).all()
    assert audio.clipped_samples == 10
    assert audio.out_of_range_samples == 0


def test_wrong_channel_count_is_refused() -> None:
    """A block with three columns for two channels is refused naming the shape."""
    block = DaqBlock(0, 0.0, FS, np.zeros((10, 3)))
    with pytest.raises(DriverError, match=r'shape \(10, 3\)'):
        ChunkProcessor([microphone(), accelerometer()], FS).process(block)


def test_wrong_rate_is_refused() -> None:
    """A block at 48 kHz for a 20 kHz stream is refused naming both rates."""
    block = DaqBlock(0, 0.0, 48000.0, np.zeros((10, 2)))
    with pytest.raises(DriverError, match=r'sample_rate_hz = 48000\.0, expected 20000\.0'):
        ChunkProcessor([microphone(), accelerometer()], FS).process(block)
