"""The engine's solve cache: what its key drops (the speed without a gyroscopic term) and the array fast path."""

from __future__ import annotations

import numpy as np
import pytest

from cea_predictor.conditions import OperatingConditions
from cea_predictor.effects import EFFECTS
from cea_predictor.engine import matrices, matrix_key, solve, unstable_spectrum

ONE_EACH = [{}] + [{name: spec.high if spec.high != spec.default else spec.low} for name, spec in EFFECTS.items()]


@pytest.mark.parametrize('effects', ONE_EACH, ids=lambda e: next(iter(e), 'baseline'))
def test_speed_enters_the_matrices_only_through_the_gyroscopic_term(effects: dict[str, float]) -> None:
    """K and C at 30 and 120 rpm are equal unless the gyroscopic effect is on: the key may drop the speed."""
    slow = OperatingConditions(3.0, 30.0, 0.4, disc_temperature_c=70.0)
    fast = OperatingConditions(3.0, 120.0, 0.4, disc_temperature_c=70.0)
    (ks, cs), (kf, cf) = matrices(slow, effects), matrices(fast, effects)
    np.testing.assert_array_equal(ks, kf)
    gyroscopic = 'disc_gyroscopic' in effects
    assert np.array_equal(cs, cf) is not gyroscopic
    assert (matrix_key(slow, effects) == matrix_key(fast, effects)) is not gyroscopic


def test_one_solve_serves_every_speed_without_gyroscopic_term() -> None:
    """Points differing in speed only give the same modes; the gyroscopic term makes them differ."""
    slow = OperatingConditions(4.0, 30.0, 0.4)
    fast = OperatingConditions(4.0, 120.0, 0.4)
    assert [m.frequency_hz for m in solve(slow).modes] == [m.frequency_hz for m in solve(fast).modes]
    gyro = {'disc_gyroscopic': 1.0}
    assert [m.frequency_hz for m in solve(slow, gyro).modes] != [m.frequency_hz for m in solve(fast, gyro).modes]
    assert solve(fast).conditions == fast


DAMPING = [{'material_damping': v} for v in (0.0001, 0.0004, 0.001)]


@pytest.mark.parametrize(
    'effects', ONE_EACH + DAMPING, ids=lambda e: '='.join(map(str, next(iter(e.items()), ['baseline'])))
)
def test_unstable_spectrum_is_solve_unstable(effects: dict[str, float]) -> None:
    """The array path gives the numbers of `solve(...).unstable`, mode by mode.

    Frequencies and growth rates bit for bit (the state-space eigenvalues do not depend on whether eigenvectors
    are asked for); with material damping the shapes come from inverse iteration, so the disc participation
    agrees to round-off.
    """
    for point in (OperatingConditions(2.0, 80.0, 0.4, disc_temperature_c=30.0), OperatingConditions(5.0, 45.0, 0.5)):
        modes = solve(point, effects).unstable
        fast = unstable_spectrum(point, effects)
        assert fast.frequency_hz.tolist() == [m.frequency_hz for m in modes]
        assert fast.real_part_per_s.tolist() == [m.real_part_per_s for m in modes]
        assert fast.damping_ratio.tolist() == [m.damping_ratio for m in modes]
        assert fast.labels == tuple(m.label for m in modes)
        np.testing.assert_allclose(fast.disc_participation, [m.disc_participation for m in modes], rtol=0, atol=1e-9)
        if 'material_damping' not in effects:
            assert fast.disc_participation.tolist() == [m.disc_participation for m in modes]
    assert unstable_spectrum(OperatingConditions(5.0, 45.0, 0.5), effects).frequency_hz.size > 0  # modes compared
