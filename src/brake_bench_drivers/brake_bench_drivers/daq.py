"""DAQ blocks to calibrated signal chunks: continuity, NaN, clipping and range checks per channel."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from brake_bench_drivers.calibration import ChannelCalibration
from brake_bench_drivers.errors import DriverError

CLIP_FRACTION = 0.999  # a sample at or beyond this share of the DAQ input range counts as clipped


@dataclass(frozen=True)
class DaqBlock:
    """Samples of all DAQ channels over one interval, in volts, as a backend delivers them."""

    first_sample_index: int  # running index of row 0 since the stream started
    start_time_s: float  # time of row 0 (epoch or simulated seconds)
    sample_rate_hz: float
    volts: np.ndarray  # (n_samples, n_channels) [V]


@dataclass(frozen=True)
class ChannelChunk:
    """One channel's calibrated samples from one block, with what the checks found in them."""

    channel: str
    unit: str
    first_sample_index: int
    start_time_s: float
    sample_rate_hz: float
    full_scale: float
    data: np.ndarray  # float32 [unit]
    nan_samples: int
    clipped_samples: int
    out_of_range_samples: int  # beyond the DAQ input range (impossible from a real ADC: bad scaling or file)


@dataclass(frozen=True)
class BlockResult:
    """The channel chunks of one block and how many samples were lost before it."""

    chunks: tuple[ChannelChunk, ...]
    dropped_samples: int
    dropped_chunks: int


class ChunkProcessor:
    """Turns DAQ blocks into calibrated chunks and counts gaps, NaN, clipped and out-of-range samples."""

    def __init__(self, calibrations: Sequence[ChannelCalibration], sample_rate_hz: float) -> None:
        """One calibration per DAQ column, in column order."""
        if not calibrations:
            msg = 'daq: no channels configured'
            raise DriverError(msg)
        self.calibrations = tuple(calibrations)
        self.sample_rate_hz = sample_rate_hz
        self.next_index: int | None = None
        self.last_block_samples = 0

    def process(self, block: DaqBlock) -> BlockResult:
        """Check and calibrate one block; raise DriverError naming the field when its shape or rate is wrong."""
        volts = np.asarray(block.volts)
        if volts.ndim != 2 or volts.shape[1] != len(self.calibrations):
            msg = (
                f'daq block at sample {block.first_sample_index}: shape {volts.shape}, expected '
                f'(n, {len(self.calibrations)}) for channels {[c.channel for c in self.calibrations]}'
            )
            raise DriverError(msg)
        if block.sample_rate_hz != self.sample_rate_hz:
            msg = (
                f'daq block at sample {block.first_sample_index}: sample_rate_hz = {block.sample_rate_hz}, '
                f'expected {self.sample_rate_hz}'
            )
            raise DriverError(msg)
        dropped = 0
        if self.next_index is not None and block.first_sample_index != self.next_index:
            dropped = block.first_sample_index - self.next_index
        n = volts.shape[0]
        self.next_index = block.first_sample_index + n
        self.last_block_samples = n
        dropped_chunks = 0
        if dropped > 0:
            dropped_chunks = max(1, round(dropped / max(n, 1)))
        chunks = []
        for column, cal in enumerate(self.calibrations):
            v = volts[:, column]
            nan = np.isnan(v)
            magnitude = np.abs(np.where(nan, 0.0, v))
            clipped = int(np.count_nonzero(magnitude >= CLIP_FRACTION * cal.input_range_v))
            out_of_range = int(np.count_nonzero(magnitude > 1.01 * cal.input_range_v))
            chunks.append(
                ChannelChunk(
                    cal.channel,
                    cal.unit,
                    block.first_sample_index,
                    block.start_time_s,
                    block.sample_rate_hz,
                    cal.full_scale,
                    cal.to_units(v),
                    int(np.count_nonzero(nan)),
                    clipped,
                    out_of_range,
                )
            )
        return BlockResult(tuple(chunks), max(dropped, 0), dropped_chunks)
