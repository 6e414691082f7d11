"""Physics checks of the engine with known answers: no instability without friction, convergence, solvers agree."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from cea_predictor.conditions import OperatingConditions
from cea_predictor.engine import matrices, solve
from cea_predictor.model import BrakeModel


@pytest.mark.parametrize('kw', [{}, {'pad_set': 'B'}, {'pad_set': 'D', 'slot': 'double'}])
@pytest.mark.parametrize('p', [1.0, 4.0, 9.0])
def test_no_instability_without_friction(p: float, kw: dict) -> None:
    """With mu = 0 the stiffness is symmetric and no mode grows (conservative system)."""
    c = OperatingConditions(p, 45.0, 0.0, **kw)
    K, C = matrices(c)
    np.testing.assert_allclose(K, K.T, rtol=0, atol=1e-9 * np.abs(K).max())
    assert not np.any(C)
    result = solve(c)
    assert result.unstable == ()
    assert max(abs(m.real_part_per_s) for m in result.modes) < 1e-3


def test_friction_makes_stiffness_non_symmetric() -> None:
    """With friction the stiffness has an antisymmetric (circulatory) part proportional to mu."""
    K4, _ = matrices(OperatingConditions(4.0, 45.0, 0.4))
    K2, _ = matrices(OperatingConditions(4.0, 45.0, 0.2))
    A4, A2 = K4 - K4.T, K2 - K2.T
    assert np.abs(A4).max() > 1e-3 * np.abs(K4).max()
    np.testing.assert_allclose(A4, 2.0 * A2, rtol=1e-9, atol=1e-6 * np.abs(A4).max())


def _squeal(model: BrakeModel) -> complex:
    r = solve(OperatingConditions(4.0, 45.0, 0.4), model=model)
    m = r.squeal_mode(3514.0, 300.0)
    assert m is not None
    return complex(m.real_part_per_s, m.frequency_hz)


def test_eigenvalues_converge_as_disc_modes_are_added() -> None:
    """Adding nodal-diameter doublets above 8 ND changes the squeal eigenvalue less and less."""
    values = [_squeal(BrakeModel.load(extra_nodal_diameters=k, max_frequency_hz=40000.0)) for k in (0, 2, 4, 8)]
    steps = [abs(b - a) for a, b in itertools.pairwise(values)]
    assert steps[0] >= steps[1] >= steps[2]
    assert steps[2] < 0.5  # [Hz and 1/s]


def test_eigenvalues_converge_as_contact_points_are_refined() -> None:
    """Refining the pad/disc contact discretisation converges the squeal eigenvalue."""
    values = [_squeal(BrakeModel.load(contact_points=cp)) for cp in ((7, 2), (14, 3), (28, 4), (56, 6))]
    steps = [abs(b - a) for a, b in itertools.pairwise(values)]
    assert steps[0] > steps[1] > steps[2]


@pytest.mark.parametrize(
    ('effects', 'tol_hz', 'tol_per_s'),
    [
        ({'disc_gyroscopic': 1.0}, 0.05, 0.1),
        ({'friction_velocity_slope': -0.05, 'disc_gyroscopic': 0.5}, 0.05, 0.1),
        ({'material_damping': 0.001}, 0.25, 0.2),  # pads at 1 % damping: the approximation's error grows with C
    ],
)
def test_modal_solver_matches_exact_with_gyroscopic_and_damping(effects: dict, tol_hz: float, tol_per_s: float) -> None:
    """The modal-cluster solver agrees with the state-space solver on the full brake model with C != 0."""
    c = OperatingConditions(4.0, 300.0, 0.5)
    fast = solve(c, effects, method='modal')
    exact = solve(c, effects, method='exact')
    assert solve(c, effects).modes == exact.modes  # 'auto' takes the exact path when there is damping
    assert len(fast.modes) == len(exact.modes)
    np.testing.assert_allclose([m.frequency_hz for m in fast.modes], [m.frequency_hz for m in exact.modes], atol=tol_hz)
    np.testing.assert_allclose(
        [m.real_part_per_s for m in fast.modes], [m.real_part_per_s for m in exact.modes], atol=tol_per_s
    )


def test_clip_cell_threshold_is_hoffmanns() -> None:
    """The 881 Hz clip cell, a Hoffmann oscillator in the assembly, goes unstable at its configured mu*."""
    model = BrakeModel.load()
    cell = next(c for c in model.params['clips']['cells'] if c['frequency_hz'] == 881.0)

    def growth(mu: float) -> float:
        r = solve(OperatingConditions(4.0, 45.0, mu), model=model)
        return max((m.real_part_per_s for m in r.modes if abs(m.frequency_hz - 881.0) < 30.0), default=0.0)

    lo, hi = 0.0, 0.6
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if growth(mid) <= 1e-6 else (lo, mid)
    assert hi == pytest.approx(cell['threshold_mu'], abs=0.01)


def test_solve_many_equals_solve() -> None:
    """The batched path gives the same modes as one-by-one solves."""
    from cea_predictor.engine import solve_many

    cs = [OperatingConditions(p, 45.0, 0.4) for p in (2.0, 4.0, 6.0)]
    for effects in (None, {'material_damping': 0.001}):
        for a, b in zip(solve_many(cs, effects), [solve(c, effects) for c in cs], strict=True):
            np.testing.assert_allclose([m.frequency_hz for m in a.modes], [m.frequency_hz for m in b.modes])
            np.testing.assert_allclose(
                [m.real_part_per_s for m in a.modes], [m.real_part_per_s for m in b.modes], atol=1e-6
            )
