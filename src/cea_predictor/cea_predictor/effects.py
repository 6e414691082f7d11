"""Effects left out of the baseline CEA: named, switchable physical models with a parameter and a range each.

The simulated bench switches them on to make a plant that differs from the predictor's baseline; the gap diagnosis
searches the candidate ones. `solve(conditions, effects={'name': value})` applies them; absent or None = off.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

from cea_predictor.errors import CeaError


@dataclass(frozen=True)
class EffectSpec:
    """One effect: its name, physical parameter (with unit), documented range, off-value and meaning."""

    name: str
    parameter: str
    unit: str
    low: float
    high: float
    default: float  # the value that leaves the baseline unchanged (effect off)
    description: str
    candidate: bool  # True: in the gap diagnosis's candidate list; False: an unmodelled negative control

    def as_dict(self) -> dict[str, object]:
        """The spec as a JSON-ready dict."""
        return {
            'name': self.name,
            'parameter': self.parameter,
            'unit': self.unit,
            'low': self.low,
            'high': self.high,
            'default': self.default,
            'description': self.description,
            'candidate': self.candidate,
        }


EFFECTS: dict[str, EffectSpec] = {
    spec.name: spec
    for spec in (
        EffectSpec(
            'pad_compressibility',
            'pad_stiffening_per_bar',
            '1/bar',
            0.0,
            0.5,
            0.0,
            'Nonlinear friction-material compressibility: the friction layer out-of-plane modulus grows with '
            'brake-line pressure, Ez(p) = Ez * (1 + c * p), beyond the baseline contact law.',
            True,
        ),
        EffectSpec(
            'pad_modulus_temperature',
            'pad_modulus_temperature_coefficient',
            '1/K',
            -0.01,
            0.0,
            0.0,
            'Temperature-dependent friction-material moduli: E(T) = E * (1 + c * (T - 35 degC)) for Ez, Ex, Gxy '
            '(contact series stiffness and the layer share of pad bending/torsion).',
            True,
        ),
        EffectSpec(
            'friction_velocity_slope',
            'friction_velocity_slope',
            's/m',
            -0.5,
            0.0,
            0.0,
            'Friction coefficient falling with sliding speed, d(mu)/dv < 0: negative damping N0 * dmu/dv on the '
            'pad/disc tangential slip.',
            True,
        ),
        EffectSpec(
            'material_damping',
            'disc_damping_ratio',
            '1',
            0.0,
            0.001,
            0.0,
            'Material damping per component as modal damping ratios: disc = value, pad 10x, caliper, carrier '
            'and clips 3x (pads damp most: thesis EMA, section 3.3). Range to 0.001: from 0.00125 this engine '
            'predicts every mode stable at 2-30 bar, 30-120 rpm, 20-100 degC, so larger values cannot be told '
            'apart.',
            True,
        ),
        EffectSpec(
            'mu_temperature',
            'mu_temperature_coefficient',
            '1/K',
            -0.003,
            0.003,
            0.0,
            'Friction coefficient vs disc temperature: mu(T) = mu + c * (T - 35 degC), never below 0.',
            True,
        ),
        EffectSpec(
            'pad_scatter',
            'pad_frequency_offset_hz',
            'Hz',
            -300.0,
            300.0,
            0.0,
            'Production scatter of the pads: offset of the first pad bending frequency (3720 Hz), all pad '
            'flexible modes shifted in proportion (thesis: about 200 Hz spread over eight pads).',
            True,
        ),
        EffectSpec(
            'clip_preload',
            'clip_stiffness_change',
            '1',
            -0.3,
            0.3,
            0.0,
            'Clip preload changing the pad-to-carrier clip stiffness: all clip-cell stiffnesses scaled by '
            '(1 + c). Not a diagnosis candidate: the negative control of the gap diagnosis.',
            False,
        ),
        EffectSpec(
            'disc_gyroscopic',
            'gyroscopic_share',
            '1',
            0.0,
            1.0,
            0.0,
            'Gyroscopic (Coriolis) coupling of the rotating disc doublets, 2 n Omega, scaled by the share given '
            '(1 = full). The thesis imposed rotation only as the slip direction (Kung et al.), so the baseline '
            'leaves it out. Not a diagnosis candidate.',
            False,
        ),
    )
}

REFERENCE_TEMPERATURE_C = 35.0


def check_effects(effects: Mapping[str, float | None] | None) -> dict[str, float]:
    """Validate an effects mapping (names known, values finite and in range); returns only the active ones."""
    active: dict[str, float] = {}
    if not effects:
        return active
    for name, value in effects.items():
        if name not in EFFECTS:
            msg = f'unknown effect {name!r}; known: {sorted(EFFECTS)}'
            raise CeaError(msg)
        if value is None:
            continue
        spec = EFFECTS[name]
        if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
            msg = f'effect {name}: {spec.parameter} must be a finite number, got {value!r}'
            raise CeaError(msg)
        if not spec.low <= value <= spec.high:
            unit = '' if spec.unit == '1' else f' {spec.unit}'  # '1': dimensionless (SI), no '-' read as a minus
            msg = f'effect {name}: {spec.parameter} = {value}{unit} is outside [{spec.low}, {spec.high}]'
            raise CeaError(msg)
        if value != spec.default:
            active[name] = float(value)
    return active
