"""Test matrices (config/matrices/*.yaml): the one strict parser, with bounds checked before anything is expanded.

A matrix names its steps explicitly (`steps`) and/or as a full-factorial `grid`; `repeats` (matrix-wide, per step
or per grid) repeats an application. Files are found by name only, in the folders a caller allows, and read
size-bounded; a refusal names the file, the field and the value, never other content of the file.
"""

from __future__ import annotations

import math
import re
import reprlib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import Any

import yaml

from bench_config.errors import BenchError

# Keys of a step (or of the matrix's `defaults`) that set how the step is run; every value a finite number >= 0.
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
_POSITIVE_TIMING = (
    'apply_rate_bar_per_s',
    'release_rate_bar_per_s',
    'settle_timeout_s',
    'apply_timeout_s',
    'release_timeout_s',
    'cool_timeout_s',
)
_STEP_KEYS = {'speed_rpm', 'pressure_bar', 'ramp', 'label', 'disc_temperature_c', 'repeats', *_TIMING_KEYS}
_MATRIX_KEYS = {'name', 'description', 'defaults', 'steps', 'grid', 'repeats'}
_GRID_KEYS = {'pressures_bar', 'speeds_rpm', 'temperatures_c', 'repeats'}
_NAME = re.compile(r'[A-Za-z0-9][A-Za-z0-9_.-]{0,99}')
_SUFFIXES = ('.yaml', '.yml')

_SHOW = reprlib.Repr()
_SHOW.maxstring = 40
_SHOW.maxother = 40
_SHOW.maxlist = _SHOW.maxtuple = _SHOW.maxdict = 4
_SHOW.maxlevel = 2


def _show(value: Any) -> str:
    """A short repr of a value for a message: a huge or deeply nested value cannot flood the reply."""
    return _SHOW.repr(value)


@dataclass(frozen=True)
class MatrixBounds:
    """What a matrix may ask of the bench; checked before a grid is expanded or a file is read whole."""

    max_steps: int = 5000  # brake applications (a full SAE J2521 matrix has ~2,000; the thesis campaign 63)
    max_bench_time_s: float = 72 * 3600.0  # nominal bench time without cool-down [s]
    max_file_bytes: int = 256 * 1024  # matrix file size [bytes]

    def __post_init__(self) -> None:
        """Refuse bounds that are not positive."""
        for name in ('max_steps', 'max_bench_time_s', 'max_file_bytes'):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                msg = f'matrix bound {name} must be a finite number > 0, got {value!r}'
                raise BenchError(msg)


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
class MatrixStep:
    """One brake application: a disc speed and either a constant pressure or a pressure ramp."""

    index: int
    speed_rpm: float
    pressure_bar: float  # constant hold pressure [bar]; for a ramp its maximum
    timing: StepTiming = field(default_factory=StepTiming)
    ramp: PressureRamp | None = None
    label: str = ''
    disc_temperature_c: float | None = None  # disc temperature to condition to before the application [degC]
    repeat: int = 0  # which repetition of its cell this application is (0 = first)
    file_step: int | None = None  # position in the file's `steps` list (None: a grid point)
    grid_point: tuple[int, int, int | None] | None = None  # (pressures_bar, speeds_rpm, temperatures_c) positions

    def field(self, key: str) -> str:
        """Where the file writes `key` of this step, for messages (steps as written: repeats do not count).

        `steps[3].pressure_bar` for an entry of `steps`; for a grid row `grid.pressures_bar[1] (grid point 4 bar,
        80 rpm)`, its timing keys as `defaults.<key>` (a grid row's timing comes from `defaults`).
        """
        if self.grid_point is None:
            return f'steps[{self.file_step if self.file_step is not None else self.index}].{key}'
        i, j, k = self.grid_point
        named = {'pressure_bar': f'grid.pressures_bar[{i}]', 'speed_rpm': f'grid.speeds_rpm[{j}]'}
        if k is not None:
            named['disc_temperature_c'] = f'grid.temperatures_c[{k}]'
        point = f'{self.pressure_bar:g} bar, {self.speed_rpm:g} rpm'
        if self.disc_temperature_c is not None:
            point += f', {self.disc_temperature_c:g} degC'
        return f'{named.get(key, f"defaults.{key}")} (grid point {point})'

    @property
    def is_ramp(self) -> bool:
        """Whether this step follows a pressure ramp instead of holding one pressure."""
        return self.ramp is not None

    def nominal_duration_s(self) -> float:
        """Settling, application, hold or ramp, release; no cool-down [s]."""
        t = self.timing
        hold = self.ramp.duration_s if self.ramp is not None else t.hold_s
        return (
            t.settle_time_s + self.pressure_bar / t.apply_rate_bar_per_s + self.pressure_bar / t.release_rate_bar_per_s
        ) + hold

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
    """A named, validated sequence of steps (repeats expanded, one step per brake application)."""

    __test__ = False  # not a pytest test class

    name: str
    description: str
    steps: tuple[MatrixStep, ...]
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
        return sum(s.nominal_duration_s() for s in self.steps)


def _number(value: Any, where: str) -> float:
    """Return value as a finite float, or raise naming where it came from."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        msg = f'{where} must be a number, got {_show(value)}'
        raise BenchError(msg)
    out = float(value)
    if not math.isfinite(out):
        msg = f'{where} must be finite, got {_show(value)}'
        raise BenchError(msg)
    return out


def _count(value: Any, where: str) -> int:
    """A repeat count: an integer >= 1."""
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        msg = f'{where} must be an integer >= 1, got {_show(value)}'
        raise BenchError(msg)
    return value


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
    for key in _POSITIVE_TIMING:
        if getattr(timing, key) <= 0.0:
            msg = f'{where}.{key} must be > 0, got {getattr(timing, key):g}'
            raise BenchError(msg)
    return timing


def _ramp(points: Any, where: str) -> PressureRamp:
    """Parse a list of [time_s, pressure_bar] points starting at 0 s with non-decreasing times."""
    if not isinstance(points, Sequence) or isinstance(points, str) or len(points) < 2:
        msg = f'{where} must be a list of at least two [time_s, pressure_bar] points, got {_show(points)}'
        raise BenchError(msg)
    times: list[float] = []
    pressures: list[float] = []
    for k, point in enumerate(points):
        if not isinstance(point, Sequence) or isinstance(point, str) or len(point) != 2:
            msg = f'{where}[{k}] must be [time_s, pressure_bar], got {_show(point)}'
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


def _unknown(values: Mapping[str, Any], allowed: set[str], where: str) -> None:
    """Refuse keys that are not allowed, so a typo never silently falls back to a default."""
    extra = sorted(str(k) for k in set(values) - allowed)
    if extra:
        shown = ', '.join(_show(k) for k in extra[:5]) + (', ...' if len(extra) > 5 else '')
        msg = f'{where}: unknown key(s) {shown}; allowed: {", ".join(sorted(allowed))}'
        raise BenchError(msg)


def _number_list(values: Any, where: str) -> list[float]:
    """A non-empty list of finite numbers."""
    if not isinstance(values, Sequence) or isinstance(values, str) or not values:
        msg = f'{where} must be a non-empty list, got {_show(values)}'
        raise BenchError(msg)
    return [_number(v, f'{where}[{k}]') for k, v in enumerate(values)]


@dataclass(frozen=True)
class _Cell:
    """A step before repeats are expanded."""

    step: MatrixStep
    repeats: int


def _step(raw: Any, index: int, defaults: StepTiming, repeats: int, where: str) -> _Cell:
    """Validate entry `index` of the file's `steps` list; messages name the file and that position."""
    sw = f'steps[{index}]'
    if not isinstance(raw, Mapping):
        msg = f'{where}: {sw} must be a mapping, got {_show(raw)}'
        raise BenchError(msg)
    _unknown(raw, _STEP_KEYS, f'{where}: {sw}')
    if 'speed_rpm' not in raw:
        msg = f'{where}: {sw}.speed_rpm is missing'
        raise BenchError(msg)
    speed = _number(raw['speed_rpm'], f'{where}: {sw}.speed_rpm')
    if speed < 0.0:
        msg = f'{where}: {sw}.speed_rpm must be >= 0, got {speed:g}'
        raise BenchError(msg)
    ramp = _ramp(raw['ramp'], f'{where}: {sw}.ramp') if 'ramp' in raw else None
    if ramp is not None and 'pressure_bar' in raw:
        msg = f'{where}: {sw} gives both pressure_bar and ramp; give one'
        raise BenchError(msg)
    if ramp is None:
        if 'pressure_bar' not in raw:
            msg = f'{where}: {sw}.pressure_bar is missing (or give a ramp)'
            raise BenchError(msg)
        pressure = _number(raw['pressure_bar'], f'{where}: {sw}.pressure_bar')
        if pressure <= 0.0:
            msg = f'{where}: {sw}.pressure_bar must be > 0, got {pressure:g}'
            raise BenchError(msg)
    else:
        pressure = ramp.max_pressure_bar
    label = raw.get('label', '')
    if not isinstance(label, str):
        msg = f'{where}: {sw}.label must be a string, got {_show(label)}'
        raise BenchError(msg)
    temperature = raw.get('disc_temperature_c')
    if temperature is not None:
        temperature = _number(temperature, f'{where}: {sw}.disc_temperature_c')
    step = MatrixStep(
        index=index,
        speed_rpm=speed,
        pressure_bar=pressure,
        timing=_timing(defaults, raw, f'{where}: {sw}'),
        ramp=ramp,
        label=label,
        disc_temperature_c=temperature,
        file_step=index,
    )
    return _Cell(step, _count(raw.get('repeats', repeats), f'{where}: {sw}.repeats'))


def _grid(grid: Any, defaults: StepTiming, repeats: int, bounds: MatrixBounds, where: str) -> list[_Cell]:
    """Validate a grid and expand it in the thesis's order (temperature, pressure, speed decreasing).

    The number of applications is checked against the bounds from the list lengths before the grid is expanded.
    """
    if not isinstance(grid, Mapping):
        msg = f'{where}: grid must be a mapping with pressures_bar and speeds_rpm, got {_show(grid)}'
        raise BenchError(msg)
    _unknown(grid, _GRID_KEYS, f'{where}: grid')
    pressures = _number_list(grid.get('pressures_bar'), f'{where}: grid.pressures_bar')
    speeds = _number_list(grid.get('speeds_rpm'), f'{where}: grid.speeds_rpm')
    temperatures: list[float | None] = [None]
    if grid.get('temperatures_c') is not None:
        temperatures = list(_number_list(grid['temperatures_c'], f'{where}: grid.temperatures_c'))
    for i, p in enumerate(pressures):
        if p <= 0.0:
            msg = f'{where}: grid.pressures_bar[{i}] must be > 0, got {p:g}'
            raise BenchError(msg)
    for j, v in enumerate(speeds):
        if v < 0.0:
            msg = f'{where}: grid.speeds_rpm[{j}] must be >= 0, got {v:g}'
            raise BenchError(msg)
    reps = _count(grid.get('repeats', repeats), f'{where}: grid.repeats')
    count = len(pressures) * len(speeds) * len(temperatures) * reps
    if count > bounds.max_steps:
        msg = (
            f'{where}: grid gives {len(pressures)} pressures x {len(speeds)} speeds x {len(temperatures)} '
            f'temperatures x {reps} repeats = {count} brake applications, more than the bound {bounds.max_steps}'
        )
        raise BenchError(msg)
    by_speed = sorted(range(len(speeds)), key=lambda j: -speeds[j])  # speed decreasing, ties in file order
    return [
        _Cell(
            MatrixStep(
                index=0,
                speed_rpm=speeds[j],
                pressure_bar=p,
                timing=defaults,
                disc_temperature_c=t,
                grid_point=(i, j, None if t is None else k),
            ),
            reps,
        )
        for k, t in enumerate(temperatures)
        for i, p in enumerate(pressures)
        for j in by_speed
    ]


def parse_matrix(data: Any, source: str = '', bounds: MatrixBounds | None = None) -> TestMatrix:
    """Validate a matrix given as parsed YAML; raises BenchError naming the field and value at fault.

    The count of brake applications and the nominal bench time are checked against `bounds` before repeats
    and grids are expanded into steps.
    """
    bounds = bounds or MatrixBounds()
    where = source or 'matrix'
    if not isinstance(data, Mapping):
        msg = f'{where}: a test matrix must be a mapping, got {type(data).__name__}'
        raise BenchError(msg)
    _unknown(data, _MATRIX_KEYS, where)
    name = data.get('name')
    if not isinstance(name, str) or not name.strip():
        msg = f'{where}: name must be a non-empty string, got {_show(name)}'
        raise BenchError(msg)
    description = data.get('description', '')
    if not isinstance(description, str):
        msg = f'{where}: description must be a string, got {_show(description)}'
        raise BenchError(msg)
    defaults_raw = data.get('defaults', {}) or {}
    if not isinstance(defaults_raw, Mapping):
        msg = f'{where}: defaults must be a mapping, got {_show(defaults_raw)}'
        raise BenchError(msg)
    _unknown(defaults_raw, set(_TIMING_KEYS), f'{where}: defaults')
    defaults = _timing(StepTiming(), defaults_raw, f'{where}: defaults')
    repeats = _count(data.get('repeats', 1), f'{where}: repeats')

    cells: list[_Cell] = []
    if 'grid' in data:
        cells.extend(_grid(data['grid'], defaults, repeats, bounds, where))
    steps_raw = data.get('steps', []) or []
    if not isinstance(steps_raw, Sequence) or isinstance(steps_raw, str):
        msg = f'{where}: steps must be a list, got {_show(steps_raw)}'
        raise BenchError(msg)
    if len(steps_raw) > bounds.max_steps:
        msg = f'{where}: steps lists {len(steps_raw)} brake applications, more than the bound {bounds.max_steps}'
        raise BenchError(msg)
    cells.extend(_step(raw, k, defaults, repeats, where) for k, raw in enumerate(steps_raw))
    if not cells:
        msg = f'{where}: the matrix has no steps (give steps or grid)'
        raise BenchError(msg)

    count = sum(c.repeats for c in cells)
    if count > bounds.max_steps:
        msg = f'{where}: {count} brake applications (repeats included), more than the bound {bounds.max_steps}'
        raise BenchError(msg)
    bench_time_s = sum(c.step.nominal_duration_s() * c.repeats for c in cells)
    if bench_time_s > bounds.max_bench_time_s:
        msg = (
            f'{where}: at least {bench_time_s / 3600:.1f} h of bench time without cool-down, more than the bound '
            f'{bounds.max_bench_time_s / 3600:g} h'
        )
        raise BenchError(msg)
    expanded = ((c.step, r) for c in cells for r in range(c.repeats))
    steps = [replace(step, index=k, repeat=r) for k, (step, r) in enumerate(expanded)]
    return TestMatrix(name=name.strip(), description=description.strip(), steps=tuple(steps), source=source)


def _check_name(name: str) -> str:
    """The stem of a matrix name: letters, digits, `_ . -`, no path; `.yaml`/`.yml` may be given."""
    stem = name[: -len(s)] if (s := next((x for x in _SUFFIXES if name.endswith(x)), '')) else name
    if not _NAME.fullmatch(stem):
        msg = (
            f'matrix {_show(name)} is not a matrix name: give the name of a file in the matrix folders '
            '(letters, digits, _ . -, at most 100 characters; no path, no ~ or ..)'
        )
        raise BenchError(msg)
    return stem


def find_matrix(name: str, folders: Sequence[Path]) -> Path:
    """The file of matrix `name` in the first of the folders that holds it; never a path outside them."""
    stem = _check_name(name)
    for folder in folders:
        base = folder.resolve()
        for suffix in _SUFFIXES:
            candidate = (base / f'{stem}{suffix}').resolve()
            if candidate.parent == base and candidate.is_file():
                return candidate
    known = sorted({p.stem for f in folders if f.is_dir() for p in f.iterdir() if p.suffix in _SUFFIXES})
    listed = ', '.join(known[:20]) + (', ...' if len(known) > 20 else '') if known else 'none'
    msg = f'matrix {stem!r} not found in {", ".join(str(f) for f in folders)} (known: {listed})'
    raise BenchError(msg)


def read_matrix_file(path: Path, bounds: MatrixBounds | None = None) -> TestMatrix:
    """Read and validate one matrix file, at most bounds.max_file_bytes of it; errors name the file, not its text."""
    bounds = bounds or MatrixBounds()
    try:
        with Path(path).open('rb') as f:
            blob = f.read(bounds.max_file_bytes + 1)
    except OSError as exc:
        msg = f'matrix file {path}: cannot be read ({exc.strerror or type(exc).__name__})'
        raise BenchError(msg) from exc
    if len(blob) > bounds.max_file_bytes:
        msg = f'matrix file {path}: larger than the bound {bounds.max_file_bytes} bytes'
        raise BenchError(msg)
    try:
        text = blob.decode('utf-8')
    except UnicodeDecodeError as exc:
        msg = f'matrix file {path}: not UTF-8 text (invalid byte at offset {exc.start})'
        raise BenchError(msg) from exc
    try:
        data = yaml.load(text, Loader=getattr(yaml, 'CSafeLoader', yaml.SafeLoader))  # a safe loader
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark
        at = f' at line {mark.line + 1}, column {mark.column + 1}' if mark is not None else ''
        msg = f'matrix file {path}: not valid YAML{at}: {exc.problem or "parse error"}'
        raise BenchError(msg) from exc
    except (yaml.YAMLError, RecursionError) as exc:
        msg = f'matrix file {path}: not valid YAML ({type(exc).__name__})'
        raise BenchError(msg) from exc
    return parse_matrix(data, source=str(path), bounds=bounds)


def load_matrix(name: str, folders: Sequence[Path], bounds: MatrixBounds | None = None) -> TestMatrix:
    """Find matrix `name` in the allowed folders and read it; raises BenchError naming the file, field and value."""
    return read_matrix_file(find_matrix(name, folders), bounds)


def timing_fields() -> tuple[str, ...]:
    """Names of the per-step timing keys a matrix may set (for docs and error messages)."""
    return tuple(f.name for f in fields(StepTiming))
