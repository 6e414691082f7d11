"""The simulated bench's "truth": which modes are unstable, and how fast they grow, at an operating point.

Two models stand behind one small interface (`TruthModel.modes`): the CEA engine of `cea_predictor`
run with the truth effects switched on (the final plant), and a configured instability map (a stand-in
and a fallback when the engine is absent). Both come from config/sim/truth.yaml.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

import yaml

from bench_config import config_path
from bench_config.errors import BenchError
from bench_config.files import read_text
from brake_bench_drivers.errors import DriverError


@dataclass(frozen=True)
class TruthMode:
    """One mode of the real brake: frequency [Hz], growth rate [1/s] (> 0 unstable), label, disc share [0..1]."""

    frequency_hz: float
    growth_per_s: float
    label: str
    disc_participation: float
    occurrence_probability: float = 1.0  # share of brake applications in which the mode can go unstable


class TruthModel(Protocol):
    """What the plant asks of its truth: all modes it tracks, in a fixed order, at an operating point."""

    name: str

    def modes(self, pressure_bar: float, speed_rpm: float, disc_temperature_c: float) -> tuple[TruthMode, ...]:
        """The modes (stable and unstable) at this operating point, always the same number and order."""
        ...


def _window(x: float, low: float, peak: float, high: float) -> float:
    """1 at the peak, 0 at the window edges, negative outside (down to -1): a smooth stability margin."""
    half = (peak - low) if x < peak else (high - peak)
    if half <= 0.0:
        return -1.0
    return max(-1.0, 1.0 - ((x - peak) / half) ** 2)


@dataclass(frozen=True)
class MapMode:
    """A mode of the instability map: unstable inside its pressure/speed/temperature window."""

    label: str
    frequency_hz: float
    disc_participation: float
    growth_max_per_s: float  # growth rate at the window's peak
    pressure_bar: tuple[float, float, float]  # low, peak, high: unstable strictly inside (low, high)
    speed_rpm: tuple[float, float, float]
    temperature_c: tuple[float, float, float] = (-50.0, 60.0, 400.0)
    reference_pressure_bar: float = 4.0
    frequency_per_bar_hz: float = 0.0  # frequency drift with pressure (contact stiffness)
    reference_temperature_c: float = 35.0
    frequency_per_c_hz: float = 0.0  # frequency drift with temperature (pad modulus)
    occurrence_probability: float = 1.0  # share of applications whose pads/contact let this mode go unstable

    def growth(self, pressure_bar: float, speed_rpm: float, disc_temperature_c: float) -> float:
        """Growth rate [1/s]: growth_max times the smallest of the three window margins (a stable mode stays stable)."""
        if self.growth_max_per_s <= 0.0:
            return self.growth_max_per_s
        margin = min(
            _window(pressure_bar, *self.pressure_bar),
            _window(speed_rpm, *self.speed_rpm),
            _window(disc_temperature_c, *self.temperature_c),
        )
        return self.growth_max_per_s * margin

    def frequency(self, pressure_bar: float, disc_temperature_c: float) -> float:
        """Frequency [Hz] drifting linearly with pressure and temperature."""
        return (
            self.frequency_hz
            + self.frequency_per_bar_hz * (pressure_bar - self.reference_pressure_bar)
            + self.frequency_per_c_hz * (disc_temperature_c - self.reference_temperature_c)
        )


class InstabilityMap:
    """Truth from a configured map of mode windows (no CEA): the stand-in for the engine."""

    name = 'instability_map'

    def __init__(self, modes: Sequence[MapMode]) -> None:
        """Hold the map's modes, sorted by frequency."""
        if not modes:
            msg = 'instability_map: no modes configured'
            raise DriverError(msg)
        self._modes = tuple(sorted(modes, key=lambda m: m.frequency_hz))

    def modes(self, pressure_bar: float, speed_rpm: float, disc_temperature_c: float) -> tuple[TruthMode, ...]:
        """Every map mode with its growth rate and drifted frequency at this operating point."""
        return tuple(
            TruthMode(
                m.frequency(pressure_bar, disc_temperature_c),
                m.growth(pressure_bar, speed_rpm, disc_temperature_c),
                m.label,
                m.disc_participation,
                m.occurrence_probability,
            )
            for m in self._modes
        )

    @classmethod
    def from_list(cls, entries: Sequence[Mapping[str, Any]]) -> InstabilityMap:
        """Build from YAML entries; name the entry and key on bad input."""
        modes = []
        for i, entry in enumerate(entries):
            where = f'instability_map[{i}]'
            try:
                kwargs = dict(entry)
                for key in ('pressure_bar', 'speed_rpm', 'temperature_c'):
                    if key in kwargs:
                        window = tuple(float(v) for v in kwargs[key])
                        if len(window) != 3 or not window[0] <= window[1] <= window[2]:
                            msg = f'{where}.{key} = {kwargs[key]!r} must be [low, peak, high], ascending'
                            raise DriverError(msg)
                        kwargs[key] = window
                modes.append(MapMode(**kwargs))
            except TypeError as exc:
                msg = f'{where}: {exc}'
                raise DriverError(msg) from exc
        return cls(modes)


@dataclass(frozen=True)
class _Placeholder:
    """A slot's stand-in where its label has fewer modes at a point than at the reference (stable)."""

    frequency_hz: float
    real_part_per_s: float
    label: str
    disc_participation: float


_EngineAnswer = tuple[tuple[float, ...], tuple[float, ...], tuple[str, ...], tuple[float, ...]]
_ENGINE_CACHE: dict[tuple[Any, ...], _EngineAnswer] = {}  # engine answers of this process, shared by the benches


class CeaTruth:
    """Truth from the CEA engine of cea_predictor, run with the truth effects switched on.

    Besides the engine's candidate effects, three terms of the real bench that no CEA effect models can be
    configured (all off by default): `pressure_loss_bar` (piston-seal and guide-pin friction: the contact sees
    the line pressure less this), `speed_windows_rpm` (friction-driven growth only in sliding-speed bands, as
    stick-slip friction does: positive growth scaled by the window margin, stable outside; an optional 4th value
    adds a pressure loss [bar] in that band, negative = the window lies lower at that speed),
    `speed_growth_per_s` (the friction-velocity term: [[rpm, 1/s], ...] added to the friction-driven growth inside
    a band, linear between the points and 0 outside their speed range; negative values narrow the pressure window
    where the friction's negative damping fades, as the thesis's squeal thins out above 50 rpm), and
    `frequency_shift_hz` (per label prefix, e.g. the real disc's mode lower than the FE disc's).

    An optional `occasional` mode stands for the pads of another kind fitted in some applications: the most
    unstable mode of one label (within a frequency band) solved with those pads' effects, reported as one extra
    mode with its `occurrence_probability`.

    The engine is solved on a grid of contact pressure (`pressure_step_bar`) and disc temperature
    (`temperature_step_c`) at `engine_speed_rpm` (the truth effects do not depend on speed; the speed bands
    do) and interpolated linearly between grid points; the grid answers are cached for the process. Each mode's
    disc participation is that of the reference point (4 bar contact, 35 degC): the plant reads it once.
    """

    name = 'cea_engine'

    def __init__(
        self,
        effects: Mapping[str, float],
        mu: float = 0.4,
        pad_set: str = 'A',
        slot: str = 'none',
        growth_scale: float = 1.0,
        growth_offset_per_s: float = 0.0,
        frequency_limit_hz: float = 10000.0,
        pressure_loss_bar: float = 0.0,
        speed_windows_rpm: Sequence[Sequence[float]] | None = None,
        speed_damping_per_s: float = 10.0,
        speed_growth_per_s: Sequence[Sequence[float]] | None = None,
        frequency_shift_hz: Mapping[str, float] | None = None,
        method: str = 'modal',
        pressure_step_bar: float = 0.0,
        temperature_step_c: float = 0.0,
        engine_speed_rpm: float = 45.0,
        doublet_tolerance_hz: float = 15.0,
        occasional: Mapping[str, Any] | None = None,
        brake_model: str = '',
    ) -> None:
        """Bind the engine; growth = scale * real part - offset (the reduced model's real parts are uncalibrated).

        brake_model: the brake model file the truth is solved on ('' = the engine's default, the thesis brake).
        """
        try:
            from cea_predictor.conditions import OperatingConditions
            from cea_predictor.engine import solve
        except ImportError as exc:
            msg = f'cea_engine truth: cea_predictor.engine is not available ({exc})'
            raise DriverError(msg) from exc
        self._conditions = OperatingConditions
        try:
            from cea_predictor.conditions import LIMITS
        except ImportError:
            LIMITS = {'pressure_bar': (0.2, 100.0)}
        self._limits: dict[str, tuple[float, float]] = dict(LIMITS)
        self._solve = solve
        self._brake = None
        if brake_model:
            from cea_predictor.engine import model_from_file

            self._brake = model_from_file(str(brake_model))
        self.effects = dict(effects)
        if 'disc_gyroscopic' in self.effects and (pressure_step_bar > 0.0 or temperature_step_c > 0.0):
            msg = (
                'cea_engine.effects.disc_gyroscopic depends on speed: '
                'it cannot be used with the pressure/temperature grid'
            )
            raise DriverError(msg)
        self.mu, self.pad_set, self.slot = mu, pad_set, slot
        self.growth_scale, self.growth_offset_per_s = growth_scale, growth_offset_per_s
        self.frequency_limit_hz = frequency_limit_hz
        self.pressure_loss_bar = pressure_loss_bar
        self.speed_windows = [tuple(float(v) for v in w) for w in (speed_windows_rpm or [])]
        for w in self.speed_windows:
            if len(w) not in (3, 4) or not w[0] <= w[1] <= w[2]:
                msg = (
                    f'cea_engine.speed_windows_rpm entry {list(w)} must be [low, peak, high] ascending, '
                    'optionally with a 4th value: extra pressure loss in that band [bar]'
                )
                raise DriverError(msg)
        self.speed_damping_per_s = speed_damping_per_s
        self.speed_growth = _speed_growth_table(speed_growth_per_s)
        self.frequency_shift_hz = {str(k): float(v) for k, v in (frequency_shift_hz or {}).items()}
        if method not in ('auto', 'exact', 'modal'):
            msg = f'cea_engine.method = {method!r} is unknown (known: auto, exact, modal)'
            raise DriverError(msg)
        for key, value in (('pressure_step_bar', pressure_step_bar), ('temperature_step_c', temperature_step_c)):
            if not (math.isfinite(value) and value >= 0.0):
                msg = f'cea_engine.{key} = {value!r} must be >= 0 (0 = solve at every point asked)'
                raise DriverError(msg)
        self.method = method
        self.pressure_step_bar, self.temperature_step_c = pressure_step_bar, temperature_step_c
        self.engine_speed_rpm = engine_speed_rpm
        self.doublet_tolerance_hz = doublet_tolerance_hz
        self.occasional = self._parse_occasional(occasional)
        self._slots: list[tuple[str, int, Any]] | None = None
        self._reference_shares: list[float] | None = None

    @staticmethod
    def _parse_occasional(section: Mapping[str, Any] | None) -> dict[str, Any] | None:
        if not section:
            return None
        known = {'label', 'band_hz', 'effects', 'occurrence_probability'}
        unknown = set(section) - known
        if unknown:
            msg = f'cea_engine.occasional: unknown keys {sorted(unknown)} (known: {sorted(known)})'
            raise DriverError(msg)
        try:
            band = tuple(float(v) for v in section['band_hz'])
            out: dict[str, Any] = {
                'label': str(section['label']),
                'band_hz': band,
                'effects': {str(k): float(v) for k, v in dict(section['effects']).items()},
                'occurrence_probability': float(section['occurrence_probability']),
            }
        except (KeyError, TypeError, ValueError) as exc:
            msg = f'cea_engine.occasional: {exc!r} (needs label, band_hz [low, high], effects, occurrence_probability)'
            raise DriverError(msg) from exc
        if len(band) != 2 or not band[0] < band[1]:
            msg = f'cea_engine.occasional.band_hz = {list(band)} must be [low, high], ascending'
            raise DriverError(msg)
        if not 0.0 <= out['occurrence_probability'] <= 1.0:
            msg = f'cea_engine.occasional.occurrence_probability = {out["occurrence_probability"]} must be in [0, 1]'
            raise DriverError(msg)
        return out

    def _clamp(self, name: str, value: float) -> float:
        low, high = self._limits.get(name, (-math.inf, math.inf))
        return min(max(value, low), high)

    def _engine_modes(
        self, contact_bar: float, speed_rpm: float, temperature_c: float, effects: Mapping[str, float]
    ) -> list[Any]:
        """The engine's modes at one point, in frequency order except inside a doublet: most unstable first.

        The two members of a disc doublet swap their frequency order where they merge; ordering a near-degenerate
        pair by real part keeps the unstable member in one slot, so the plant's limit cycle does not jump slots.
        """
        conditions = self._conditions(
            pressure_bar=self._clamp('pressure_bar', contact_bar),
            speed_rpm=self._clamp('speed_rpm', speed_rpm),
            mu=self.mu,
            disc_temperature_c=self._clamp('disc_temperature_c', temperature_c),
            pad_set=self.pad_set,
            slot=self.slot,
        )
        modes = list(self._solve(conditions, effects, model=self._brake, method=self.method).modes)
        ordered: list[Any] = []
        group: list[Any] = []
        for mode in modes:  # groups: runs of one label whose neighbours lie closer than the tolerance
            if group and (
                mode.label != group[-1].label or mode.frequency_hz - group[-1].frequency_hz >= self.doublet_tolerance_hz
            ):
                ordered.extend(sorted(group, key=lambda m: -m.real_part_per_s))
                group = []
            group.append(mode)
        ordered.extend(sorted(group, key=lambda m: -m.real_part_per_s))
        return ordered

    def _slotted(self, modes: list[Any]) -> list[Any]:
        """The engine's modes in the fixed slots: (label, k-th of that label), set at the reference point.

        Frequency order alone does not identify a mode: the pads' rigid modes rise with pressure through the
        others. A slot is the k-th mode of one label (by frequency, doublets most unstable first), as found at
        the reference point (4 bar contact, 35 degC); a slot whose label has fewer modes at a point is filled
        with a stable placeholder at its reference frequency.
        """
        if self._slots is None:
            reference = self._engine_modes(4.0, self.engine_speed_rpm, 35.0, self.effects)
            counts: dict[str, int] = {}
            slots = []
            for mode in reference:
                k = counts.get(mode.label, 0)
                counts[mode.label] = k + 1
                if 0.0 < mode.frequency_hz <= self.frequency_limit_hz:
                    slots.append((mode.label, k, mode))
            self._slots = slots
        by_label: dict[str, list[Any]] = {}
        for mode in modes:
            by_label.setdefault(mode.label, []).append(mode)
        out = []
        for label, k, ref in self._slots:
            members = by_label.get(label, [])
            out.append(members[k] if k < len(members) else _Placeholder(ref.frequency_hz, -1000.0, label, 0.0))
        return out

    def _raw(self, contact_bar: float, speed_rpm: float, temperature_c: float) -> _EngineAnswer:
        """(frequencies, real parts, labels, disc shares) of the tracked modes at one engine point (cached)."""
        key = (
            getattr(self._brake, 'source', ''),
            tuple(sorted(self.effects.items())),
            self.mu,
            self.pad_set,
            self.slot,
            self.method,
            self.frequency_limit_hz,
            self.doublet_tolerance_hz,
            repr(self.occasional),
            round(contact_bar, 9),
            round(speed_rpm, 9),
            round(temperature_c, 9),
        )
        cached = _ENGINE_CACHE.get(key)
        if cached is not None:
            return cached
        kept = self._slotted(self._engine_modes(contact_bar, speed_rpm, temperature_c, self.effects))
        if self.occasional is not None:
            occ = self.occasional
            low, high = occ['band_hz']
            candidates = [
                m
                for m in self._engine_modes(contact_bar, speed_rpm, temperature_c, occ['effects'])
                if m.label == occ['label'] and low <= m.frequency_hz <= high
            ]
            if not candidates:
                msg = (
                    f'cea_engine.occasional: no {occ["label"]!r} mode in {list(occ["band_hz"])} Hz '
                    f'at {contact_bar} bar, {temperature_c} degC'
                )
                raise DriverError(msg)
            kept.append(max(candidates, key=lambda m: m.real_part_per_s))
        result = (
            tuple(float(m.frequency_hz) for m in kept),
            tuple(float(m.real_part_per_s) for m in kept),
            tuple(str(m.label) for m in kept),
            tuple(float(m.disc_participation) for m in kept),
        )
        if len(_ENGINE_CACHE) > 200000:
            _ENGINE_CACHE.clear()
        _ENGINE_CACHE[key] = result
        return result

    def _interpolated(
        self, contact_bar: float, speed_rpm: float, temperature_c: float
    ) -> tuple[list[float], list[float], tuple[str, ...], list[float]]:
        """Engine answer at a point: exact without a grid, else linear between grid points of p and T."""
        if self.pressure_step_bar <= 0.0 and self.temperature_step_c <= 0.0:
            f, r, exact_labels, d = self._raw(contact_bar, speed_rpm, temperature_c)
            return list(f), list(r), exact_labels, list(d)
        low_p, high_p = self._limits.get('pressure_bar', (0.0, math.inf))
        contact_bar = min(max(contact_bar, low_p), high_p)
        nodes: list[tuple[float, float, float]] = []  # (weight, p, T)
        p_axis = [(1.0, contact_bar)]
        if self.pressure_step_bar > 0.0:
            k = math.floor(contact_bar / self.pressure_step_bar)
            p0, p1 = k * self.pressure_step_bar, (k + 1) * self.pressure_step_bar
            w = (contact_bar - p0) / self.pressure_step_bar
            p_axis = [(1.0 - w, max(p0, low_p)), (w, p1)]
        t_axis = [(1.0, temperature_c)]
        if self.temperature_step_c > 0.0:
            k = math.floor(temperature_c / self.temperature_step_c)
            t0 = k * self.temperature_step_c
            w = (temperature_c - t0) / self.temperature_step_c
            t_axis = [(1.0 - w, t0), (w, t0 + self.temperature_step_c)]
        nodes = [(wp * wt, p, t) for wp, p in p_axis for wt, t in t_axis if wp * wt > 1e-12]
        f_sum: list[float] = []
        r_sum: list[float] = []
        d_sum: list[float] = []
        labels: tuple[str, ...] = ()
        best = -1.0
        for weight, p, t in nodes:
            f, r, lab, d = self._raw(p, self.engine_speed_rpm, t)
            if not f_sum:
                f_sum, r_sum, d_sum = [0.0] * len(f), [0.0] * len(f), [0.0] * len(f)
            for i in range(len(f)):
                f_sum[i] += weight * f[i]
                r_sum[i] += weight * r[i]
                d_sum[i] += weight * d[i]
            if weight > best:  # labels of the nearest grid point
                best, labels = weight, lab
        return f_sum, r_sum, labels, d_sum

    def modes(self, pressure_bar: float, speed_rpm: float, disc_temperature_c: float) -> tuple[TruthMode, ...]:
        """The engine's modes (those below the frequency limit at the first call, always the same ones)."""
        # below the model's pressure range the pads barely touch: the plant lets every mode decay there anyway
        if self._reference_shares is None:  # the plant reads disc shares once: those of the reference point
            self._reference_shares = self._interpolated(4.0, self.engine_speed_rpm, 35.0)[3]
        margin, band_loss = 1.0, 0.0
        if self.speed_windows:  # the band the speed is in (the largest margin) and its extra pressure loss
            margin, band_loss = max(
                (_window(speed_rpm, *w[:3]), w[3] if len(w) > 3 else 0.0) for w in self.speed_windows
            )
        added = _interpolate(self.speed_growth, speed_rpm)
        frequencies, real_parts, labels, _ = self._interpolated(
            pressure_bar - self.pressure_loss_bar - band_loss, speed_rpm, disc_temperature_c
        )
        n_base = len(frequencies) - (1 if self.occasional is not None else 0)
        out = []
        for i, (freq, real, label, share) in enumerate(
            zip(frequencies, real_parts, labels, self._reference_shares, strict=True)
        ):
            growth = self.growth_scale * real - self.growth_offset_per_s
            if growth > 0.0:  # friction-driven: scaled inside the speed bands (plus the speed term), damped outside
                growth = growth * margin + added if margin > 0.0 else margin * self.speed_damping_per_s
            shift = next((v for k, v in self.frequency_shift_hz.items() if label.startswith(k)), 0.0)
            occurrence = 1.0
            if i >= n_base and self.occasional is not None:
                occurrence = float(self.occasional['occurrence_probability'])
            out.append(TruthMode(freq + shift, float(growth), label, share, occurrence))
        return tuple(out)


def _speed_growth_table(points: Sequence[Sequence[float]] | None) -> tuple[tuple[float, float], ...]:
    """The [[rpm, 1/s], ...] table of `speed_growth_per_s`, checked: pairs of finite numbers, speeds ascending."""
    table: list[tuple[float, float]] = []
    for point in points or []:
        try:
            rpm, growth = (float(v) for v in point)
        except (TypeError, ValueError):
            rpm = growth = math.nan
        if not (math.isfinite(rpm) and math.isfinite(growth)) or (table and rpm <= table[-1][0]):
            msg = (
                f'cea_engine.speed_growth_per_s entry {point!r} must be [rpm, growth 1/s], '
                'finite numbers with the speeds ascending'
            )
            raise DriverError(msg)
        table.append((rpm, growth))
    return tuple(table)


def _interpolate(table: Sequence[tuple[float, float]], x: float) -> float:
    """Linear between the table's points, 0 outside their range (an empty table is 0 everywhere)."""
    if not table or not table[0][0] <= x <= table[-1][0]:
        return 0.0
    for (x0, y0), (x1, y1) in itertools.pairwise(table):
        if x <= x1:
            return y0 + (y1 - y0) * (x - x0) / (x1 - x0)
    return table[-1][1]


def default_truth_path() -> Path:
    """config/sim/truth.yaml of the workspace."""
    return config_path('sim', 'truth.yaml')


def engine_available() -> bool:
    """Whether cea_predictor.engine can be imported."""
    try:
        import cea_predictor.engine  # noqa: F401
    except ImportError:
        return False
    return True


def truth_from_mapping(data: Mapping[str, Any], model: str | None = None) -> TruthModel:
    """Build the truth model named by `model` (or the file's `model:`; 'auto' = engine if present, else map)."""
    chosen = model or str(data.get('model', 'auto'))
    if chosen == 'auto':
        chosen = 'cea_engine' if engine_available() and 'cea_engine' in data else 'instability_map'
    if chosen == 'instability_map':
        return InstabilityMap.from_list(data.get('instability_map') or [])
    if chosen == 'cea_engine':
        section = dict(data.get('cea_engine') or {})
        effects = {str(k): float(v) for k, v in (section.pop('effects', None) or {}).items()}
        try:
            return CeaTruth(effects, **section)
        except TypeError as exc:
            msg = f'cea_engine: {exc}'
            raise DriverError(msg) from exc
    msg = f'truth model = {chosen!r} is unknown (known: auto, cea_engine, instability_map)'
    raise DriverError(msg)


def load_truth(path: str | Path | None = None, model: str | None = None) -> TruthModel:
    """Load the truth model from YAML (default config/sim/truth.yaml)."""
    path = Path(path) if path else default_truth_path()
    try:
        data = yaml.safe_load(read_text(path, 'truth file')) or {}
    except (BenchError, yaml.YAMLError) as exc:
        msg = f'cannot read truth model {path}: {exc}'
        raise DriverError(msg) from exc
    if not isinstance(data, dict):
        msg = f'{path}: a truth file is a mapping (cea_engine:, instability_map:), got {type(data).__name__}'
        raise DriverError(msg)
    try:
        return truth_from_mapping(data, model)
    except DriverError as exc:
        msg = f'{path}: {exc}'
        raise DriverError(msg) from exc


__all__ = ['CeaTruth', 'InstabilityMap', 'MapMode', 'TruthMode', 'TruthModel', 'load_truth']
