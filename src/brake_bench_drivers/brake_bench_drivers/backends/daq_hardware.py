"""Hardware DAQ through sounddevice (PortAudio): any multichannel input device with volts-scaled samples."""

from __future__ import annotations

import queue
import time
from typing import TYPE_CHECKING

import numpy as np

from brake_bench_drivers.daq import DaqBlock
from brake_bench_drivers.errors import DriverError

if TYPE_CHECKING:
    import sounddevice


class SoundDeviceDaqBackend:
    """Reads a PortAudio input stream in its callback thread; overflows become gaps in the sample index.

    Samples arrive in full-scale units (+-1.0); `volts_per_full_scale` maps them to volts at the DAQ
    input (the device's input range). Stamps are the wall time of the stream's start plus index / rate.
    """

    def __init__(
        self,
        sample_rate_hz: float,
        n_channels: int = 2,
        chunk_samples: int = 1024,
        device: str | int | None = None,
        volts_per_full_scale: float = 10.0,
        queue_blocks: int = 256,
    ) -> None:
        """Configure the stream; nothing is opened before start()."""
        self.sample_rate_hz = float(sample_rate_hz)
        self.n_channels = n_channels
        self.chunk_samples = chunk_samples
        self.device = device
        self.volts_per_full_scale = volts_per_full_scale
        self._queue: queue.Queue[DaqBlock] = queue.Queue(maxsize=queue_blocks)
        self._index = 0
        self._t0 = 0.0
        self._stream: sounddevice.InputStream | None = None
        self.overflows = 0

    def _callback(self, indata: np.ndarray, frames: int, _time: object, status: object) -> None:
        if getattr(status, 'input_overflow', False):
            self.overflows += 1
            self._index += frames  # PortAudio lost samples: leave a gap so the driver counts it
        block = DaqBlock(
            self._index,
            self._t0 + self._index / self.sample_rate_hz,
            self.sample_rate_hz,
            indata.astype(np.float64) * self.volts_per_full_scale,
        )
        self._index += frames
        try:
            self._queue.put_nowait(block)
        except queue.Full:
            self.overflows += 1

    def start(self) -> None:
        """Open and start the input stream; raise DriverError naming the device on failure."""
        try:
            import sounddevice
        except OSError as exc:  # PortAudio library missing
            msg = f'daq hardware backend: sounddevice unavailable ({exc})'
            raise DriverError(msg) from exc
        try:
            self._stream = sounddevice.InputStream(
                samplerate=self.sample_rate_hz,
                channels=self.n_channels,
                blocksize=self.chunk_samples,
                device=self.device,
                dtype='float32',
                callback=self._callback,
            )
            self._t0 = time.time()
            self._stream.start()
        except Exception as exc:  # PortAudioError and ValueError for bad device/rate
            msg = f'daq device {self.device!r} at {self.sample_rate_hz:g} Hz x {self.n_channels} ch: {exc}'
            raise DriverError(msg) from exc

    def read(self, timeout_s: float) -> DaqBlock | None:
        """The next block, or None after the timeout."""
        try:
            return self._queue.get(timeout=timeout_s)
        except queue.Empty:
            return None

    def close(self) -> None:
        """Stop and close the stream."""
        if self._stream is not None:
            self._stream.stop()
            self._stream.close()
            self._stream = None

    @property
    def finished(self) -> bool:
        """A live device never finishes."""
        return False
