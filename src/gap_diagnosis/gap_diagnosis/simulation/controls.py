"""The validation's controls: named truths the simulated bench can be given (config/sim/truth.yaml `gap_controls`).

Each control is a cause the diagnosis must answer correctly without being told: none at all, physics outside the
candidates (clip preload, gyroscopic terms), an error of the measurement chain (the recorded pressure,
disc temperature or speed is not the true one), hearing different from the default (the microphone's pressure
rising more steeply with a mode's disc participation), or two causes at once. `expect` lists the right answers:
effect or account names, classes (`observation`, `measurement`) or `none`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from bench_config.errors import BenchError
from bench_config.files import read_text
from gap_diagnosis.chain import CLASSES, chain_effects
from gap_diagnosis.errors import GapError

RECORDED_KEYS = {'pressure_offset_bar': 0.0, 'disc_temperature_offset_c': 0.0, 'speed_gain': 1.0}
"""The measurement chain's errors a control may set (recorded - true, or recorded / true for the speed)."""


@dataclass(frozen=True)
class RecordedChain:
    """How the bench records the operating point: recorded = true + offset (pressure, temperature), gain x speed."""

    pressure_offset_bar: float = 0.0
    disc_temperature_offset_c: float = 0.0
    speed_gain: float = 1.0

    def pressure(self, true_bar: float) -> float:
        """The recorded brake pressure [bar]."""
        return true_bar + self.pressure_offset_bar

    def temperature(self, true_c: float) -> float:
        """The recorded disc temperature [degC]."""
        return true_c + self.disc_temperature_offset_c

    def speed(self, true_rpm: float) -> float:
        """The recorded disc speed [rpm]."""
        return true_rpm * self.speed_gain


@dataclass(frozen=True)
class Control:
    """One named truth of `gap_controls`: its physics effects, measurement chain, hearing, and the right answer."""

    name: str
    expect: tuple[str, ...]
    effects: dict[str, float] = field(default_factory=dict)
    recorded: RecordedChain = field(default_factory=RecordedChain)
    radiation_exponent: float | None = None  # None: the plant's default
    description: str = ''

    def accepts(self, top1: str, kind: str) -> bool:
        """Whether an answer (its first identified effect or account, and its class) is right for this control."""
        return top1 in self.expect or kind in self.expect

    @property
    def negative(self) -> bool:
        """A control where no candidate physics effect is at work: naming one is a false attribution."""
        from cea_predictor.effects import EFFECTS

        return not any(EFFECTS[e].candidate for e in self.effects if e in EFFECTS)


def load_controls(path: Path | None = None) -> dict[str, Control]:
    """The controls of a truth file (default config/sim/truth.yaml); GapError names file, control, field, value."""
    from brake_bench_drivers.plant.truth import default_truth_path
    from cea_predictor.effects import EFFECTS

    p = Path(path or default_truth_path())
    try:
        data = yaml.safe_load(read_text(p, 'truth file')) or {}
    except (BenchError, yaml.YAMLError) as exc:
        msg = f'cannot read the controls of {str(p)!r}: {exc}'
        raise GapError(msg) from exc
    if not isinstance(data, Mapping):
        msg = f'{p}: not a truth file (a mapping of sections)'
        raise GapError(msg)
    section = data.get('gap_controls') or {}
    if not isinstance(section, Mapping):
        msg = f'{p}: gap_controls must be a mapping of control name -> truth, got {section!r}'
        raise GapError(msg)
    names = {*EFFECTS, *chain_effects(), *CLASSES}
    out: dict[str, Control] = {}
    for name, raw in section.items():
        where = f'{p}: gap_controls.{name}'
        if not isinstance(raw, Mapping):
            msg = f'{where} must be a mapping, got {raw!r}'
            raise GapError(msg)
        unknown = set(raw) - {'expect', 'effects', 'recorded', 'radiation_exponent', 'description'}
        if unknown:
            msg = f'{where}: unknown field {sorted(unknown)[0]!r}'
            raise GapError(msg)
        given = raw.get('expect', [])
        expect = tuple(str(x) for x in (given if isinstance(given, list) else [given]))
        wrong = [x for x in expect if x not in names]
        if not expect or wrong:
            msg = f'{where}.expect = {given!r}: {wrong[0] if wrong else "empty"!r} is not an effect, account or class'
            raise GapError(msg)
        effects = {str(k): _number(v, f'{where}.effects.{k}') for k, v in (raw.get('effects') or {}).items()}
        for k, v in effects.items():
            info = EFFECTS.get(k)
            if info is None or not info.low <= v <= info.high:
                bounds = 'an unknown effect' if info is None else f'outside [{info.low}, {info.high}]'
                msg = f'{where}.effects.{k} = {v}: {bounds}'
                raise GapError(msg)
        rec: dict[str, Any] = raw.get('recorded') or {}
        bad = set(rec) - set(RECORDED_KEYS)
        if bad:
            msg = f'{where}.recorded: unknown field {sorted(bad)[0]!r} (known: {", ".join(RECORDED_KEYS)})'
            raise GapError(msg)
        recorded = RecordedChain(**{k: _number(v, f'{where}.recorded.{k}') for k, v in rec.items()})
        if not 0.5 <= recorded.speed_gain <= 2.0:
            msg = f'{where}.recorded.speed_gain = {recorded.speed_gain} is outside [0.5, 2]'
            raise GapError(msg)
        exponent = raw.get('radiation_exponent')
        radiation = None if exponent is None else _number(exponent, f'{where}.radiation_exponent')
        if radiation is not None and not 0.0 < radiation <= 4.0:
            msg = f'{where}.radiation_exponent = {radiation} is outside (0, 4]'
            raise GapError(msg)
        out[str(name)] = Control(str(name), expect, effects, recorded, radiation, str(raw.get('description', '')))
    return out


def _number(value: object, where: str) -> float:
    x = float(value) if isinstance(value, int | float) and not isinstance(value, bool) else math.nan
    if not math.isfinite(x):
        msg = f'{where} = {value!r} is not a finite number'
        raise GapError(msg)
    return x
