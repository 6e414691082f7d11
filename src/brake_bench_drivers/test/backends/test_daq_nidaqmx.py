"""The NI-DAQmx backend against a fake of nidaqmx's task and stream-reader interface."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from nidaqmx.constants import AcquisitionType, Coupling, ExcitationSource

from brake_bench_drivers.backends.daq import make_daq_backend
from brake_bench_drivers.backends.daq_nidaqmx import SAMPLES_NOT_YET_AVAILABLE
from brake_bench_drivers.channels import ChannelKind, DaqChannel
from brake_bench_drivers.daq import ChunkProcessor
from brake_bench_drivers.errors import DriverError

FS = 51200.0
N = 2560


class FakeChannel:
    """What add_ai_voltage_chan returns: a channel whose excitation and coupling can be set."""

    def __init__(self, name: str, min_val: float, max_val: float) -> None:
        self.name, self.min_val, self.max_val = name, min_val, max_val
        self.ai_excit_src: Any = None
        self.ai_excit_val = 0.0
        self.ai_coupling: Any = None


class FakeTask:
    """nidaqmx.Task's interface as the backend uses it."""

    def __init__(self) -> None:
        self.channels: list[FakeChannel] = []
        self.timing_args: dict[str, Any] = {}
        self.started = self.stopped = self.closed = False
        self.in_stream = object()
        outer = self

        class Channels:
            def add_ai_voltage_chan(self, name: str, min_val: float, max_val: float) -> FakeChannel:
                ch = FakeChannel(name, min_val, max_val)
                outer.channels.append(ch)
                return ch

        class Timing:
            def cfg_samp_clk_timing(self, rate: float, sample_mode: Any, samps_per_chan: int) -> None:
                outer.timing_args = {'rate': rate, 'sample_mode': sample_mode, 'samps_per_chan': samps_per_chan}

        self.ai_channels = Channels()
        self.timing = Timing()

    def start(self) -> None:
        """Start sampling."""
        self.started = True

    def stop(self) -> None:
        """Stop sampling."""
        self.stopped = True

    def close(self) -> None:
        """Release the task."""
        self.closed = True


class FakeTimeoutError(Exception):
    """A DaqError-like timeout."""

    error_code = SAMPLES_NOT_YET_AVAILABLE


class FakeReader:
    """AnalogMultiChannelReader: fills (channels, samples) with a tone per channel, then times out once."""

    def __init__(self, stream: object) -> None:
        self.stream = stream
        self.calls = 0

    def read_many_sample(self, data: np.ndarray, number_of_samples_per_channel: int, timeout: float) -> int:
        """Fill data in place, as nidaqmx's reader does."""
        self.calls += 1
        if self.calls == 3:
            raise FakeTimeoutError('samples not yet available')
        n0 = (self.calls - 1 if self.calls < 3 else self.calls - 2) * number_of_samples_per_channel
        t = (n0 + np.arange(number_of_samples_per_channel)) / FS
        for k in range(data.shape[0]):
            data[k] = 0.1 * (k + 1) * np.sin(2 * np.pi * 3400.0 * t)
        return number_of_samples_per_channel


def _backend(task: FakeTask, **kw: Any) -> Any:
    return make_daq_backend(
        'nidaqmx',
        sample_rate_hz=FS,
        n_channels=6,
        chunk_samples=N,
        device='cDAQ1Mod1',
        task_factory=lambda: task,
        reader_factory=FakeReader,
        **kw,
    )


def test_six_channels_read_continuously_with_iepe() -> None:
    """Six voltage channels at +-10 V, IEPE 4 mA AC-coupled, continuous; blocks (n, 6) in volts, indices run on."""
    task = FakeTask()
    backend = _backend(task, iepe_current_a=0.004)
    backend.start()
    assert task.started
    assert [c.name for c in task.channels] == [f'cDAQ1Mod1/ai{k}' for k in range(6)]
    assert {(c.min_val, c.max_val) for c in task.channels} == {(-10.0, 10.0)}
    assert {(c.ai_excit_src, c.ai_excit_val, c.ai_coupling) for c in task.channels} == {
        (ExcitationSource.INTERNAL, 0.004, Coupling.AC)
    }
    assert task.timing_args == {'rate': FS, 'sample_mode': AcquisitionType.CONTINUOUS, 'samps_per_chan': 20 * N}
    first, second = backend.read(0.2), backend.read(0.2)
    assert backend.read(0.2) is None  # the reader timed out: no block, no error
    third = backend.read(0.2)
    assert (first.first_sample_index, second.first_sample_index, third.first_sample_index) == (0, N, 2 * N)
    assert first.volts.shape == (N, 6)
    assert np.max(np.abs(first.volts), axis=0) == pytest.approx([0.1 * (k + 1) for k in range(6)], rel=1e-3)
    assert second.start_time_s - first.start_time_s == pytest.approx(N / FS)
    # the driver's calibration takes the volts: 6 channels of 4 microphones and 2 accelerometers
    channels = [DaqChannel(f'mic{k}', ChannelKind.MICROPHONE, 0.05, 'Pa', k) for k in range(4)] + [
        DaqChannel(f'acc{k}', ChannelKind.ACCELEROMETER, 0.1, 'g', 4 + k) for k in range(2)
    ]
    result = ChunkProcessor([c.calibration() for c in channels], FS).process(first)
    assert [c.unit for c in result.chunks] == ['Pa'] * 4 + ['m/s^2'] * 2
    assert float(np.max(result.chunks[0].data)) == pytest.approx(0.1 / 0.05, rel=1e-3)  # 2 Pa
    backend.close()
    assert task.stopped and task.closed


def test_failing_task_is_a_driver_error_naming_the_channels() -> None:
    """A task that cannot be created (no NI driver or device) is refused naming the physical channels."""

    def broken() -> FakeTask:
        msg = 'DAQmx driver not installed'
        raise RuntimeError(msg)

    backend = make_daq_backend('nidaqmx', sample_rate_hz=FS, n_channels=2, chunk_samples=N, task_factory=broken)
    with pytest.raises(DriverError, match=r'nidaqmx task on Dev1/ai0, Dev1/ai1: DAQmx driver not installed'):
        backend.start()


def test_overflow_is_an_error_not_a_gap() -> None:
    """A read error other than the timeout (samples overwritten) is refused, naming the sample index."""

    class OverflowDaqError(Exception):
        error_code = -200279

    class Reader(FakeReader):
        def read_many_sample(self, data: np.ndarray, number_of_samples_per_channel: int, timeout: float) -> int:
            raise OverflowDaqError('samples overwritten')

    backend = make_daq_backend(
        'nidaqmx', sample_rate_hz=FS, n_channels=2, chunk_samples=N, task_factory=FakeTask, reader_factory=Reader
    )
    backend.start()
    with pytest.raises(DriverError, match=r'read on Dev1/ai0, Dev1/ai1 at sample 0: samples overwritten'):
        backend.read(0.2)
