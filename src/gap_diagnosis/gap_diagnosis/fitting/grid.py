"""Fitting a candidate effect's parameter: per-run gap counts over a parameter grid, argmin on any run subset.

A candidate is solved once per grid value and run (through the cached solver); its per-run additive
counts (`metrics.STATS`) then fit any training subset, fold or bootstrap resample by a weighted sum
and an argmin, with no further solve. The grid's spacing bounds the parameter's resolution and is
reported with it.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from gap_diagnosis.comparison.metrics import STATS, run_stats, score_of_sums
from gap_diagnosis.fitting.holdout import Split
from gap_diagnosis.inputs import MeasuredCampaign
from gap_diagnosis.prediction import SolveFn, UnstableModes

Progress = Callable[[str, int, int], None]
"""Progress callback: (what, done, total)."""


@dataclass
class CandidateGrid:
    """One candidate's per-run counts over its parameter grid (`varied`), other effects held at `fixed`."""

    varied: str
    values: np.ndarray  # (n_values,) parameter values
    stats: np.ndarray  # (n_values, n_runs, n_stats)
    fixed: dict[str, float] = field(default_factory=dict)

    @property
    def effects(self) -> tuple[str, ...]:
        """All effects of this model, fixed ones first."""
        return (*self.fixed, self.varied)

    def effects_at(self, index: int) -> dict[str, float]:
        """The effects dict of grid value `index`."""
        return {**self.fixed, self.varied: float(self.values[index])}


def predictions(campaign: MeasuredCampaign, solver: SolveFn, effects: Mapping[str, float]) -> list[UnstableModes]:
    """The model's prediction at every run's operating point."""
    return [solver(r.point, effects) for r in campaign.runs]


def prefetch(campaign: MeasuredCampaign, solver: SolveFn, models: Sequence[Mapping[str, float]]) -> None:
    """Hand every run's solve of these models to the solver at once, when it takes them (`CachedSolver.prefetch`).

    The solves then run together (on a batch's workers) before the fits count them one by one from the cache.
    """
    ahead = getattr(solver, 'prefetch', None)
    if ahead is not None and models:
        ahead([r.point for r in campaign.runs], models)


def solve_grid(
    campaign: MeasuredCampaign,
    solver: SolveFn,
    varied: str,
    values: np.ndarray,
    tolerance_rel: float,
    fixed: Mapping[str, float] | None = None,
    progress: Progress | None = None,
    refine: int = 0,
) -> CandidateGrid:
    """Solve the candidate at every grid value and run, and count the gap per run (then `refine_grid`)."""
    fixed = dict(fixed or {})
    values = np.asarray(values, dtype=float)
    stats = _grid_stats(campaign, solver, varied, values, tolerance_rel, fixed, progress, 0, values.size + refine)
    grid = CandidateGrid(varied=varied, values=values, stats=stats, fixed=fixed)
    return refine_grid(campaign, solver, grid, refine, tolerance_rel, progress) if refine > 0 else grid


def refine_grid(
    campaign: MeasuredCampaign,
    solver: SolveFn,
    grid: CandidateGrid,
    refine: int,
    tolerance_rel: float,
    progress: Progress | None = None,
) -> CandidateGrid:
    """Add `refine` values next to the grid's best value on all runs, where the score changes (`refine_points`).

    The fit then resolves a third (a sixth toward a flat valley's edge) of the coarse step for the solves of
    a few values. The grid's placement sees all runs; every fit on it still sees only its training runs.
    """
    values, stats = grid.values, grid.stats
    extra = refined_values(grid, refine)
    if extra.size == 0:
        return grid
    more = _grid_stats(
        campaign, solver, grid.varied, extra, tolerance_rel, grid.fixed, progress, values.size, values.size + extra.size
    )
    values = np.concatenate([values, extra])
    stats = np.concatenate([stats, more])
    order = np.argsort(values, kind='stable')
    return CandidateGrid(varied=grid.varied, values=values[order], stats=stats[order], fixed=grid.fixed)


def refined_values(grid: CandidateGrid, refine: int) -> np.ndarray:
    """The values `refine_grid` adds to this grid (none when `refine` <= 0 or the grid has one value)."""
    if refine <= 0 or grid.values.size < 2:
        return np.zeros(0)
    return refine_points(grid.values, score_of_sums(grid.stats.sum(axis=1)), refine)


REFINE_FRACTIONS = (1 / 3, 2 / 3, 1 / 6, 5 / 6)
"""Where refined values go inside a coarse step next to the best value, in order of priority."""


def refine_points(values: np.ndarray, scores: np.ndarray, refine: int) -> np.ndarray:
    """New grid values inside the coarse steps that lead away from the best value (or its flat valley).

    A strict minimum gets `refine` // 2 values on each side (1/3 and 2/3 of the step either way). A flat
    valley of tied minima (the model saturates there, e.g. the effect silences the whole brake) is refined
    at its edges, toward the neighbour where the score changes, not in its middle: the transition is where
    an effect moves modes rather than switching them all off (1/3, 2/3, 1/6, 5/6 of that step for a
    valley with one open edge).
    """
    values = np.asarray(values, dtype=float)
    scores = np.asarray(scores, dtype=float)
    tied = scores <= scores.min() + 1e-9
    n = values.size
    edges = [(i, d) for i in np.flatnonzero(tied) for d in (-1, 1) if 0 <= i + d < n and not tied[i + d]]
    if not edges:
        return np.zeros(0)
    centre = int(best_index(scores, values)[()])
    edges = sorted(edges, key=lambda e: abs(int(e[0]) - centre))[:2]
    per_edge = max(1, refine // len(edges))
    extra = set()
    for i, d in edges:
        for f in REFINE_FRACTIONS[:per_edge]:
            extra.add(round(float(values[i] + f * (values[i + d] - values[i])), 12))
    return np.array(sorted(extra - {round(float(v), 12) for v in values}))


def insample_share(grid: CandidateGrid, base_stats: np.ndarray) -> float:
    """Share of the baseline gap the grid's best value removes on all runs (optimistic: no hold-out)."""
    sums = grid.stats.sum(axis=1)
    j = int(best_index(score_of_sums(sums), grid.values)[()])
    gb = float(score_of_sums(base_stats.sum(axis=0)))
    return 1.0 - float(score_of_sums(sums[j])) / gb if gb > 0 else 0.0


def _grid_stats(
    campaign: MeasuredCampaign,
    solver: SolveFn,
    varied: str,
    values: np.ndarray,
    tolerance_rel: float,
    fixed: Mapping[str, float],
    progress: Progress | None,
    done: int,
    total: int,
) -> np.ndarray:
    stats = np.empty((values.size, len(campaign.runs), len(STATS)))
    prefetch(campaign, solver, [{**fixed, varied: float(v)} for v in values])
    for j, v in enumerate(values):
        preds = predictions(campaign, solver, {**fixed, varied: float(v)})
        stats[j] = run_stats(campaign, preds, tolerance_rel)
        if progress is not None:
            progress(varied, done + j + 1, total)
    return stats


def best_index(scores: np.ndarray, values: np.ndarray | None = None) -> np.ndarray:
    """Argmin over the last axis; among tied minima (a flat valley) the middle one.

    The middle in parameter value when the grid's `values` are given (refined grids are denser near a
    valley's edge, so the middle index would lean toward it), else the middle index.
    """
    scores = np.asarray(scores)
    low = scores.min(axis=-1, keepdims=True)
    tied = scores <= low + 1e-9
    n = scores.shape[-1]
    idx = np.arange(n)
    first = np.where(tied, idx, n).min(axis=-1)
    last = np.where(tied, idx, -1).max(axis=-1)
    if values is None:
        mid = (first + last) // 2
    else:
        v = np.asarray(values, dtype=float)
        centre = 0.5 * (v[first] + v[last])
        dist = np.where(tied, np.abs(v - centre[..., None]), np.inf)
        mid = dist.argmin(axis=-1)
    # the middle of [first, last] may not itself be tied when the minima are not contiguous: fall back to first
    ok = np.take_along_axis(tied, mid[..., None], axis=-1)[..., 0]
    return np.where(ok, mid, first)


def fit_weights(grid: CandidateGrid, weights: np.ndarray) -> np.ndarray:
    """Best grid index for each row of run weights (n_sets, n_runs) -> (n_sets,)."""
    sums = np.einsum('br,vrs->bvs', weights, grid.stats)
    return best_index(score_of_sums(sums), grid.values)


def fit_runs(grid: CandidateGrid, runs: np.ndarray) -> int:
    """Best grid index when fitted on the runs at index `runs`."""
    w = np.zeros((1, grid.stats.shape[1]))
    w[0, runs] = 1.0
    return int(fit_weights(grid, w)[0])


def out_of_fold(grid: CandidateGrid, splits: Sequence[Split]) -> tuple[np.ndarray, np.ndarray]:
    """Per-run counts with each run predicted by the value fitted without its fold.

    Returns (stats (n_runs, n_stats), fitted grid index per run).
    """
    n_runs = grid.stats.shape[1]
    oof = np.full((n_runs, grid.stats.shape[2]), np.nan)
    index = np.full(n_runs, -1, dtype=int)
    for s in splits:
        if s.kind != 'kfold':
            continue
        j = fit_runs(grid, s.train)
        oof[s.test] = grid.stats[j, s.test]
        index[s.test] = j
    if (index < 0).any():
        msg = 'k-fold splits do not cover every run'
        raise ValueError(msg)
    return oof, index


def split_test_sums(grid: CandidateGrid, split: Split) -> np.ndarray:
    """Summed counts on a split's test runs, the value fitted on its training runs."""
    j = fit_runs(grid, split.train)
    return grid.stats[j, split.test].sum(axis=0)
