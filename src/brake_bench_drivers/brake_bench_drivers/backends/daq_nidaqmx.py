"""NI-DAQmx DAQ (nidaqmx): N analog input channels of an NI device read continuously in volts.

Each channel is a voltage channel at +-input_range_v (the driver calibrates volts to units, as for every backend);
IEPE sensors (B&K microphones and accelerometers) get the device's constant-current excitation and AC coupling
when `iepe_current_a` > 0. Blocks come from a continuous task through the multi-channel stream reader; a buffer
overflow (samples overwritten) is refused as an error naming it, so the driver reports it instead of gapping.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from brake_bench_drivers.daq import DaqBlock
from brake_bench_drivers.errors import DriverError

SAMPLES_NOT_YET_AVAILABLE = -200284
"""DAQmx error code of a read that timed out before its samples arrived."""
BUFFER_BLOCKS = 20
"""The task's input buffer holds this many blocks (1 s at 50 ms blocks)."""


class NiDaqmxBackend:
    """Reads `physical_channels` (e.g. 'Dev1/ai0') of a continuous NI-DAQmx task in blocks of chunk_samples.

    `task_factory` and `reader_factory` default to nidaqmx.Task and nidaqmx.stream_readers.AnalogMultiChannelReader;
    tests give fakes of their interface.
    """

    def __init__(
        self,
        sample_rate_hz: float,
        n_channels: int,
        chunk_samples: int,
        *,
        physical_channels: Sequence[str] = (),
        device: str = 'Dev1',
        input_range_v: float = 10.0,
        iepe_current_a: float = 0.0,
        task_factory: Callable[[], Any] | None = None,
        reader_factory: Callable[[Any], Any] | None = None,
    ) -> None:
        """Configure the task; nothing is opened before start()."""
        self.sample_rate_hz = float(sample_rate_hz)
        self.n_channels = n_channels
        self.chunk_samples = chunk_samples
        self.physical_channels = list(physical_channels) or [f'{device}/ai{k}' for k in range(n_channels)]
        if len(self.physical_channels) != n_channels:
            msg = (
                f'nidaqmx: {len(self.physical_channels)} physical channels {self.physical_channels} '
                f'for {n_channels} DAQ columns'
            )
            raise DriverError(msg)
        self.input_range_v = input_range_v
        self.iepe_current_a = iepe_current_a
        self._task_factory = task_factory
        self._reader_factory = reader_factory
        self._task: Any = None
        self._reader: Any = None
        self._index = 0
        self._t0 = 0.0

    def start(self) -> None:
        """Create the task, add the channels, start continuous sampling; DriverError names what failed."""
        try:
            import nidaqmx
            from nidaqmx.constants import AcquisitionType, Coupling, ExcitationSource
            from nidaqmx.stream_readers import AnalogMultiChannelReader
        except ImportError as exc:
            msg = f'nidaqmx unavailable: {exc}'
            raise DriverError(msg) from exc
        try:
            task = (self._task_factory or nidaqmx.Task)()
            for name in self.physical_channels:
                channel = task.ai_channels.add_ai_voltage_chan(
                    name, min_val=-self.input_range_v, max_val=self.input_range_v
                )
                if self.iepe_current_a > 0.0:
                    channel.ai_excit_src = ExcitationSource.INTERNAL
                    channel.ai_excit_val = self.iepe_current_a
                    channel.ai_coupling = Coupling.AC
            task.timing.cfg_samp_clk_timing(
                self.sample_rate_hz,
                sample_mode=AcquisitionType.CONTINUOUS,
                samps_per_chan=BUFFER_BLOCKS * self.chunk_samples,
            )
            self._reader = (self._reader_factory or AnalogMultiChannelReader)(task.in_stream)
            task.start()
        except DriverError:
            raise
        except Exception as exc:  # nidaqmx.errors.DaqError and the driver-missing errors
            msg = f'nidaqmx task on {", ".join(self.physical_channels)}: {exc}'
            raise DriverError(msg) from exc
        self._task = task
        self._t0 = time.time()

    def read(self, timeout_s: float) -> DaqBlock | None:
        """The next block of chunk_samples per channel, or None when it did not arrive within the timeout."""
        if self._reader is None:
            time.sleep(min(timeout_s, 0.05))
            return None
        data = np.empty((self.n_channels, self.chunk_samples), dtype=np.float64)
        try:
            self._reader.read_many_sample(data, number_of_samples_per_channel=self.chunk_samples, timeout=timeout_s)
        except Exception as exc:
            if getattr(exc, 'error_code', None) == SAMPLES_NOT_YET_AVAILABLE:
                return None
            msg = f'nidaqmx read on {", ".join(self.physical_channels)} at sample {self._index}: {exc}'
            raise DriverError(msg) from exc
        block = DaqBlock(self._index, self._t0 + self._index / self.sample_rate_hz, self.sample_rate_hz, data.T)
        self._index += self.chunk_samples
        return block

    def close(self) -> None:
        """Stop and release the task."""
        if self._task is not None:
            try:
                self._task.stop()
            finally:
                self._task.close()
                self._task = None
                self._reader = None

    @property
    def finished(self) -> bool:
        """A hardware stream never ends."""
        return False
