"""File replay DAQ: WAV/FLAC through soundfile, at real time or as fast as possible."""

from __future__ import annotations

import time
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from brake_bench_drivers.backends.daq import wait_until_due
from brake_bench_drivers.daq import DaqBlock
from brake_bench_drivers.errors import DriverError

if TYPE_CHECKING:
    import soundfile


class ReplayDaqBackend:
    """Plays a multichannel sound file (volts at the DAQ input, columns in channel order) as DAQ blocks.

    Files store volts scaled by `volts_per_unit_sample` (a float WAV/FLAC holding volts has 1.0). A file
    with another rate or channel count than configured is refused at start with both values named.
    """

    def __init__(
        self,
        path: str,
        sample_rate_hz: float,
        n_channels: int = 2,
        chunk_samples: int = 1024,
        realtime: bool = True,
        volts_per_unit_sample: float = 1.0,
        loop: bool = False,
        start_time_s: float | None = None,
    ) -> None:
        """Configure the replay; nothing is opened before start()."""
        self.path = Path(path)
        self.sample_rate_hz = float(sample_rate_hz)
        self.n_channels = n_channels
        self.chunk_samples = chunk_samples
        self.realtime = realtime
        self.volts_per_unit_sample = volts_per_unit_sample
        self.loop = loop
        self._start_time = start_time_s
        self._first_stamp_s = 0.0  # the first sample's stamp, fixed by start()
        self._file: soundfile.SoundFile | None = None
        self._index = 0
        self._t0_wall = 0.0
        self._done = False

    def start(self) -> None:
        """Open the file and check its rate and channel count."""
        import soundfile

        try:
            self._file = soundfile.SoundFile(str(self.path))
        except (OSError, RuntimeError, soundfile.LibsndfileError) as exc:
            msg = f'replay file {self.path}: cannot open ({exc})'
            raise DriverError(msg) from exc
        if float(self._file.samplerate) != self.sample_rate_hz:
            rate = self._file.samplerate
            self._file.close()
            msg = f'replay file {self.path}: sample rate {rate} Hz, configured sample_rate_hz = {self.sample_rate_hz:g}'
            raise DriverError(msg)
        if self._file.channels != self.n_channels:
            channels = self._file.channels
            self._file.close()
            msg = f'replay file {self.path}: {channels} channel(s), configured {self.n_channels}'
            raise DriverError(msg)
        self._t0_wall = time.monotonic()
        if self._start_time is None:
            self._start_time = time.time()
        self._first_stamp_s = self._start_time

    def read(self, timeout_s: float) -> DaqBlock | None:
        """The next chunk; in real time, wait until its last sample is due."""
        if self._file is None or self._done:
            time.sleep(min(timeout_s, 0.05))
            return None
        if self.realtime and not wait_until_due(
            self._t0_wall, self._index, self.chunk_samples, self.sample_rate_hz, timeout_s
        ):
            return None
        data = self._file.read(self.chunk_samples, dtype='float64', always_2d=True)
        if data.shape[0] == 0:
            if self.loop:
                self._file.seek(0)
                return self.read(timeout_s)
            self._done = True
            return None
        block = DaqBlock(
            self._index,
            self._first_stamp_s + self._index / self.sample_rate_hz,
            self.sample_rate_hz,
            np.asarray(data) * self.volts_per_unit_sample,
        )
        self._index += data.shape[0]
        return block

    def close(self) -> None:
        """Close the file."""
        if self._file is not None:
            self._file.close()
            self._file = None

    @property
    def finished(self) -> bool:
        """True once the file played out (never with loop)."""
        return self._done
