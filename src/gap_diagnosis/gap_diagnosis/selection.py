"""Ranking candidate effects by the share of the gap they explain on held-out runs, and the decision.

share = 1 - score(model, held out) / score(baseline, same runs): the fraction of the baseline's gap
score (see `metrics.score_of_sums`) that the candidate removes on runs its parameter never saw.
A penalty of `penalty_per_parameter` per fitted parameter is taken off the share, and a candidate whose
fitted parameter's bootstrap interval reaches the effect's off value explains nothing (its share counts as
at most 0: the data cannot tell it from no effect, the same test for every class). A candidate is
identified only when its penalised share reaches `min_share` and the lower end of its bootstrap
interval stays above zero; otherwise the answer is "none of the candidates", with the unexplained
share. Candidates whose held-out shares the bootstrap cannot tell apart from the best one are named
together.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from gap_diagnosis.comparison.metrics import score_of_sums
from gap_diagnosis.fitting.grid import (
    CandidateGrid,
    Progress,
    fit_weights,
    insample_share,
    out_of_fold,
    prefetch,
    refine_grid,
    refined_values,
    solve_grid,
    split_test_sums,
)
from gap_diagnosis.fitting.holdout import Split, bootstrap_interval
from gap_diagnosis.guards import MIN_SHARE, SHARE_INTERVAL, Refusal
from gap_diagnosis.inputs import MeasuredCampaign
from gap_diagnosis.prediction import EffectInfo, InBand


@dataclass(frozen=True)
class SelectionConfig:
    """Thresholds of the decision (documented in docs/gap.md)."""

    min_share: float = 0.10  # a candidate must remove at least this share of the held-out gap
    penalty_per_parameter: float = 0.02  # share taken off per fitted parameter
    min_increment: float = 0.05  # a second effect must add at least this share, penalty included
    tie_probability: float = 0.10  # bootstrap P(best - other <= 0) above which both are named
    confidence: float = 0.90  # two-sided bootstrap interval level
    max_f1_loss: float = 0.05  # an identified model may not raise held-out 1 - F1 by more than this
    min_agreement_gain: float = 0.05  # ... and must shrink it, or the |error| of the tones matched before and
    # after, by at least this
    min_baseline_f1: float = 0.1  # ... where the baseline's F1 is at least this (below: a silent brake's gap)
    max_extrapolation_loss: float = 0.05  # no identified effect may surely lose more than this share on any
    # extrapolation split (the first: the upper end of the split share's interval; a second: against the first)
    max_deleted_heard: float = 0.5  # an identified model may not remove false alarms mostly by deleting
    # modes heard shifted (displaced) instead of moving them onto tones,
    # nor delete most of the hits of a mode family heard shifted
    max_gained_error_ratio: float = 2.0  # the hits a model gains may sit at most this many times farther from
    # their tones than the baseline's hits (mean |error|)
    shifted_repeatabilities: float = 3.0  # a hit farther from its tone than this many tone repeatabilities (the
    # bench's own scatter, measured on repeats) is a mode heard shifted


@dataclass
class FittedParameter:
    """A fitted effect parameter, with its bootstrap interval and grid resolution."""

    effect: str
    parameter: str
    unit: str
    value: float
    interval: tuple[float, float]
    grid_step: float

    def to_dict(self) -> dict[str, object]:
        """Plain dict for gap.json."""
        return {
            'effect': self.effect,
            'parameter': self.parameter,
            'unit': self.unit,
            'value': self.value,
            'interval': list(self.interval),
            'grid_step': self.grid_step,
        }


@dataclass
class CandidateResult:
    """One candidate model (one effect, or a forward-selected pair) scored on held-out runs."""

    name: str
    effects: tuple[str, ...]
    parameters: list[FittedParameter]
    share: float
    share_interval: tuple[float, float]
    penalised_share: float
    split_shares: dict[str, float]
    oof_stats: np.ndarray = field(repr=False)
    oof_index: np.ndarray = field(repr=False)
    share_samples: np.ndarray = field(repr=False)
    grid: CandidateGrid = field(repr=False)
    full_index: int = 0
    split_share_intervals: dict[str, tuple[float, float]] = field(default_factory=dict)  # bootstrap, refit inside

    @property
    def n_parameters(self) -> int:
        """Fitted parameters of this model (the fixed first effect of a pair counts)."""
        return len(self.effects)

    def to_dict(self) -> dict[str, object]:
        """Plain dict for gap.json."""
        return {
            'name': self.name,
            'effects': list(self.effects),
            'parameters': [p.to_dict() for p in self.parameters],
            'heldout_share': self.share,
            'heldout_share_interval': list(self.share_interval),
            'penalised_share': self.penalised_share,
            'n_parameters': self.n_parameters,
            'split_shares': self.split_shares,
            'split_share_intervals': {k: list(v) for k, v in self.split_share_intervals.items()},
        }


def shares(base_sums: np.ndarray, model_sums: np.ndarray) -> np.ndarray:
    """Share of the baseline gap score removed by the model (vectorised; 0 where the baseline has no gap)."""
    gb = score_of_sums(base_sums)
    gm = score_of_sums(model_sums)
    return np.where(gb > 0, 1.0 - gm / np.where(gb > 0, gb, 1.0), 0.0)


def score_candidate(
    name: str,
    grid: CandidateGrid,
    infos: Mapping[str, EffectInfo],
    base_stats: np.ndarray,
    splits: Sequence[Split],
    weights: np.ndarray,
    config: SelectionConfig,
) -> CandidateResult:
    """Fit on training folds, score out of fold against the baseline, bootstrap the share and the parameter."""
    oof, oof_index = out_of_fold(grid, splits)
    share = float(shares(base_stats.sum(axis=0), oof.sum(axis=0)))
    samples = shares(weights @ base_stats, weights @ oof)
    interval = bootstrap_interval(samples, config.confidence)
    split_shares, split_intervals = {}, {}
    for s in splits:
        if s.kind == 'kfold':
            continue
        split_shares[s.name] = float(shares(base_stats[s.test].sum(axis=0), split_test_sums(grid, s)))
        samples_s = split_share_samples(grid, s, base_stats, weights)
        split_intervals[s.name] = bootstrap_interval(samples_s, config.confidence)
    # final value: fitted on all runs; its interval from the bootstrap refits
    full = int(fit_weights(grid, np.ones((1, base_stats.shape[0])))[0])
    boot = grid.values[fit_weights(grid, weights)]
    gaps = np.diff(grid.values)
    near = gaps[max(full - 1, 0) : full + 1]
    step = float(near.max()) if near.size else 0.0  # the grid's spacing at the fitted value
    info = infos[grid.varied]
    params = [
        FittedParameter(eff, infos[eff].parameter, infos[eff].unit, float(val), (float(val), float(val)), 0.0)
        for eff, val in grid.fixed.items()
    ]
    params.append(
        FittedParameter(
            grid.varied,
            info.parameter,
            info.unit,
            float(grid.values[full]),
            bootstrap_interval(boot, config.confidence),
            step,
        )
    )
    # a fit whose bootstrap refits reach the effect's off value cannot be told from no effect: it explains
    # nothing, whatever its share (noise fitted by an offset of the measurement chain, say)
    lo, hi = params[-1].interval
    established = not lo <= info.default <= hi
    penalised = (share if established else min(share, 0.0)) - config.penalty_per_parameter * len(grid.effects)
    return CandidateResult(
        name=name,
        effects=grid.effects,
        parameters=params,
        share=share,
        share_interval=interval,
        penalised_share=penalised,
        split_shares=split_shares,
        oof_stats=oof,
        oof_index=oof_index,
        share_samples=samples,
        grid=grid,
        full_index=full,
        split_share_intervals=split_intervals,
    )


def split_share_samples(grid: CandidateGrid, split: Split, base_stats: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """Bootstrap samples of a split's held-out share, the parameter refitted on each resample's training runs.

    Each resample of whole cells weighs the split's training runs (the refit) and its test runs (the score)
    alike, so the interval holds both the fit's uncertainty where the campaign extrapolates and the test
    side's own scatter.
    """
    train = np.zeros(base_stats.shape[0])
    train[split.train] = 1.0
    test = np.zeros(base_stats.shape[0])
    test[split.test] = 1.0
    j = fit_weights(grid, weights * train)
    w_test = weights * test
    model = np.einsum('br,brs->bs', w_test, grid.stats[j])
    return shares(w_test @ base_stats, model)


@dataclass(frozen=True)
class Decision:
    """The diagnosis's answer: the identified effect(s), those it cannot be told from, or none."""

    identified: tuple[str, ...]  # () = none of the candidates
    indistinguishable: tuple[str, ...]  # candidates named together with the best one (best first)
    best: str
    explained_share: float  # held-out share of the best candidate (penalised)
    unexplained_share: float
    reason: str
    refusal: Refusal | None = None  # the guard that refused the best candidate (None: identified, or no fit)

    def to_dict(self) -> dict[str, object]:
        """Plain dict for gap.json."""
        return {
            'identified': list(self.identified) or None,
            'indistinguishable': list(self.indistinguishable),
            'best_candidate': self.best,
            'explained_share': self.explained_share,
            'unexplained_share': self.unexplained_share,
            'reason': self.reason,
        }

    @classmethod
    def refused(
        cls, refusal: Refusal, best: str = '', explained_share: float = 0.0, unexplained_share: float = 1.0
    ) -> Decision:
        """None of the candidates, as a guard decided."""
        return cls(
            identified=(),
            indistinguishable=(),
            best=best,
            explained_share=explained_share,
            unexplained_share=unexplained_share,
            reason=refusal.message,
            refusal=refusal,
        )


def rank_candidates(
    campaign: MeasuredCampaign,
    solver: InBand,
    effects: Mapping[str, EffectInfo],
    names: Sequence[str],
    base_stats: np.ndarray,
    splits: Sequence[Split],
    weights: np.ndarray,
    config: SelectionConfig,
    *,
    grid_size: int,
    refine: int,
    refine_top: int,
    tolerance_rel: float,
    progress: Progress | None = None,
) -> list[CandidateResult]:
    """Fit every candidate over its grid, refine the promising ones, score each held out: best first.

    Refined: the `refine_top` best in sample, and any whose in-sample share could reach `min_share`.
    """
    grids: dict[str, CandidateGrid] = {}
    prefetch(campaign, solver, [{n: float(v)} for n in names for v in effects[n].grid(grid_size)])
    for k, name in enumerate(names):
        if progress is not None:
            progress(f'candidate {name} ({k + 1}/{len(names)})', 0, grid_size)
        grids[name] = solve_grid(
            campaign, solver, name, effects[name].grid(grid_size), tolerance_rel, progress=progress
        )
    optimistic = {n: insample_share(g, base_stats) for n, g in grids.items()}
    order = sorted(names, key=lambda n: -optimistic[n])
    refined = [n for n in order if order.index(n) < refine_top or optimistic[n] >= config.min_share]
    prefetch(campaign, solver, [{n: float(v)} for n in refined for v in refined_values(grids[n], refine)])
    for n in refined:
        grids[n] = refine_grid(campaign, solver, grids[n], refine, tolerance_rel, progress)
    return sorted(
        (score_candidate(n, grids[n], effects, base_stats, splits, weights, config) for n in names),
        key=lambda c: -c.penalised_share,
    )


def decide(ranked: Sequence[CandidateResult], config: SelectionConfig) -> Decision:
    """Identify the best candidate, name the ones it cannot be told from, or answer none."""
    best = ranked[0]
    unexplained = float(max(0.0, 1.0 - max(best.penalised_share, 0.0)))
    if best.penalised_share < config.min_share:
        refusal = Refusal(
            MIN_SHARE,
            f'best candidate {best.name} explains {best.penalised_share:.0%} of the held-out gap '
            f'(< {config.min_share:.0%}): none of the candidates',
        )
        return Decision.refused(refusal, best.name, best.penalised_share, unexplained)
    if best.share_interval[0] <= 0:
        refusal = Refusal(
            SHARE_INTERVAL,
            f'best candidate {best.name}: bootstrap interval of its share reaches '
            f'{best.share_interval[0]:.0%} (<= 0): none of the candidates',
        )
        return Decision.refused(refusal, best.name, best.penalised_share, unexplained)
    tied = [best.name]
    for other in ranked[1:]:
        if other.penalised_share < config.min_share:
            continue
        diff = best.share_samples - other.share_samples
        if float(np.mean(diff <= 0)) >= config.tie_probability:
            tied.append(other.name)
    reason = f'{best.name} explains {best.penalised_share:.0%} of the held-out gap'
    if len(tied) > 1:
        reason += f'; cannot be told from {", ".join(tied[1:])} on the measured points'
    return Decision(
        identified=best.effects,
        indistinguishable=tuple(tied) if len(tied) > 1 else (),
        best=best.name,
        explained_share=best.penalised_share,
        unexplained_share=unexplained,
        reason=reason,
    )
