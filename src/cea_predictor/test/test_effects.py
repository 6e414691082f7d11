"""Effects: the registry's shape, refusals, and that each effect changes the modes the way its physics says."""

from __future__ import annotations

import pytest

from cea_predictor.conditions import OperatingConditions
from cea_predictor.effects import EFFECTS, check_effects
from cea_predictor.engine import CeaResult, solve
from cea_predictor.errors import CeaError

BASE = OperatingConditions(4.0, 45.0, 0.4, disc_temperature_c=80.0)
REQUIRED = {
    'pad_compressibility',
    'pad_modulus_temperature',
    'friction_velocity_slope',
    'material_damping',
    'mu_temperature',
    'pad_scatter',
}


def freq(result: CeaResult, label: str) -> list[float]:
    """Frequencies of the modes with this label."""
    return [m.frequency_hz for m in result.modes if m.label == label]


def test_registry_has_the_fixed_names_and_a_negative_control() -> None:
    """The six candidate effects of the interface exist; at least one is not a candidate."""
    assert set(EFFECTS) >= REQUIRED
    assert all(EFFECTS[n].candidate for n in REQUIRED)
    assert any(not s.candidate for s in EFFECTS.values())
    for spec in EFFECTS.values():
        assert spec.low <= spec.default <= spec.high and spec.unit and spec.description


def test_default_values_are_the_baseline() -> None:
    """Every effect at its default (or None) leaves the result identical to the baseline."""
    base = solve(BASE)
    everything_off = {name: spec.default for name, spec in EFFECTS.items()}
    assert solve(BASE, everything_off).modes == base.modes
    assert solve(BASE, dict.fromkeys(EFFECTS)).modes == base.modes
    assert check_effects(everything_off) == {}


@pytest.mark.parametrize(
    ('effects', 'field'),
    [
        ({'no_such_effect': 1.0}, 'no_such_effect'),
        ({'pad_scatter': 1000.0}, 'pad_frequency_offset_hz'),
        ({'material_damping': float('nan')}, 'disc_damping_ratio'),
    ],
)
def test_bad_effects_are_refused(effects: dict, field: str) -> None:
    """Unknown names and out-of-range or NaN values are refused, naming them."""
    with pytest.raises(CeaError, match=field):
        solve(BASE, effects)


def test_pad_scatter_shifts_pad_bending() -> None:
    """A +100 Hz pad scatter raises the pad-bending-dominated modes by roughly that much."""
    up = freq(solve(BASE, {'pad_scatter': 100.0}), 'pad bending')
    base = freq(solve(BASE), 'pad bending')
    assert up and base and 40.0 < up[0] - base[0] < 130.0


def test_pad_modulus_temperature_softens_the_pad_when_hot() -> None:
    """A negative modulus coefficient lowers the pad's modes at 80 degC (45 K above the reference)."""
    hot = solve(BASE, {'pad_modulus_temperature': -0.004})
    assert freq(hot, 'pad bending')[0] < freq(solve(BASE), 'pad bending')[0]


def test_pad_compressibility_stiffens_contact_with_pressure() -> None:
    """Extra stiffening per bar raises the modes (no mode falls), more at high pressure than at low."""

    def shift(p: float) -> float:
        c = OperatingConditions(p, 45.0, 0.0)
        stiff, base = solve(c, {'pad_compressibility': 0.2}).modes, solve(c).modes
        rises = [a.frequency_hz - b.frequency_hz for a, b in zip(stiff, base, strict=True)]
        assert min(rises) > -1e-6  # stiffening a conservative system never lowers a frequency
        return sum(rises)

    assert 0.0 < shift(2.0) < shift(8.0)


def test_material_damping_stabilises() -> None:
    """Damping lowers every real part; enough of it leaves fewer unstable modes."""
    base = solve(BASE)
    damped = solve(BASE, {'material_damping': 0.001})
    assert len(damped.unstable) < len(base.unstable)
    assert max(m.real_part_per_s for m in damped.modes) < max(m.real_part_per_s for m in base.modes)


def test_friction_velocity_slope_destabilises() -> None:
    """A falling friction-velocity curve (negative damping) raises the largest real part."""
    base = max(m.real_part_per_s for m in solve(BASE).modes)
    assert max(m.real_part_per_s for m in solve(BASE, {'friction_velocity_slope': -0.3}).modes) > base


def test_mu_temperature_acts_as_a_mu_change() -> None:
    """mu(T) = mu + c (T - 35): at 80 degC, c = 0.002 gives the result of mu = 0.49."""
    shifted = solve(BASE, {'mu_temperature': 0.002})
    direct = solve(OperatingConditions(4.0, 45.0, 0.49, disc_temperature_c=80.0))
    assert [m.real_part_per_s for m in shifted.modes] == pytest.approx([m.real_part_per_s for m in direct.modes])


def test_clip_preload_moves_only_clip_modes_much() -> None:
    """The negative control: stiffer clips raise the clip modes; the disc modes barely move."""
    base, stiff = solve(BASE), solve(BASE, {'clip_preload': 0.2})
    assert freq(stiff, 'clip')[0] > 1.05 * freq(base, 'clip')[0]
    assert freq(stiff, 'disc 5ND')[0] == pytest.approx(freq(base, 'disc 5ND')[0], rel=2e-3)
