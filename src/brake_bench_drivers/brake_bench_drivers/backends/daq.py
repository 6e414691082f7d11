"""The DAQ backend protocol and its registry: sounddevice, NI-DAQmx, replay (WAV/FLAC, MDF4), simulated, hammer."""

from __future__ import annotations

import time
from enum import StrEnum
from typing import Any, Protocol

from brake_bench_drivers.daq import DaqBlock
from brake_bench_drivers.errors import DriverError


class DaqBackendKind(StrEnum):
    """Where DAQ samples come from."""

    HARDWARE = 'hardware'
    NIDAQMX = 'nidaqmx'
    REPLAY = 'replay'
    SIM = 'sim'
    HAMMER = 'hammer'


class DaqBackend(Protocol):
    """A source of DAQ blocks in volts; every backend has this shape."""

    sample_rate_hz: float
    n_channels: int

    def start(self) -> None:
        """Open the device or file and start delivering blocks; raise DriverError naming what is wrong."""
        ...

    def read(self, timeout_s: float) -> DaqBlock | None:
        """The next block, or None when none arrived within the timeout."""
        ...

    def close(self) -> None:
        """Stop and release the device or file."""
        ...

    @property
    def finished(self) -> bool:
        """True when the source has ended (a replay file played out)."""
        ...


def make_daq_backend(kind: DaqBackendKind | str, **options: Any) -> DaqBackend:
    """Build a backend by kind; its modules are imported lazily (sounddevice needs PortAudio)."""
    try:
        kind = DaqBackendKind(kind)
    except ValueError as exc:
        msg = f'daq backend = {kind!r} is unknown (known: {", ".join(k.value for k in DaqBackendKind)})'
        raise DriverError(msg) from exc
    if kind is DaqBackendKind.SIM:
        from brake_bench_drivers.backends.daq_sim import SimDaqBackend

        return SimDaqBackend(**options)
    if kind is DaqBackendKind.HAMMER:
        from brake_bench_drivers.backends.daq_hammer import SimHammerBackend

        return SimHammerBackend(**options)
    if kind is DaqBackendKind.REPLAY:
        calibrations = options.pop('calibrations', ())
        if str(options.get('path', '')).lower().endswith(('.mf4', '.mdf')):
            from brake_bench_drivers.backends.daq_replay_mdf4 import Mdf4ReplayBackend

            return Mdf4ReplayBackend(
                options['path'],
                options['sample_rate_hz'],
                calibrations,
                options.get('chunk_samples', 1024),
                options.get('realtime', True),
            )
        from brake_bench_drivers.backends.daq_replay import ReplayDaqBackend

        return ReplayDaqBackend(**options)
    if kind is DaqBackendKind.NIDAQMX:
        from brake_bench_drivers.backends.daq_nidaqmx import NiDaqmxBackend

        return NiDaqmxBackend(**options)
    from brake_bench_drivers.backends.daq_hardware import SoundDeviceDaqBackend

    return SoundDeviceDaqBackend(**options)


def wait_until_due(t0_wall: float, index: int, chunk_samples: int, sample_rate_hz: float, timeout_s: float) -> bool:
    """Sleep until the last sample of the chunk at `index` is due in real time (started at monotonic `t0_wall`).

    False when it is not due within `timeout_s` (then the caller returns no block after waiting the timeout):
    the file-fed backends pace their chunks as a DAQ delivers them.
    """
    wait = t0_wall + (index + chunk_samples) / sample_rate_hz - time.monotonic()
    if wait > timeout_s:
        time.sleep(timeout_s)
        return False
    if wait > 0.0:
        time.sleep(wait)
    return True
