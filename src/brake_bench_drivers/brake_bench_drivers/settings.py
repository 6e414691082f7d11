"""Settings of the driver nodes (can_driver, daq_driver) and of the simulated bench (bench_drivers).

The field names are the nodes' ROS parameters (config/bench.yaml); each dataclass checks its values when built
and names the bad one (DriverError: one line and exit 2 through run_node). List parameters keep the parameter
file's way of writing an empty list ([""] or [0.0]).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from bench_config.settings import NodeSettings, require_non_negative
from brake_bench_drivers.errors import DriverError
from brake_bench_drivers.parameters import positive

MAX_SAMPLE_RATE_HZ = 51200.0
"""Highest DAQ sample rate a node accepts [Hz]."""


def _positive(settings: object, names: tuple[str, ...]) -> None:
    for name in names:
        positive(name, getattr(settings, name))


@dataclass(frozen=True)
class CanDriverSettings(NodeSettings):
    """Every tunable of can_driver: the CAN map and bus, and the publishing and heartbeat periods."""

    error = DriverError

    can_map: str = ''
    """CAN signal map YAML; "" = the DBC of dbc_path alone."""
    dbc_path: str = ''
    """"" = the map's DBC (config/can/bench.dbc)."""
    backend: str = 'hardware'
    """hardware | replay | sim."""
    interface: str = 'socketcan'
    """Any python-can interface."""
    channel: str = 'can0'
    """python-can channel."""
    bitrate: int = 0
    """0 = leave the interface's bitrate as configured by the OS [bit/s]."""
    replay_path: str = ''
    """python-can log for backend replay."""
    replay_realtime: bool = True
    """Replay at the log's pace."""
    publish_rate_hz: float = 20.0
    """Operating point, pressure and temperature publishing rate [Hz]."""
    diagnostics_period_s: float = 1.0
    """/diagnostics period [s]."""
    stale_cycles: float = 10.0
    """An input is stale after this many of its DBC cycle times without a frame."""
    setpoint_period_s: float = 0.05
    """Setpoint frames are re-sent at this period (heartbeat) [s]."""
    frame_id: str = 'brake_bench'
    """frame_id of the published messages."""
    hardware_id: str = 'bench CAN'
    """hardware_id of the diagnostics."""

    def __post_init__(self) -> None:
        _positive(self, ('publish_rate_hz', 'diagnostics_period_s', 'stale_cycles', 'setpoint_period_s'))
        if self.bitrate < 0:
            msg = f'parameter bitrate = {self.bitrate} must be >= 0 (0 = as the OS configured it)'
            raise DriverError(msg)


@dataclass(frozen=True)
class DaqDriverSettings(NodeSettings):
    """Every tunable of daq_driver: backend, rate, chunking, the channels and their calibration."""

    error = DriverError

    backend: str = 'hardware'
    """hardware | nidaqmx | replay | sim | hammer (a simulated hammer test)."""
    sample_rate_hz: float = 20000.0
    """Samples per second per channel [Hz]."""
    chunk_duration_s: float = 0.05
    """Samples per SignalChunk = rate x this [s]."""
    audio_sensitivity_v_per_pa: float = 0.050
    """Microphone sensitivity of the default channels [V/Pa]."""
    vibration_sensitivity_v_per_g: float = 0.100
    """Accelerometer sensitivity of the default channels [V/g]."""
    input_range_v: float = 10.0
    """DAQ input range (+-V); |x| >= range is clipped."""
    stale_after_s: float = 1.0
    """A stream is stale after this long without a chunk [s]."""
    wait_for_subscribers_s: float = 0.0
    """Replay: wait up to this long for subscribers before the first chunk [s]."""
    diagnostics_period_s: float = 1.0
    """/diagnostics period [s]."""
    qos_depth: int = 200
    """History depth of the signal publishers (at least 50) [chunks]."""
    frame_id: str = 'brake_bench'
    """frame_id of the published chunks."""
    hardware_id: str = 'bench DAQ'
    """hardware_id of the diagnostics."""
    replay_path: str = ''
    """WAV/FLAC or MDF4 file for backend replay; the hammer test file for backend hammer."""
    replay_realtime: bool = True
    """Replay at the file's pace."""
    replay_volts_per_unit_sample: float = 1.0
    """Volts per unit sample of the replayed file."""
    device: str = ''
    """sounddevice input device (name or index; "" = default)."""
    volts_per_full_scale: float = 10.0
    """Hardware: volts at the DAQ input for a full-scale sample."""
    nidaqmx_device: str = 'Dev1'
    """nidaqmx: device whose ai0..aiN are the input_channels."""
    iepe_current_ma: float = 0.0
    """nidaqmx: IEPE excitation (0 = off) [mA]."""
    input_channels: tuple[int, ...] = (-1,)
    """Device or file columns of the channels, in channel order ([-1] = in order)."""
    channel_names: tuple[str, ...] = ('',)
    """N channels: one name per channel ([""] = the two default channels)."""
    channel_kinds: tuple[str, ...] = ('',)
    """microphone | accelerometer | force | other, per channel."""
    channel_sensitivities: tuple[float, ...] = (0.0,)
    """V per channel unit, per channel."""
    channel_units: tuple[str, ...] = ('',)
    """Pa | g or m/s^2 | N | any, per channel."""
    channel_sim_gains_db: tuple[float, ...] = (0.0,)
    """Simulated bench only: each sensor's level against the plant's reference [dB] ([0.0] = none)."""

    def __post_init__(self) -> None:
        _positive(self, ('chunk_duration_s', 'stale_after_s', 'diagnostics_period_s'))
        if not 1000.0 <= self.sample_rate_hz <= MAX_SAMPLE_RATE_HZ:
            msg = f'sample_rate_hz = {self.sample_rate_hz:g} is outside [1000, {MAX_SAMPLE_RATE_HZ:g}] Hz'
            raise DriverError(msg)
        require_non_negative(self, ('wait_for_subscribers_s',), DriverError)

    def named_channels(self) -> list[str]:
        """The configured channel names ([] = the two default channels)."""
        return [n for n in self.channel_names if n]


@dataclass(frozen=True)
class SimulationSettings(NodeSettings):
    """Every tunable of the simulated bench's own node (bench_drivers): seed, pace, clock, plant and truth."""

    error = DriverError

    seed: int = 0
    """The plant's random seed (deterministic runs)."""
    real_time_factor: float = 1.0
    """Simulated seconds per wall second; 0 = as fast as possible."""
    publish_clock: bool = True
    """Publish /clock (the drivers then use sim time)."""
    clock_period_s: float = 0.02
    """/clock every this many simulated seconds [s]."""
    plant_config: str = ''
    """YAML with a `plant:` mapping ("" = built-in defaults)."""
    truth_path: str = ''
    """Truth model YAML ("" = config/sim/truth.yaml)."""
    truth_model: str = ''
    """Override the file's model: auto | cea_engine | instability_map."""
    initial_temperature_c: float = math.nan
    """Disc temperature at start (NaN = the plant config's) [degC]."""
    inject_faults: tuple[str, ...] = ('',)
    """Staged hardware faults "kind@plant_time_s" (tests)."""
    duration_s: float = 0.0
    """Stop the plant after this much simulated time (0 = run until stopped) [s]."""
    max_driver_lag_s: float = 0.075
    """The plant waits while the CAN driver's publishing lags more than this [sim s]."""
    max_driver_wait_s: float = 2.0
    """... but at most this long per chunk [wall s]."""

    def __post_init__(self) -> None:
        _positive(self, ('clock_period_s', 'max_driver_lag_s', 'max_driver_wait_s'))
        if not self.real_time_factor >= 0.0:
            msg = f'real_time_factor = {self.real_time_factor} must be >= 0 (0 = as fast as possible)'
            raise DriverError(msg)
