"""Operating conditions of one complex eigenvalue analysis: pressure, speed, friction, temperature, pad design."""

from __future__ import annotations

import math
from dataclasses import dataclass

from cea_predictor.errors import CeaError

PAD_SETS: tuple[str, ...] = ('A', 'B', 'C', 'D')  # friction-material parameter sets of the thesis's Table 4.1
SLOTS: tuple[str, ...] = ('none', 'center', 'double')  # pad slot designs of the thesis's section 6.3

# Physical validity of the model's inputs (not the bench limits): beyond these the reduced-order model is meaningless.
LIMITS: dict[str, tuple[float, float]] = {
    'pressure_bar': (0.2, 100.0),
    'speed_rpm': (0.0, 3000.0),
    'mu': (0.0, 1.5),
    'disc_temperature_c': (-40.0, 800.0),
}

CALIBRATED: dict[str, tuple[float, float]] = {
    'pressure_bar': (2.0, 6.0),
    'mu': (0.2, 0.6),
}
"""Ranges the model is calibrated over (thesis 4-bar baseline, the chapter-6 pressure trends 2-6 bar and the
friction sweep 0.2-0.6): inside LIMITS but outside these an answer is an extrapolation."""


def outside_calibration(values: dict[str, float]) -> list[str]:
    """'pressure_bar = 40 is outside the calibrated 2-6' for each value outside CALIBRATED (in that order)."""
    out = []
    for name, (low, high) in CALIBRATED.items():
        value = values.get(name)
        if value is not None and math.isfinite(value) and not low <= value <= high:
            out.append(f'{name} = {value:g} is outside the calibrated {low:g}-{high:g}')
    return out


@dataclass(frozen=True)
class OperatingConditions:
    """One operating point of the brake: brake-line pressure, disc speed, friction, disc temperature, pad design.

    Attributes:
        pressure_bar: static brake-line pressure [bar] (the Abaqus pressure step).
        speed_rpm: disc speed [rpm] (the Abaqus rotation step).
        mu: Coulomb friction coefficient at the pad/disc contact [-].
        disc_temperature_c: disc (and pad) temperature [degC].
        pad_set: friction-material parameter set 'A'..'D' (thesis Table 4.1; A is the baseline).
        slot: pad slot design 'none', 'center' or 'double' (thesis section 6.3, 3 mm x 3 mm slots).
    """

    pressure_bar: float
    speed_rpm: float
    mu: float = 0.4
    disc_temperature_c: float = 35.0
    pad_set: str = 'A'
    slot: str = 'none'

    def __post_init__(self) -> None:
        for name, (low, high) in LIMITS.items():
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int | float):
                msg = f'{name} must be a number, got {value!r}'
                raise CeaError(msg)
            if not math.isfinite(value) or not low <= value <= high:
                msg = f'{name} = {value} is outside the model range [{low}, {high}]'
                raise CeaError(msg)
        if self.pad_set not in PAD_SETS:
            msg = f'pad_set = {self.pad_set!r} is not one of {PAD_SETS}'
            raise CeaError(msg)
        if self.slot not in SLOTS:
            msg = f'slot = {self.slot!r} is not one of {SLOTS}'
            raise CeaError(msg)

    def as_dict(self) -> dict[str, float | str]:
        """The conditions as a plain dict (for JSON and table metadata)."""
        return {
            'pressure_bar': float(self.pressure_bar),
            'speed_rpm': float(self.speed_rpm),
            'mu': float(self.mu),
            'disc_temperature_c': float(self.disc_temperature_c),
            'pad_set': self.pad_set,
            'slot': self.slot,
        }
