"""Simulated DAQ: blocks pushed by the simulated bench running in the same process."""

from __future__ import annotations

import queue

import numpy as np

from brake_bench_drivers.daq import DaqBlock


class SimDaqBackend:
    """A bounded queue between the plant loop (producer) and the DAQ driver (consumer).

    When the driver falls behind and the queue is full, the oldest block is dropped, as a DAQ's
    buffer would overflow: the driver sees the jump in sample index and counts it.
    """

    def __init__(self, sample_rate_hz: float, n_channels: int = 2, queue_blocks: int = 256) -> None:
        """A queue of up to queue_blocks blocks."""
        self.sample_rate_hz = float(sample_rate_hz)
        self.n_channels = n_channels
        self._queue: queue.Queue[DaqBlock] = queue.Queue(maxsize=queue_blocks)
        self.overflowed_blocks = 0
        self._closed = False

    def start(self) -> None:
        """Nothing to open: the plant pushes blocks."""

    def push(self, first_sample_index: int, start_time_s: float, volts: np.ndarray) -> None:
        """Offer one block of volts (n, n_channels); drop the oldest when full."""
        block = DaqBlock(first_sample_index, start_time_s, self.sample_rate_hz, volts)
        while True:
            try:
                self._queue.put_nowait(block)
                return
            except queue.Full:
                try:
                    self._queue.get_nowait()
                    self.overflowed_blocks += 1
                except queue.Empty:
                    pass

    def pending(self) -> int:
        """Blocks pushed but not yet read by the driver."""
        return self._queue.qsize()

    def read(self, timeout_s: float) -> DaqBlock | None:
        """The next block, or None after the timeout."""
        try:
            return self._queue.get(timeout=timeout_s)
        except queue.Empty:
            return None

    def close(self) -> None:
        """Mark closed."""
        self._closed = True

    @property
    def finished(self) -> bool:
        """Never finishes while the plant runs."""
        return self._closed
