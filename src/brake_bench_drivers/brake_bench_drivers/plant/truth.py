"""The simulated bench's "truth": which modes are unstable, and how fast they grow, at an operating point.

Two models stand behind one small interface (`TruthModel.modes`): the CEA engine of `cea_predictor`
run with the truth effects switched on (the final plant), and a configured instability map (a stand-in
and a fallback when the engine is absent). Both come from config/sim/truth.yaml.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

import yaml

from brake_bench_drivers.errors import DriverError


@dataclass(frozen=True)
class TruthMode:
    """One mode of the real brake: frequency [Hz], growth rate [1/s] (> 0 unstable), label, disc share [0..1]."""

    frequency_hz: float
    growth_per_s: float
    label: str
    disc_participation: float
    occurrence_probability: float = 1.0   # share of brake applications in which the mode can go unstable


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
    growth_max_per_s: float          # growth rate at the window's peak
    pressure_bar: tuple[float, float, float]      # low, peak, high: unstable strictly inside (low, high)
    speed_rpm: tuple[float, float, float]
    temperature_c: tuple[float, float, float] = (-50.0, 60.0, 400.0)
    reference_pressure_bar: float = 4.0
    frequency_per_bar_hz: float = 0.0    # frequency drift with pressure (contact stiffness)
    reference_temperature_c: float = 35.0
    frequency_per_c_hz: float = 0.0      # frequency drift with temperature (pad modulus)
    occurrence_probability: float = 1.0  # share of applications whose pads/contact let this mode go unstable

    def growth(self, pressure_bar: float, speed_rpm: float, disc_temperature_c: float) -> float:
        """Growth rate [1/s]: growth_max times the smallest of the three window margins (a stable mode stays stable)."""
        if self.growth_max_per_s <= 0.0:
            return self.growth_max_per_s
        margin = min(_window(pressure_bar, *self.pressure_bar), _window(speed_rpm, *self.speed_rpm),
                     _window(disc_temperature_c, *self.temperature_c))
        return self.growth_max_per_s * margin

    def frequency(self, pressure_bar: float, disc_temperature_c: float) -> float:
        """Frequency [Hz] drifting linearly with pressure and temperature."""
        return (self.frequency_hz + self.frequency_per_bar_hz * (pressure_bar - self.reference_pressure_bar)
                + self.frequency_per_c_hz * (disc_temperature_c - self.reference_temperature_c))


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
        return tuple(TruthMode(m.frequency(pressure_bar, disc_temperature_c),
                               m.growth(pressure_bar, speed_rpm, disc_temperature_c), m.label,
                               m.disc_participation, m.occurrence_probability) for m in self._modes)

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


class CeaTruth:
    """Truth from the CEA engine of cea_predictor, run with the truth effects switched on.

    Besides the engine's candidate effects, three terms of the real bench that no CEA effect models can be
    configured (all off by default): `pressure_loss_bar` (piston-seal and guide-pin friction: the contact sees
    the line pressure less this), `speed_windows_rpm` (friction-driven growth only in sliding-speed bands, as
    stick-slip friction does: positive growth scaled by the window margin, stable outside), and
    `frequency_shift_hz` (per label prefix, e.g. the real disc's mode lower than the FE disc's).
    """

    name = 'cea_engine'

    def __init__(self, effects: Mapping[str, float], mu: float = 0.4, pad_set: str = 'A', slot: str = 'none',
                 growth_scale: float = 1.0, growth_offset_per_s: float = 0.0,
                 frequency_limit_hz: float = 10000.0, pressure_loss_bar: float = 0.0,
                 speed_windows_rpm: Sequence[Sequence[float]] | None = None,
                 speed_damping_per_s: float = 10.0,
                 frequency_shift_hz: Mapping[str, float] | None = None) -> None:
        """Bind the engine; growth = scale * real part - offset (the reduced model's real parts are uncalibrated)."""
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
        self.effects = dict(effects)
        self.mu, self.pad_set, self.slot = mu, pad_set, slot
        self.growth_scale, self.growth_offset_per_s = growth_scale, growth_offset_per_s
        self.frequency_limit_hz = frequency_limit_hz
        self.pressure_loss_bar = pressure_loss_bar
        self.speed_windows = [tuple(float(v) for v in w) for w in (speed_windows_rpm or [])]
        for w in self.speed_windows:
            if len(w) != 3 or not w[0] <= w[1] <= w[2]:
                msg = f'cea_engine.speed_windows_rpm entry {list(w)} must be [low, peak, high], ascending'
                raise DriverError(msg)
        self.speed_damping_per_s = speed_damping_per_s
        self.frequency_shift_hz = {str(k): float(v) for k, v in (frequency_shift_hz or {}).items()}
        self._keep: list[int] | None = None
        self._n_modes = 0

    def _clamp(self, name: str, value: float) -> float:
        low, high = self._limits.get(name, (-math.inf, math.inf))
        return min(max(value, low), high)

    def modes(self, pressure_bar: float, speed_rpm: float, disc_temperature_c: float) -> tuple[TruthMode, ...]:
        """The engine's modes (those below the frequency limit at the first call, always the same ones)."""
        # below the model's pressure range the pads barely touch: the plant lets every mode decay there anyway
        conditions = self._conditions(pressure_bar=self._clamp('pressure_bar', pressure_bar - self.pressure_loss_bar),
                                      speed_rpm=self._clamp('speed_rpm', speed_rpm), mu=self.mu,
                                      disc_temperature_c=self._clamp('disc_temperature_c', disc_temperature_c),
                                      pad_set=self.pad_set, slot=self.slot)
        result = self._solve(conditions, self.effects)
        modes = result.modes
        if self._keep is None:
            self._n_modes = len(modes)
            self._keep = [i for i, m in enumerate(modes) if 0.0 < m.frequency_hz <= self.frequency_limit_hz]
        if len(modes) != self._n_modes:
            msg = f'cea_engine returned {len(modes)} modes at {conditions}, {self._n_modes} before'
            raise DriverError(msg)
        margin = max((_window(speed_rpm, *w) for w in self.speed_windows), default=1.0)
        out = []
        for i in self._keep:
            mode = modes[i]
            growth = self.growth_scale * mode.real_part_per_s - self.growth_offset_per_s
            if growth > 0.0:   # friction-driven: scaled inside the speed bands, damped outside
                growth = growth * margin if margin > 0.0 else margin * self.speed_damping_per_s
            shift = next((v for k, v in self.frequency_shift_hz.items() if str(mode.label).startswith(k)), 0.0)
            out.append(TruthMode(float(mode.frequency_hz) + shift, float(growth), str(mode.label),
                                 float(mode.disc_participation)))
        return tuple(out)


def default_truth_path() -> Path:
    """config/sim/truth.yaml of the workspace (BRAKE_BENCH_ROOT, else found from this file)."""
    root = os.environ.get('BRAKE_BENCH_ROOT')
    if root:
        return Path(root) / 'config' / 'sim' / 'truth.yaml'
    here = Path(__file__).resolve()
    for parent in here.parents:
        candidate = parent / 'config' / 'sim' / 'truth.yaml'
        if candidate.exists():
            return candidate
    msg = 'cannot find config/sim/truth.yaml: set BRAKE_BENCH_ROOT'
    raise DriverError(msg)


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
        data = yaml.safe_load(path.read_text()) or {}
    except (OSError, yaml.YAMLError) as exc:
        msg = f'cannot read truth model {path}: {exc}'
        raise DriverError(msg) from exc
    return truth_from_mapping(data, model)


__all__ = ['CeaTruth', 'InstabilityMap', 'MapMode', 'TruthMode', 'TruthModel', 'load_truth']
