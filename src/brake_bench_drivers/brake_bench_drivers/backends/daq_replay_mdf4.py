"""MDF4 replay DAQ: a bench MDF4 file (`brake-bench export --mdf4`, or a DAQ's own in that layout) as DAQ blocks.

The file's channels are matched to the driver's by name and turned back into volts with each channel's
sensitivity, so the calibration path runs as on the bench; a missing channel or another sample rate is refused
at start, naming the file and both values.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from brake_bench_drivers.calibration import ChannelCalibration
from brake_bench_drivers.daq import DaqBlock
from brake_bench_drivers.errors import DriverError


class Mdf4ReplayBackend:
    """Plays the channels of an MDF4 file named like the calibrations, at real time or as fast as possible."""

    def __init__(
        self,
        path: str,
        sample_rate_hz: float,
        calibrations: Sequence[ChannelCalibration],
        chunk_samples: int = 1024,
        realtime: bool = True,
    ) -> None:
        """Configure the replay; nothing is read before start()."""
        self.path = Path(path)
        self.sample_rate_hz = float(sample_rate_hz)
        self.calibrations = list(calibrations)
        self.n_channels = len(self.calibrations)
        self.chunk_samples = chunk_samples
        self.realtime = realtime
        self._volts = np.zeros((0, self.n_channels))
        self._start_time_s = 0.0
        self._index = 0
        self._t0_wall = 0.0
        self._done = False

    def start(self) -> None:
        """Read the file's channels and check names and rates."""
        from squeal_detector.errors import DetectorError
        from squeal_detector.offline.mdf4file import read_mdf4

        try:
            rec = read_mdf4(self.path)
        except DetectorError as exc:
            raise DriverError(str(exc)) from exc
        by_name = {ch.name: ch for ch in rec.channels}
        columns = []
        for cal in self.calibrations:
            ch = by_name.get(cal.channel)
            if ch is None:
                msg = f'replay file {self.path}: no channel {cal.channel!r} (it has {", ".join(sorted(by_name))})'
                raise DriverError(msg)
            if ch.sample_rate_hz != self.sample_rate_hz:
                msg = (
                    f'replay file {self.path}: channel {cal.channel} at {ch.sample_rate_hz:g} Hz, '
                    f'configured sample_rate_hz = {self.sample_rate_hz:g}'
                )
                raise DriverError(msg)
            if ch.unit != cal.unit:
                msg = f'replay file {self.path}: channel {cal.channel} in {ch.unit!r}, configured {cal.unit!r}'
                raise DriverError(msg)
            columns.append(ch)
        n = min(len(ch.samples) for ch in columns)
        self._volts = np.column_stack(
            [cal.to_volts(ch.samples[:n]) for cal, ch in zip(self.calibrations, columns, strict=True)]
        )
        self._start_time_s = float(columns[0].times_s[0]) if n else time.time()
        self._t0_wall = time.monotonic()

    def read(self, timeout_s: float) -> DaqBlock | None:
        """The next chunk; in real time, wait until its last sample is due."""
        if self._done or not len(self._volts):
            self._done = True
            time.sleep(min(timeout_s, 0.05))
            return None
        if self.realtime:
            wait = self._t0_wall + (self._index + self.chunk_samples) / self.sample_rate_hz - time.monotonic()
            if wait > timeout_s:
                time.sleep(timeout_s)
                return None
            if wait > 0:
                time.sleep(wait)
        rows = self._volts[self._index : self._index + self.chunk_samples]
        if not len(rows):
            self._done = True
            return None
        block = DaqBlock(self._index, self._start_time_s + self._index / self.sample_rate_hz, self.sample_rate_hz, rows)
        self._index += len(rows)
        return block

    def close(self) -> None:
        """Nothing held open."""
        self._done = True

    @property
    def finished(self) -> bool:
        """True once the file played out."""
        return self._done
