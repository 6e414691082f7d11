"""What lies between the brake and the tables: which unstable modes the bench hears, and how it records the point.

Two classes of explanation a physics candidate must beat, fitted and ranked on held-out runs with the same
machinery as the CEA's effects (they enter the registry as pseudo-effects, `chain_effects`):

- **observation**: a predicted unstable mode is heard only when it grows fast enough (`min_growth`, real part
  [1/s]) and radiates enough to the microphone (`min_radiation`: 20 log10 of its disc participation plus the
  A-weighting at its frequency [dB], the disc being the radiator); the detector band and its frequency
  resolution (`prediction.InBand`) complete the model. "These modes are not heard" is an observation answer.
- **measurement**: the recorded operating point is not the true one: a pressure offset (recorded - true
  [bar]), a disc-temperature offset (recorded - true [degC]) and a speed gain (recorded / true). The model is
  asked at the true point the offset implies.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping

import numpy as np

from cea_predictor.conditions import LIMITS, OperatingConditions
from gap_diagnosis.prediction import EffectInfo, UnstableModes

PHYSICS = 'physics'
OBSERVATION = 'observation'
MEASUREMENT = 'measurement'
NONE = 'none'
CLASSES = (PHYSICS, OBSERVATION, MEASUREMENT, NONE)
"""The answer's classes: a CEA effect, what the bench hears, what it records, or none of them."""

MIN_GROWTH = 'observation_min_growth'
MIN_RADIATION = 'observation_min_radiation'
PRESSURE_OFFSET = 'measurement_pressure_offset'
TEMPERATURE_OFFSET = 'measurement_disc_temperature_offset'
SPEED_GAIN = 'measurement_speed_gain'

_OFF_RADIATION_DB = -40.0  # a disc participation of 0.01: every mode of this engine radiates (no filter)


def chain_effects() -> dict[str, EffectInfo]:
    """The observation and measurement pseudo-effects, each with one parameter, its unit and range."""
    return {
        MIN_GROWTH: EffectInfo(
            MIN_GROWTH, 'min_growth_rate', '1/s', 0.0, 40.0, 0.0, 'unstable modes growing slower are not heard', True,
            OBSERVATION,
        ),
        MIN_RADIATION: EffectInfo(
            MIN_RADIATION, 'min_radiation', 'dB', _OFF_RADIATION_DB, 0.0, _OFF_RADIATION_DB,
            'modes radiating less (20 log10 disc participation + A-weighting) are not heard', True, OBSERVATION,
        ),
        PRESSURE_OFFSET: EffectInfo(
            PRESSURE_OFFSET, 'pressure_offset', 'bar', -1.0, 1.0, 0.0, 'recorded minus true brake pressure', True,
            MEASUREMENT,
        ),
        TEMPERATURE_OFFSET: EffectInfo(
            TEMPERATURE_OFFSET, 'disc_temperature_offset', 'degC', -20.0, 20.0, 0.0,
            'recorded minus true disc temperature', True, MEASUREMENT,
        ),
        SPEED_GAIN: EffectInfo(
            SPEED_GAIN, 'speed_gain', '-', 0.8, 1.2, 1.0, 'recorded over true disc speed', True, MEASUREMENT
        ),
    }  # fmt: skip


CHAIN = frozenset(chain_effects())


def split_effects(effects: Mapping[str, float]) -> tuple[dict[str, float], dict[str, float]]:
    """(physics effects for the CEA engine, observation and measurement parameters)."""
    phys = {k: float(v) for k, v in effects.items() if k not in CHAIN}
    chain = {k: float(v) for k, v in effects.items() if k in CHAIN}
    return phys, chain


def true_point(recorded: OperatingConditions, chain: Mapping[str, float]) -> OperatingConditions:
    """The operating point the measurement parameters say the brake was at (clipped to the model's range)."""
    dp = chain.get(PRESSURE_OFFSET, 0.0)
    dt = chain.get(TEMPERATURE_OFFSET, 0.0)
    gain = chain.get(SPEED_GAIN, 1.0)
    if dp == 0.0 and dt == 0.0 and gain == 1.0:
        return recorded

    def clip(name: str, value: float) -> float:
        lo, hi = LIMITS[name]
        return round(min(max(value, lo), hi), 6)

    return dataclasses.replace(
        recorded,
        pressure_bar=clip('pressure_bar', recorded.pressure_bar - dp),
        disc_temperature_c=clip('disc_temperature_c', recorded.disc_temperature_c - dt),
        speed_rpm=clip('speed_rpm', recorded.speed_rpm / gain),
    )


def a_weighting_db(frequency_hz: np.ndarray) -> np.ndarray:
    """IEC 61672 A-weighting [dB] at the frequencies (0 dB at 1 kHz)."""
    f2 = np.asarray(frequency_hz, dtype=float) ** 2
    ra = (12194.0**2 * f2**2) / ((f2 + 20.6**2) * np.sqrt((f2 + 107.7**2) * (f2 + 737.9**2)) * (f2 + 12194.0**2))
    return 20.0 * np.log10(np.maximum(ra, 1e-12)) + 2.0


def radiation_db(modes: UnstableModes) -> np.ndarray:
    """Each mode's radiation proxy [dB]: 20 log10 of its disc participation plus the A-weighting at its frequency."""
    if modes.disc_participation is None:
        return np.zeros(modes.n)
    return 20.0 * np.log10(np.maximum(modes.disc_participation, 1e-6)) + a_weighting_db(modes.frequency_hz)


def heard(modes: UnstableModes, chain: Mapping[str, float]) -> UnstableModes:
    """The unstable modes the observation parameters let the bench hear."""
    g = chain.get(MIN_GROWTH, 0.0)
    r = chain.get(MIN_RADIATION, _OFF_RADIATION_DB)
    if modes.n == 0 or (g <= 0.0 and r <= _OFF_RADIATION_DB):
        return modes
    keep = modes.real_part_per_s >= g
    if r > _OFF_RADIATION_DB and modes.disc_participation is not None:
        keep &= radiation_db(modes) >= r
    if keep.all():
        return modes
    return UnstableModes(
        modes.frequency_hz[keep],
        modes.real_part_per_s[keep],
        tuple(lb for lb, k in zip(modes.labels, keep, strict=True) if k),
        None if modes.disc_participation is None else modes.disc_participation[keep],
    )


def answer_class(effects: tuple[str, ...], registry: Mapping[str, EffectInfo]) -> str:
    """The class of an identified model: its first effect's kind (none when nothing is identified)."""
    if not effects:
        return NONE
    kind = registry[effects[0]].kind if effects[0] in registry else PHYSICS
    return kind if kind in CLASSES else PHYSICS


def unheard_families(
    baseline: list[UnstableModes], model: list[UnstableModes]
) -> list[dict[str, str | int | float | None]]:
    """Per mode family (label): how often the observation model no longer hears it, and its disc participation."""
    found: dict[str, list[float]] = {}
    kept: dict[str, int] = {}
    for b, m in zip(baseline, model, strict=True):
        left = list(m.labels)
        for k, label in enumerate(b.labels):
            if label in left:
                left.remove(label)
                kept[label] = kept.get(label, 0) + 1
                continue
            dp = math.nan if b.disc_participation is None else float(b.disc_participation[k])
            found.setdefault(label, []).append(dp)
    found_sorted = sorted(found.items(), key=lambda kv: -len(kv[1]))
    return [
        {
            'label': label,
            'n_unheard': len(dps),
            'n_heard': kept.get(label, 0),
            'disc_participation': float(np.nanmedian(dps)) if not all(math.isnan(d) for d in dps) else None,
        }
        for label, dps in found_sorted
    ]
