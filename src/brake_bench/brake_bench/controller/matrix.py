"""Test matrices: the YAML files under config/matrices/, loaded and validated into frozen steps."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import Any

import yaml

from brake_bench.errors import BenchError

# Keys of a step (or of the matrix's `defaults`) that set how the step is run, with their defaults.
# Units are in the names; every value must be a finite number >= 0 unless noted in validate().
_TIMING_KEYS = (
    'settle_tolerance_rpm',
    'settle_time_s',
    'settle_timeout_s',
    'apply_rate_bar_per_s',
    'pressure_tolerance_bar',
    'apply_timeout_s',
    'hold_s',
    'release_rate_bar_per_s',
    'released_below_bar',
    'release_timeout_s',
    'cool_below_c',
    'cool_timeout_s',
)


@dataclass(frozen=True)
class StepTiming:
    """How one brake application is run: settling, application, hold, release and cool-down limits."""

    settle_tolerance_rpm: float = 2.0  # speed counts as settled within this band of the setpoint [rpm]
    settle_time_s: float = 1.0  # ... continuously for this long [s]
    settle_timeout_s: float = 30.0  # fault when the speed has not settled by then [s]
    apply_rate_bar_per_s: float = 2.0  # pressure setpoint ramp rate on application [bar/s]
    pressure_tolerance_bar: float = 0.3  # pressure counts as reached within this band [bar]
    apply_timeout_s: float = 10.0  # fault when the pressure is not reached this long after the ramp [s]
    hold_s: float = 10.0  # hold time at constant pressure: the squeal observation window [s]
    release_rate_bar_per_s: float = 5.0  # pressure setpoint ramp rate on release [bar/s]
    released_below_bar: float = 0.3  # pressure counts as released below this [bar]
    release_timeout_s: float = 10.0  # fault when the pressure is not released by then [s]
    cool_below_c: float = 40.0  # wait after the step until the disc is below this [degC]
    cool_timeout_s: float = 600.0  # fault when the disc has not cooled by then [s]


@dataclass(frozen=True)
class PressureRamp:
    """A piecewise-linear pressure profile over the time since the ramp started (thesis Fig. 5.4)."""

    times_s: tuple[float, ...]
    pressures_bar: tuple[float, ...]

    @property
    def duration_s(self) -> float:
        """Length of the profile [s]."""
        return self.times_s[-1]

    @property
    def max_pressure_bar(self) -> float:
        """Highest pressure of the profile [bar]."""
        return max(self.pressures_bar)

    def pressure_at(self, t_s: float) -> float:
        """Pressure setpoint at t_s seconds into the ramp [bar]; steps allowed (two points at one time)."""
        times, values = self.times_s, self.pressures_bar
        if t_s <= times[0]:
            return values[0]
        if t_s >= times[-1]:
            return values[-1]
        # Last segment whose start is <= t: a repeated time is a step, the later point wins.
        i = max(k for k in range(len(times) - 1) if times[k] <= t_s)
        t0, t1 = times[i], times[i + 1]
        if t1 <= t0:
            return values[i + 1]
        return values[i] + (values[i + 1] - values[i]) * (t_s - t0) / (t1 - t0)


@dataclass(frozen=True)
class Step:
    """One brake application: a disc speed and either a constant pressure or a pressure ramp."""

    index: int
    speed_rpm: float
    pressure_bar: float  # constant hold pressure [bar]; for a ramp its maximum
    timing: StepTiming = field(default_factory=StepTiming)
    ramp: PressureRamp | None = None
    label: str = ''

    @property
    def is_ramp(self) -> bool:
        """Whether this step follows a pressure ramp instead of holding one pressure."""
        return self.ramp is not None

    def describe(self) -> str:
        """One line for status messages, with units."""
        if self.ramp is not None:
            return (
                f'step {self.index}: {self.speed_rpm:g} rpm, pressure ramp 0-{self.pressure_bar:g} bar '
                f'over {self.ramp.duration_s:g} s'
            )
        return f'step {self.index}: {self.speed_rpm:g} rpm, {self.pressure_bar:g} bar for {self.timing.hold_s:g} s'


@dataclass(frozen=True)
class TestMatrix:
    """A named, validated sequence of steps."""

    name: str
    description: str
    steps: tuple[Step, ...]
    source: str = ''  # file the matrix came from

    @property
    def max_pressure_bar(self) -> float:
        """Highest pressure any step commands [bar]."""
        return max(s.pressure_bar for s in self.steps)

    @property
    def max_speed_rpm(self) -> float:
        """Highest speed any step commands [rpm]."""
        return max(s.speed_rpm for s in self.steps)

    def nominal_duration_s(self) -> float:
        """Lower bound of the run time: settling, application, hold or ramp, release; no cool-down [s]."""
        total = 0.0
        for s in self.steps:
            t = s.timing
            total += t.settle_time_s + s.pressure_bar / t.apply_rate_bar_per_s
            total += s.pressure_bar / t.release_rate_bar_per_s
            total += s.ramp.duration_s if s.ramp is not None else t.hold_s
        return total


def _number(value: Any, where: str) -> float:
    """Return value as a finite float, or raise naming where it came from."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        msg = f'{where} must be a number, got {value!r}'
        raise BenchError(msg)
    out = float(value)
    if not math.isfinite(out):
        msg = f'{where} must be finite, got {value!r}'
        raise BenchError(msg)
    return out


def _timing(base: StepTiming, values: Mapping[str, Any], where: str) -> StepTiming:
    """Override base with the timing keys present in values, each checked to be a finite number >= 0."""
    changes: dict[str, float] = {}
    for key in _TIMING_KEYS:
        if key in values:
            v = _number(values[key], f'{where}.{key}')
            if v < 0.0:
                msg = f'{where}.{key} must be >= 0, got {v:g}'
                raise BenchError(msg)
            changes[key] = v
    timing = replace(base, **changes)
    for key in (
        'apply_rate_bar_per_s',
        'release_rate_bar_per_s',
        'settle_timeout_s',
        'apply_timeout_s',
        'release_timeout_s',
        'cool_timeout_s',
    ):
        if getattr(timing, key) <= 0.0:
            msg = f'{where}.{key} must be > 0, got {getattr(timing, key):g}'
            raise BenchError(msg)
    return timing


def _ramp(points: Any, where: str) -> PressureRamp:
    """Parse a list of [time_s, pressure_bar] points starting at 0 s with non-decreasing times."""
    if not isinstance(points, Sequence) or isinstance(points, str) or len(points) < 2:
        msg = f'{where} must be a list of at least two [time_s, pressure_bar] points, got {points!r}'
        raise BenchError(msg)
    times: list[float] = []
    pressures: list[float] = []
    for k, point in enumerate(points):
        if not isinstance(point, Sequence) or isinstance(point, str) or len(point) != 2:
            msg = f'{where}[{k}] must be [time_s, pressure_bar], got {point!r}'
            raise BenchError(msg)
        t = _number(point[0], f'{where}[{k}].time_s')
        p = _number(point[1], f'{where}[{k}].pressure_bar')
        if p < 0.0:
            msg = f'{where}[{k}].pressure_bar must be >= 0, got {p:g}'
            raise BenchError(msg)
        if times and t < times[-1]:
            msg = f'{where}[{k}].time_s must not decrease, got {t:g} after {times[-1]:g}'
            raise BenchError(msg)
        times.append(t)
        pressures.append(p)
    if times[0] != 0.0:
        msg = f'{where}[0].time_s must be 0, got {times[0]:g}'
        raise BenchError(msg)
    if times[-1] <= 0.0:
        msg = f'{where} must last longer than 0 s'
        raise BenchError(msg)
    return PressureRamp(tuple(times), tuple(pressures))


_STEP_KEYS = {'speed_rpm', 'pressure_bar', 'ramp', 'label', *_TIMING_KEYS}
_MATRIX_KEYS = {'name', 'description', 'defaults', 'steps', 'grid'}
_GRID_KEYS = {'pressures_bar', 'speeds_rpm', 'repeats'}


def _unknown(values: Mapping[str, Any], allowed: set[str], where: str) -> None:
    """Refuse keys that are not allowed, so a typo never silently falls back to a default."""
    extra = sorted(set(values) - allowed)
    if extra:
        msg = f'{where}: unknown key(s) {", ".join(map(repr, extra))}; allowed: {", ".join(sorted(allowed))}'
        raise BenchError(msg)


def _grid_steps(grid: Any, where: str) -> list[dict[str, Any]]:
    """Expand a grid into steps in the thesis's order: for each pressure, speeds from highest to lowest."""
    if not isinstance(grid, Mapping):
        msg = f'{where} must be a mapping with pressures_bar and speeds_rpm, got {grid!r}'
        raise BenchError(msg)
    _unknown(grid, _GRID_KEYS, where)
    for key in ('pressures_bar', 'speeds_rpm'):
        if not isinstance(grid.get(key), Sequence) or isinstance(grid.get(key), str) or not grid.get(key):
            msg = f'{where}.{key} must be a non-empty list, got {grid.get(key)!r}'
            raise BenchError(msg)
    pressures = [_number(p, f'{where}.pressures_bar[{k}]') for k, p in enumerate(grid['pressures_bar'])]
    speeds = [_number(v, f'{where}.speeds_rpm[{k}]') for k, v in enumerate(grid['speeds_rpm'])]
    repeats = grid.get('repeats', 1)
    if isinstance(repeats, bool) or not isinstance(repeats, int) or repeats < 1:
        msg = f'{where}.repeats must be an integer >= 1, got {repeats!r}'
        raise BenchError(msg)
    return [
        {'pressure_bar': p, 'speed_rpm': v}
        for p in pressures
        for v in sorted(speeds, reverse=True)
        for _ in range(repeats)
    ]


def parse_matrix(data: Any, source: str = '') -> TestMatrix:
    """Validate a matrix given as parsed YAML; raises BenchError naming the field and value at fault."""
    where = source or 'matrix'
    if not isinstance(data, Mapping):
        msg = f'{where}: a test matrix must be a mapping, got {type(data).__name__}'
        raise BenchError(msg)
    _unknown(data, _MATRIX_KEYS, where)
    name = data.get('name')
    if not isinstance(name, str) or not name.strip():
        msg = f'{where}: name must be a non-empty string, got {name!r}'
        raise BenchError(msg)
    description = data.get('description', '')
    if not isinstance(description, str):
        msg = f'{where}: description must be a string, got {description!r}'
        raise BenchError(msg)
    defaults_raw = data.get('defaults', {}) or {}
    if not isinstance(defaults_raw, Mapping):
        msg = f'{where}: defaults must be a mapping, got {defaults_raw!r}'
        raise BenchError(msg)
    _unknown(defaults_raw, set(_TIMING_KEYS), f'{where}: defaults')
    defaults = _timing(StepTiming(), defaults_raw, 'defaults')

    raw_steps: list[Any] = []
    if 'grid' in data:
        raw_steps.extend(_grid_steps(data['grid'], 'grid'))
    steps_raw = data.get('steps', []) or []
    if not isinstance(steps_raw, Sequence) or isinstance(steps_raw, str):
        msg = f'{where}: steps must be a list, got {steps_raw!r}'
        raise BenchError(msg)
    raw_steps.extend(steps_raw)
    if not raw_steps:
        msg = f'{where}: the matrix has no steps (give steps or grid)'
        raise BenchError(msg)

    steps: list[Step] = []
    for index, raw in enumerate(raw_steps):
        sw = f'steps[{index}]'
        if not isinstance(raw, Mapping):
            msg = f'{where}: {sw} must be a mapping, got {raw!r}'
            raise BenchError(msg)
        _unknown(raw, _STEP_KEYS, f'{where}: {sw}')
        if 'speed_rpm' not in raw:
            msg = f'{where}: {sw}.speed_rpm is missing'
            raise BenchError(msg)
        speed = _number(raw['speed_rpm'], f'{sw}.speed_rpm')
        if speed < 0.0:
            msg = f'{where}: {sw}.speed_rpm must be >= 0, got {speed:g}'
            raise BenchError(msg)
        ramp = _ramp(raw['ramp'], f'{sw}.ramp') if 'ramp' in raw else None
        if ramp is not None and 'pressure_bar' in raw:
            msg = f'{where}: {sw} gives both pressure_bar and ramp; give one'
            raise BenchError(msg)
        if ramp is None:
            if 'pressure_bar' not in raw:
                msg = f'{where}: {sw}.pressure_bar is missing (or give a ramp)'
                raise BenchError(msg)
            pressure = _number(raw['pressure_bar'], f'{sw}.pressure_bar')
            if pressure <= 0.0:
                msg = f'{where}: {sw}.pressure_bar must be > 0, got {pressure:g}'
                raise BenchError(msg)
        else:
            pressure = ramp.max_pressure_bar
        label = raw.get('label', '')
        if not isinstance(label, str):
            msg = f'{where}: {sw}.label must be a string, got {label!r}'
            raise BenchError(msg)
        timing = _timing(defaults, raw, sw)
        steps.append(Step(index=index, speed_rpm=speed, pressure_bar=pressure, timing=timing, ramp=ramp, label=label))
    return TestMatrix(name=name.strip(), description=description.strip(), steps=tuple(steps), source=source)


def resolve_matrix_path(spec: str, matrices_dir: Path) -> Path:
    """Map a StartRun `matrix` field (a name under matrices_dir, or a path to a YAML file) to a file."""
    if not spec.strip():
        msg = 'matrix must name a matrix under config/matrices/ or a YAML path, got an empty string'
        raise BenchError(msg)
    candidate = Path(spec).expanduser()
    if candidate.suffix in {'.yaml', '.yml'} or candidate.is_absolute() or '/' in spec:
        if not candidate.is_file():
            msg = f'matrix file {str(candidate)!r} does not exist'
            raise BenchError(msg)
        return candidate
    path = matrices_dir / f'{spec}.yaml'
    if not path.is_file():
        known = ', '.join(sorted(p.stem for p in matrices_dir.glob('*.yaml'))) or 'none'
        msg = f'matrix {spec!r} not found in {matrices_dir} (known: {known})'
        raise BenchError(msg)
    return path


def load_matrix(spec: str, matrices_dir: Path) -> TestMatrix:
    """Load and validate a matrix by name or path; raises BenchError naming the file, field and value."""
    path = resolve_matrix_path(spec, matrices_dir)
    try:
        data = yaml.safe_load(path.read_text(encoding='utf-8'))
    except yaml.YAMLError as exc:
        msg = f'matrix file {path}: not valid YAML: {exc}'
        raise BenchError(msg) from exc
    return parse_matrix(data, source=str(path))


def timing_fields() -> tuple[str, ...]:
    """Names of the per-step timing keys a matrix may set (for docs and error messages)."""
    return tuple(f.name for f in fields(StepTiming))
