"""Forward selection: a second effect on top of the identified one, kept only if it explains more held out.

Each other candidate is fitted with the first effect held at its all-runs value. It is kept when its
penalised gain over the first effect alone reaches `min_increment` with a bootstrap interval above zero,
it loses no extrapolation split (`extrapolation_losses`), and, against the first effect alone, it makes the
model agree more with what the bench hears (`guards.agreement_refusal`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from gap_diagnosis.chain import MEASUREMENT
from gap_diagnosis.comparison.before_after import compare
from gap_diagnosis.fitting.grid import Progress, insample_share, predictions, prefetch, refine_grid, solve_grid
from gap_diagnosis.fitting.holdout import Split, bootstrap_interval
from gap_diagnosis.guards import AGREEMENT, EXTRAPOLATION, TIED, Refusal, agreement_refusal
from gap_diagnosis.inputs import MeasuredCampaign
from gap_diagnosis.prediction import EffectInfo, InBand
from gap_diagnosis.selection import CandidateResult, SelectionConfig, score_candidate, shares


@dataclass
class ForwardSelection:
    """The model forward selection ends with, every pair it tried, and why it refused the promising ones."""

    model: CandidateResult  # the first effect alone, or the pair that adds most
    tried: list[CandidateResult] = field(default_factory=list)
    refused: list[Refusal] = field(default_factory=list)


def forward_select(
    campaign: MeasuredCampaign,
    solver: InBand,
    effects: Mapping[str, EffectInfo],
    names: Sequence[str],
    first: CandidateResult,
    base_stats: np.ndarray,
    splits: Sequence[Split],
    weights: np.ndarray,
    sel: SelectionConfig,
    *,
    grid_size: int,
    refine: int,
    tolerance_rel: float,
    progress: Progress | None = None,
    on_top: bool = False,
) -> ForwardSelection:
    """Try each other candidate on top of the first (held at its full-data value); keep one only if it adds.

    The increment is measured against the first effect at the same full-data value, so the first
    effect's own fit enters both sides alike and the comparison stays held out for the second.
    `on_top`: the first is the observation account, the baseline the others must improve on; the increment
    is then a share of the gap left after it and must reach `min_share` (the identification threshold with
    the observation in the baseline), down to the low end of its interval less the penalty; an increment
    the bootstrap cannot tell from another candidate's (that passes too) is nobody's: none is kept (`TIED`).
    """
    fixed = first.grid.effects_at(first.full_index)
    ref_stats = first.grid.stats[first.full_index]
    ref_samples = shares(weights @ base_stats, weights @ ref_stats)
    ref_share = float(shares(base_stats.sum(axis=0), ref_stats.sum(axis=0)))
    ref_preds = predictions(campaign, solver, fixed)  # the first effect alone (all solved in its grid)
    result = ForwardSelection(first)
    threshold = sel.min_share if on_top else sel.min_increment
    left = np.maximum(1.0 - ref_samples, 1e-9) if on_top else np.ones_like(ref_samples)
    left_all = max(1.0 - ref_share, 1e-9) if on_top else 1.0
    passed: list[tuple[float, CandidateResult]] = []
    prefetch(
        campaign, solver, [{**fixed, n: float(v)} for n in names if n not in fixed for v in effects[n].grid(grid_size)]
    )
    for name in names:
        if name in fixed:
            continue
        grid = solve_grid(
            campaign, solver, name, effects[name].grid(grid_size), tolerance_rel, fixed=fixed, progress=progress
        )
        if (insample_share(grid, base_stats) - ref_share) / left_all >= threshold:
            grid = refine_grid(campaign, solver, grid, refine, tolerance_rel, progress)
        cand = score_candidate(f'{first.name} + {name}', grid, effects, base_stats, splits, weights, sel)
        result.tried.append(cand)
        gain = (cand.share - ref_share) / left_all - sel.penalty_per_parameter
        gain_low = bootstrap_interval((cand.share_samples - ref_samples) / left, sel.confidence)[0]
        # on top of the observation, the increment must hold down to its interval (as `guards.share_low_refusal`)
        low_needed = threshold + sel.penalty_per_parameter if on_top else 0.0
        if not (gain >= threshold and (gain_low >= low_needed if on_top else gain_low > 0)):
            continue
        # not for a recorded-point offset, whose footprint is the squeal window's edges (as in the final guard)
        losses: dict[str, float] = {}
        if effects[name].kind != MEASUREMENT:
            losses = extrapolation_losses(first, cand, sel.max_extrapolation_loss)
        if losses:
            lost = ', '.join(f'{v:.0%} on "{k}"' for k, v in losses.items())
            result.refused.append(
                Refusal(EXTRAPOLATION, f'{name} would add {gain:.0%} but loses {lost} (extrapolation)')
            )
            continue
        # against the first effect alone, the pair must make the model agree more with what is heard
        pair_preds = [
            solver(r.point, cand.grid.effects_at(int(j))) for r, j in zip(campaign.runs, cand.oof_index, strict=True)
        ]
        versus_first = compare(
            campaign, ref_preds, pair_preds, ref_stats, cand.oof_stats, weights, tolerance_rel, sel.confidence
        )
        disagreement = agreement_refusal(versus_first, sel)
        if disagreement is not None:
            result.refused.append(
                Refusal(
                    AGREEMENT, f'{name} would add {gain:.0%} but {disagreement.message} (against {first.name} alone)'
                )
            )
            continue
        passed.append((gain, cand))
    if not passed:
        return result
    gain, best = max(passed, key=lambda gc: gc[0])
    tied = [
        c
        for _, c in passed
        if c is not best and float(np.mean(best.share_samples - c.share_samples <= 0)) >= sel.tie_probability
    ]
    if on_top and tied:
        names_tied = ', '.join(c.effects[-1] for c in tied)
        result.refused.append(
            Refusal(
                TIED,
                f'{best.effects[-1]} would add {gain:.0%} on top of {first.name} but cannot be told from '
                f"{names_tied} on the measured points (the increment is no one effect's)",
            )
        )
        return result
    result.model = best
    return result


def extrapolation_losses(first: CandidateResult, pair: CandidateResult, max_loss: float) -> dict[str, float]:
    """The extrapolation splits on which adding the second effect loses more than `max_loss` of the gap.

    A second effect that fits structure inside the measured range (a proxy for something no candidate
    models) but is wrongly shaped fails where the campaign extrapolates: trained on the low 70 % of a
    variable, tested on the high 30 %. The pair holds its first effect at the all-runs value, which
    favours the pair; losing there anyway is strong evidence against the second effect.
    """
    return {
        k: first.split_shares[k] - v
        for k, v in pair.split_shares.items()
        if k in first.split_shares and first.split_shares[k] - v > max_loss
    }
