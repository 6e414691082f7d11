"""The guards: every check that refuses an answer, each returning a `Refusal` that names it, or None.

Input guards (runs the model cannot be asked at, unknown candidates, too few runs to hold out), the
decision's (`selection.decide`: too small a share, an interval reaching zero), the second effect's
(`forward_selection`: extrapolation, agreement) and the final guards on an identified model. docs/gap.md,
"Final guards", gives the cases that made each final guard necessary.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from gap_diagnosis.chain import CHAIN
from gap_diagnosis.comparison.metrics import FP, FP_DISPLACED, SUM_ABS, TP
from gap_diagnosis.errors import GapError
from gap_diagnosis.fitting.holdout import bootstrap_interval, cell_groups
from gap_diagnosis.inputs import MeasuredCampaign
from gap_diagnosis.prediction import EffectInfo, InBand

if TYPE_CHECKING:
    from gap_diagnosis.comparison.before_after import Comparison
    from gap_diagnosis.selection import CandidateResult, SelectionConfig

MIN_RUNS = 6
MIN_CELLS = 3

TOO_FEW_RUNS = 'too_few_runs'
NO_ENGINE = 'no_engine'
MIN_SHARE = 'min_share'
SHARE_INTERVAL = 'share_interval'
EXTRAPOLATION = 'extrapolation'
AGREEMENT = 'agreement'
F1_LOSS = 'f1_loss'
DELETED_HEARD = 'deleted_heard'
DELETED_SHIFTED = 'deleted_shifted'
GAINED_ERROR = 'gained_error'
SHARE_LOW = 'share_low'
TIED = 'tied'
GUARDS = (
    NO_ENGINE,
    TOO_FEW_RUNS,
    MIN_SHARE,
    SHARE_INTERVAL,
    EXTRAPOLATION,
    AGREEMENT,
    TIED,
    F1_LOSS,
    DELETED_HEARD,
    DELETED_SHIFTED,
    GAINED_ERROR,
    SHARE_LOW,
)
"""Every guard's name, in the order the pipeline applies them."""


@dataclass(frozen=True)
class Refusal:
    """Which guard refused (one of GUARDS) and why, in one sentence for the report."""

    guard: str
    message: str

    def __post_init__(self) -> None:
        if self.guard not in GUARDS:
            msg = f'unknown guard {self.guard!r}; known: {GUARDS}'
            raise ValueError(msg)

    def __str__(self) -> str:
        return self.message


class GainedHits(NamedTuple):
    """The hits a correction gains out of fold and how far from their tones they sit, against the baseline's."""

    n: float
    error_ratio: float  # their mean |error| over the baseline hits' mean |error|
    mean_abs_error_hz: float
    error_ratio_low: float  # the low end of the ratio's bootstrap interval


def complete_runs(campaign: MeasuredCampaign) -> tuple[MeasuredCampaign, list[dict[str, object]]]:
    """Leave out the aborted applications (STOPPED, FAULT, CUT_SHORT): their tones cover part of a hold only.

    Read as ordinary runs, a stopped application's silence would count as the brake's. Each is named with
    its outcome; a campaign with nothing but aborted runs is refused.
    """
    keep = [i for i, r in enumerate(campaign.runs) if not r.aborted]
    aborted: list[dict[str, object]] = [
        {'source': r.source, 'run_id': r.run_id, 'step_index': r.step_index, 'outcome': r.outcome}
        for r in campaign.runs
        if r.aborted
    ]
    if not keep:
        msg = f'all {len(campaign.runs)} runs are aborted (first: {aborted[0]["outcome"]}): nothing to diagnose'
        raise GapError(msg)
    return (campaign if not aborted else campaign.subset(keep)), aborted


def askable_runs(campaign: MeasuredCampaign, solver: InBand) -> tuple[MeasuredCampaign, list[dict[str, object]]]:
    """Leave out the runs the model refuses (e.g. a released brake at 0 bar), naming each and why."""
    from cea_predictor.errors import CeaError

    keep, excluded = [], []
    for i, r in enumerate(campaign.runs):
        try:
            solver(r.point, {})
        except CeaError as exc:
            excluded.append({'source': r.source, 'run_id': r.run_id, 'step_index': r.step_index, 'reason': str(exc)})
            continue
        keep.append(i)
    if not keep:
        msg = f'the model cannot be asked at any of the {len(campaign.runs)} runs: {excluded[0]["reason"]}'
        raise GapError(msg)
    return (campaign if len(keep) == len(campaign.runs) else campaign.subset(keep)), excluded


def candidate_names(effects: Mapping[str, EffectInfo], chosen: Sequence[str] | None) -> list[str]:
    """The candidate effects to fit: the chosen ones (each known), else every effect marked candidate."""
    if chosen is None:
        names = [n for n, e in effects.items() if e.candidate]
    else:
        unknown = [n for n in chosen if n not in effects]
        if unknown:
            msg = f'candidate effect(s) {unknown} unknown; known: {sorted(effects)}'
            raise GapError(msg)
        names = list(chosen)
    if not names:
        msg = 'no candidate effects to diagnose with'
        raise GapError(msg)
    return names


def too_few_to_hold_out(campaign: MeasuredCampaign) -> Refusal | None:
    """Why the campaign is too small to hold runs out (then only the gap and where it lies), or None."""
    n_runs = len(campaign.runs)
    n_cells = int(np.unique(cell_groups(campaign)).size)
    if n_runs < MIN_RUNS or n_cells < MIN_CELLS:
        return Refusal(
            TOO_FEW_RUNS,
            f'{n_runs} runs in {n_cells} operating cells: too few to hold runs out (need at least '
            f'{MIN_RUNS} runs in {MIN_CELLS} cells); the gap and where it lies only',
        )
    return None


def final_guards(
    model: CandidateResult, comparison: Comparison, base_stats: np.ndarray, weights: np.ndarray, sel: SelectionConfig
) -> Refusal | None:
    """The first guard an identified model fails (its message naming the model), or None: it stands.

    Each guard refuses a fit that earns its share without being a cause of the gap.
    """
    f1_shrink = comparison.shrink['one_minus_f1'].value
    if math.isfinite(f1_shrink) and f1_shrink < -sel.max_f1_loss:
        # a correction that makes the reported 1 - F1 grow on held-out runs is a degenerate fit (e.g. an
        # effect silencing the whole brake scores on the silent runs), not an explanation
        return Refusal(
            F1_LOSS, f'{model.name} would raise the held-out 1 - F1 by {-f1_shrink:.0%} (> {sel.max_f1_loss:.0%})'
        )
    disagreement = agreement_refusal(comparison, sel)
    if disagreement is not None:
        return Refusal(AGREEMENT, f'{model.name} {disagreement.message}')
    deleted = deleted_heard_share(base_stats, model.oof_stats)
    if deleted > sel.max_deleted_heard:
        # the share is earned by deleting a mode the bench hears shifted (in the runs where detection missed
        # it), not by moving it onto its tone: that is not the mode's cause either
        return Refusal(
            DELETED_HEARD,
            f'{model.name} removes false alarms mostly by deleting modes the bench hears shifted ({deleted:.0%} '
            f'of the removed false alarms were displaced tones, > {sel.max_deleted_heard:.0%})',
        )
    shifted = deleted_shifted_refusal(comparison, sel)
    if shifted is not None:
        return Refusal(DELETED_SHIFTED, f'{model.name} {shifted.message}')
    gained = gained_hit_error(base_stats, model.oof_stats, weights, sel.confidence)
    if gained is not None and gained.error_ratio_low > sel.max_gained_error_ratio:
        # the cause of a gap moves modes onto the tones the bench hears, as close as the baseline's own hits
        # (the bench's drift and scatter); hits gained far looser are modes made unstable near a tone
        return Refusal(
            GAINED_ERROR,
            f'{model.name} gains {gained.n:.0f} held-out hits matched {gained.mean_abs_error_hz:.1f} Hz off on '
            f"average, {gained.error_ratio:.1f} times the baseline hits' error (interval from "
            f'{gained.error_ratio_low:.1f}, > {sel.max_gained_error_ratio:g}): modes made unstable near the '
            f'tones, not moved onto them',
        )
    lost = extrapolation_lost(model, sel.max_extrapolation_loss)
    if lost and any(e not in CHAIN for e in model.effects):
        # the extrapolation splits apply to every identified physics effect, the first included: a stability-only
        # fit to structure inside the measured range (damping deleting unheard modes) loses where the campaign
        # extrapolates. Not to a recorded-point offset, whose footprint is the squeal window's edges: a true
        # +0.5 bar offset fitted on the low pressures alone lost 22 % on the high ones (docs/gap.md)
        worst = ', '.join(f'{-v:.0%} on {k}' for k, v in lost.items())
        return Refusal(EXTRAPOLATION, f'{model.name} loses {worst} of the gap (extrapolation, interval below)')
    return share_low_refusal(model, sel)


def share_low_refusal(model: CandidateResult, sel: SelectionConfig) -> Refusal | None:
    """Why an identified model does not surely explain the minimum share, or None.

    The best of many candidates is chosen for its high held-out share, so its point share is biased upward,
    most of all where no candidate is at work: the best proxy of a non-candidate cause (the gyroscopic terms
    taken as pad_scatter at signal level: 14 % [7 %, 23 %]) sits just above the minimum. The low end of its
    interval, less the penalty per parameter, must reach `min_share` too.
    """
    low = model.share_interval[0] - sel.penalty_per_parameter * model.n_parameters
    if low < sel.min_share:
        return Refusal(
            SHARE_LOW,
            f'{model.name} explains {model.penalised_share:.0%} of the held-out gap, but its interval reaches '
            f'{low:.0%} (penalty off, < {sel.min_share:.0%}): it does not surely explain a meaningful share',
        )
    return None


def extrapolation_lost(model: CandidateResult, max_loss: float) -> dict[str, float]:
    """The extrapolation splits on which a model surely loses more than `max_loss` of the gap: {split: share}.

    Judged on the upper end of the split share's bootstrap interval (the parameter refitted on each
    resample's training runs): a split's test side is a third of the runs at one end of a variable, where a
    true effect fitted on the rest can still miss by its fit's scatter (pad_modulus_temperature -0.005 on
    the 200-run benchmark: -17 % on the hottest runs as a point, its interval reaching above 0); a
    wrongly shaped fit loses there whatever the resample. Without intervals, the point share decides.
    """
    out = {}
    for k, v in model.split_shares.items():
        high = model.split_share_intervals.get(k, (v, v))[1]
        if v < -max_loss and not high >= -max_loss:
            out[k] = v
    return out


def agreement_refusal(comparison: Comparison, sel: SelectionConfig) -> Refusal | None:
    """Why a correction does not make the model agree more with what the bench hears, or None.

    Where the reference (`comparison.before`) already hears what it predicts (F1 >= min_baseline_f1), a
    cause makes them agree on more modes (1 - F1 shrinks) or moves the modes they share closer to their
    tones (the kept tones' |error| shrinks); trading hits for false alarms does neither.
    """
    f1_shrink = comparison.shrink['one_minus_f1'].value
    kept_shrink = comparison.kept_pairs_shrink
    if (
        math.isfinite(f1_shrink)
        and comparison.before.f1 >= sel.min_baseline_f1
        and f1_shrink < sel.min_agreement_gain
        and not (math.isfinite(kept_shrink) and kept_shrink >= sel.min_agreement_gain)
    ):
        return Refusal(
            AGREEMENT,
            f'shrinks neither the held-out 1 - F1 ({f1_shrink:.0%}) nor the error of the tones matched before '
            f'and after ({kept_shrink:.0%}) by {sel.min_agreement_gain:.0%} (F1 before '
            f'{comparison.before.f1:.2f}): it does not make the model agree more with what the bench hears',
        )
    return None


def deleted_shifted_refusal(comparison: Comparison, sel: SelectionConfig) -> Refusal | None:
    """Why a correction deletes the hits the bench hears shifted instead of moving them, or None.

    The hit-side counterpart of `deleted_heard_share`, per mode family (the model's mode label): a baseline
    hit farther from its tone than `shifted_repeatabilities` of the bench's tone repeatability is the mode
    heard shifted. A cause of the shift moves the family onto its tones; a correction that turns most of the
    family's hits into misses (more than `max_deleted_heard`, at least 3) has made a heard mode stable.
    """
    label, n, hits = comparison.deleted_shifted
    if n >= 3 and n > sel.max_deleted_heard * hits:
        return Refusal(
            DELETED_SHIFTED,
            f'turns {n} of the {hits} held-out hits of the {label} modes into misses, hits the bench hears '
            f'shifted (more than {comparison.shifted_above_hz:.0f} Hz, {sel.shifted_repeatabilities:g} tone '
            f'repeatabilities, from their tones; > {sel.max_deleted_heard:.0%}): it deletes the mode instead '
            f'of moving it onto its tones',
        )
    return None


def deleted_heard_share(base_stats: np.ndarray, model_stats: np.ndarray) -> float:
    """Share of the false alarms a correction removes that were displaced modes deleted rather than moved.

    A displaced false alarm has a missed tone within 3 tolerances in its run: the bench hears that mode,
    shifted. A correction that turns it into a hit moves it (each hit gained accounts for one); one that
    just makes it stable deletes it. Computed on held-out (out-of-fold) counts; 0 when nothing is removed.
    """
    b, m = base_stats.sum(axis=0), model_stats.sum(axis=0)
    removed = b[FP] - m[FP]
    if removed <= 0:
        return 0.0
    deleted = max(0.0, (b[FP_DISPLACED] - m[FP_DISPLACED]) - max(0.0, m[TP] - b[TP]))
    return float(min(deleted, removed) / removed)


def gained_hit_error(
    base_stats: np.ndarray,
    model_stats: np.ndarray,
    weights: np.ndarray | None = None,
    confidence: float = 0.90,
    min_gain: float = 0.05,
) -> GainedHits | None:
    """Hits a correction gains out of fold, their mean |error| [Hz], its ratio to the baseline's, and its low end.

    The gained hits' error is the marginal one, (sum |error| after - before) / (hits after - before), so a
    correction that also brings the kept pairs closer is credited for it. None when the correction gains
    fewer than `min_gain` of the baseline's hits (or 3): too few to judge; and None when it gains more hits
    than the baseline had: then the baseline's hits are no measure of the bench's scatter, the pairing of
    many modes with many tones sets the error (a falling friction curve: the truth itself pairs 3x looser).
    The low end is that of the ratio's bootstrap interval over `weights` (without weights, the ratio itself).
    """

    def ratio(b: np.ndarray, m: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        n = m[..., TP] - b[..., TP]
        judged = (n >= np.maximum(3.0, min_gain * b[..., TP])) & (n <= b[..., TP])
        ok = judged & (b[..., TP] > 0) & (b[..., SUM_ABS] > 0)
        err = np.where(ok, np.maximum(0.0, m[..., SUM_ABS] - b[..., SUM_ABS]) / np.where(ok, n, 1.0), np.nan)
        base_err = np.where(ok, b[..., SUM_ABS] / np.where(ok, b[..., TP], 1.0), np.nan)
        return n, err, err / base_err

    n, err, r = ratio(base_stats.sum(axis=0), model_stats.sum(axis=0))
    if not np.isfinite(r):
        return None
    low = float(r)
    if weights is not None:
        samples = ratio(weights @ base_stats, weights @ model_stats)[2]
        # a resample with too few gained hits to judge counts as no evidence against the correction
        low = bootstrap_interval(np.nan_to_num(samples, nan=0.0), confidence)[0]
    return GainedHits(float(n), float(r), float(err), low)
