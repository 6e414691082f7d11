"""Settings of the bench controller node: its rates, staleness limits, matrix bounds and watched diagnostics.

The field names are the node's ROS parameters (config/bench.yaml, section bench_controller); the limits on
pressure, speed and temperature are not here but in config/limits.yaml, the one set the drivers enforce too.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from bench_config.matrix import MatrixBounds
from bench_config.settings import NodeSettings, require_positive
from brake_bench.errors import BenchError

POSITIVE = (
    'update_rate_hz',
    'status_rate_hz',
    'stale_pressure_s',
    'stale_speed_s',
    'stale_temperature_s',
    'setpoint_timeout_s',
    'setpoint_refresh_s',
    'clock_stale_s',
    'max_bench_time_s',
    'shutdown_release_timeout_s',
)


@dataclass(frozen=True)
class ControllerSettings(NodeSettings):
    """Every tunable of bench_controller; checked when built, a bad value named with its parameter."""

    update_rate_hz: float = 20.0
    """Sequencing and interlock check rate (steady clock) [Hz]."""
    status_rate_hz: float = 4.0
    """/bench/status at least this often, and on every change [Hz]."""
    stale_pressure_s: float = 0.5
    """Interlock: no /bench/pressure for this long [s]."""
    stale_speed_s: float = 0.5
    """Interlock: no /bench/operating_point (speed) for this long [s]."""
    stale_temperature_s: float = 2.0
    """Interlock: no /bench/disc_temperature for this long [s]."""
    setpoint_timeout_s: float = 1.0
    """A /bench/set_setpoints call not answered by then is given up [s]."""
    setpoint_refresh_s: float = 0.5
    """Setpoints are re-sent at least this often while commanded [s]."""
    clock_stale_s: float = 0.75
    """Interlock (sim time only): /clock not advancing for this long, wall time [s]."""
    max_bench_time_s: float = MatrixBounds.max_bench_time_s
    """Bound on a matrix's nominal bench time without cool-down [s]."""
    shutdown_release_timeout_s: float = 5.0
    """On exit: wait this long for the drivers to report the release [s]."""
    max_steps: int = MatrixBounds.max_steps
    """Bound on brake applications per matrix."""
    max_matrix_bytes: int = MatrixBounds.max_file_bytes
    """Bound on a matrix file's size [bytes]."""
    trip_on_stale_flag: bool = False
    """Also trip on OperatingPoint.stale (the drivers' own, much shorter limits)."""
    matrix_dirs: tuple[str, ...] = ('',)
    """Absolute folders a matrix name is looked up in ("" = config/matrices)."""
    watch_diagnostics: tuple[str, ...] = ('',)
    """/diagnostics status name prefixes whose ERROR/STALE trips ("" = every status)."""
    ignore_diagnostics: tuple[str, ...] = ('bench_controller', 'bench_recorder', 'bench_player')
    """/diagnostics status name prefixes never tripped on."""

    def __post_init__(self) -> None:
        require_positive(self, POSITIVE, BenchError)
        for name in ('max_steps', 'max_matrix_bytes'):
            if getattr(self, name) <= 0:
                msg = f'parameter {name} = {getattr(self, name)!r} must be an integer > 0'
                raise BenchError(msg)
        for d in self.matrix_dirs:
            if d and not Path(d).is_absolute():
                msg = f'parameter matrix_dirs: {d!r} must be an absolute folder ("" = config/matrices)'
                raise BenchError(msg)

    def bounds(self) -> MatrixBounds:
        """The bounds a matrix is checked against before it is expanded."""
        return MatrixBounds(self.max_steps, self.max_bench_time_s, self.max_matrix_bytes)
