"""The bench's interlock limits (config/limits.yaml): one set, read once per process, for controller and drivers."""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, fields
from pathlib import Path

import yaml

from bench_config.errors import BenchError
from bench_config.paths import config_path

LIMITS_FILE = 'limits.yaml'


@dataclass(frozen=True)
class BenchLimits:
    """What the actuators may be commanded to and what the measurements may reach."""

    max_pressure_bar: float = 8.0  # over-pressure; no setpoint above it is accepted [bar]
    max_speed_rpm: float = 400.0  # over-speed; no setpoint above it is accepted [rpm]
    max_temperature_c: float = 150.0  # over-temperature of the disc [degC]
    released_below_bar: float = 0.3  # the brake counts as released below this pressure [bar]

    def __post_init__(self) -> None:
        """Refuse a limit that is not a finite number > 0, or a release threshold above the pressure limit."""
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value) or value <= 0:
                msg = f'interlock limit {f.name} must be a finite number > 0, got {value!r}'
                raise BenchError(msg)
        if self.released_below_bar >= self.max_pressure_bar:
            msg = (
                f'interlock limit released_below_bar {self.released_below_bar:g} bar must be below '
                f'max_pressure_bar {self.max_pressure_bar:g} bar'
            )
            raise BenchError(msg)


def parse_limits(data: object, source: str) -> BenchLimits:
    """Validate the limits mapping; every field must be given (a missing limit is never defaulted)."""
    if not isinstance(data, dict):
        msg = f'{source}: expected a mapping of limits, got {type(data).__name__}'
        raise BenchError(msg)
    names = {f.name for f in fields(BenchLimits)}
    unknown = sorted(str(k) for k in set(data) - names)
    missing = sorted(names - set(data))
    if unknown or missing:
        msg = f'{source}: unknown key(s) {unknown}, missing key(s) {missing}; expected {sorted(names)}'
        raise BenchError(msg)
    try:
        return BenchLimits(**data)
    except BenchError as exc:
        msg = f'{source}: {exc}'
        raise BenchError(msg) from exc


@functools.cache
def load_limits(path: Path | None = None) -> BenchLimits:
    """The limits from `path` (default config/limits.yaml), read once per process and path."""
    path = Path(path) if path is not None else config_path(LIMITS_FILE)
    try:
        data = yaml.safe_load(path.read_text(encoding='utf-8'))
    except (OSError, UnicodeDecodeError, yaml.YAMLError) as exc:
        msg = f'{path}: cannot read the interlock limits ({type(exc).__name__})'
        raise BenchError(msg) from exc
    return parse_limits(data, str(path))
