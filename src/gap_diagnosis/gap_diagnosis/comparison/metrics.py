"""Gap metrics of a model against a measured campaign: hits, false alarms, misses, F1, frequency error.

Per-run counts are kept additive (`STATS` columns), so that the metrics of any subset of runs (a
training fold, a bootstrap resample) are one weighted sum away, without matching again.
Frequency error is measured minus predicted (Hz): negative means the bench squeals below the model.

A false alarm whose run also has a missed tone within DISPLACED_FACTOR tolerances (matched one to one
among the leftovers) is a *displaced* mode: heard, but shifted beyond the tolerance. The reported
metrics count it as a false alarm and a miss, as defined; the gap score forgives the false alarm and
keeps the miss, so that a candidate gains nothing by deleting a shifted mode (only by moving it onto its
tone), while removing a mode that is truly silent still gains.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass

import numpy as np
from scipy.stats import spearmanr

from gap_diagnosis.comparison.matching import match
from gap_diagnosis.inputs import MeasuredCampaign
from gap_diagnosis.prediction import UnstableModes

STATS = (
    'tp',
    'fp',
    'fn',
    'sum_err_hz',
    'sum_abs_err_hz',
    'sum_norm_err',
    'run_pred',
    'run_heard',
    'run_both',
    'fp_displaced',
    'tn_run',
)
TP, FP, FN, SUM_ERR, SUM_ABS, SUM_NORM, RUN_PRED, RUN_HEARD, RUN_BOTH, FP_DISPLACED, TN_RUN = range(len(STATS))
DISPLACED_FACTOR = 3.0
"""A false alarm with a missed tone within this many tolerances in the same run is a displaced mode."""


@dataclass(frozen=True)
class Pair:
    """A predicted unstable mode matched to a measured tone in one run."""

    run: int
    predicted_hz: float
    measured_hz: float
    real_part_per_s: float
    level_dba: float
    label: str


@dataclass(frozen=True)
class Unmatched:
    """A false alarm (predicted, not heard) or a miss (heard, not predicted) in one run."""

    run: int
    frequency_hz: float
    kind: str  # 'false_alarm' or 'miss'
    label: str  # model's label for false alarms, '' for misses
    real_part_per_s: float
    level_dba: float


@dataclass(frozen=True)
class GapMetrics:
    """The gap between a model and a campaign, over a set of runs."""

    n_runs: int
    true_hits: int
    false_alarms: int
    misses: int
    precision: float
    recall: float
    f1: float
    mean_error_hz: float  # measured - predicted, matched pairs
    mean_abs_error_hz: float
    normalised_error: float  # mean |error| / tolerance over matched pairs, 1 when none matched
    score: float  # 1 - F1' (1 - normalised_error), F1' forgiving displaced false alarms
    run_agreement: float  # share of runs where "squeals" (any unstable mode) agrees with the bench
    displaced: int = 0  # false alarms with a missed tone within 3 tolerances (shifted modes)
    growth_level_spearman: float = math.nan

    def to_dict(self) -> dict[str, float | int | None]:
        """Plain dict for gap.json (NaN becomes None)."""
        return {k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in asdict(self).items()}


def run_stats(
    campaign: MeasuredCampaign,
    predictions: Sequence[UnstableModes],
    tolerance_rel: float,
    pairs: list[Pair] | None = None,
    unmatched: list[Unmatched] | None = None,
) -> np.ndarray:
    """Additive per-run counts (rows: runs, columns: STATS); optionally collects the pairs and unmatched."""
    n = len(campaign.runs)
    if len(predictions) != n:
        msg = f'{len(predictions)} predictions for {n} runs'
        raise ValueError(msg)
    out = np.zeros((n, len(STATS)))
    for i, (pred, tones) in enumerate(zip(predictions, campaign.tones, strict=True)):
        meas = np.array([t.frequency_hz for t in tones], dtype=float)
        pi, mi = match(pred.frequency_hz, meas, tolerance_rel)
        tp = pi.size
        err = meas[mi] - pred.frequency_hz[pi]
        out[i, TP] = tp
        out[i, FP] = pred.n - tp
        out[i, FN] = meas.size - tp
        out[i, SUM_ERR] = err.sum()
        out[i, SUM_ABS] = np.abs(err).sum()
        out[i, SUM_NORM] = (np.abs(err) / (tolerance_rel * pred.frequency_hz[pi])).sum()
        out[i, RUN_PRED] = float(pred.n > 0)
        out[i, RUN_HEARD] = float(meas.size > 0)
        out[i, RUN_BOTH] = float(pred.n > 0) * float(meas.size > 0)
        out[i, TN_RUN] = float(pred.n == 0 and meas.size == 0)
        if tp < pred.n and tp < meas.size:
            left_p = np.setdiff1d(np.arange(pred.n), pi)
            left_m = np.setdiff1d(np.arange(meas.size), mi)
            dp, _ = match(pred.frequency_hz[left_p], meas[left_m], min(DISPLACED_FACTOR * tolerance_rel, 0.5))
            out[i, FP_DISPLACED] = dp.size
        if pairs is not None:
            pairs.extend(
                Pair(
                    i,
                    float(pred.frequency_hz[a]),
                    float(meas[b]),
                    float(pred.real_part_per_s[a]),
                    tones[b].level_dba,
                    pred.labels[a],
                )
                for a, b in zip(pi, mi, strict=True)
            )
        if unmatched is not None:
            for a in sorted(set(range(pred.n)) - set(pi.tolist())):
                unmatched.append(
                    Unmatched(
                        i,
                        float(pred.frequency_hz[a]),
                        'false_alarm',
                        pred.labels[a],
                        float(pred.real_part_per_s[a]),
                        math.nan,
                    )
                )
            for b in sorted(set(range(meas.size)) - set(mi.tolist())):
                unmatched.append(Unmatched(i, float(meas[b]), 'miss', '', math.nan, tones[b].level_dba))
    return out


def score_of_sums(sums: np.ndarray) -> np.ndarray:
    """Gap score 1 - F1' x (1 - e), vectorised over the leading axes of summed STATS.

    F1' = 2A / (2A + FP' + FN') with A = hits + silent runs predicted silent (silence is evidence: a run
    correctly predicted quiet is one agreement), FP' the false alarms less the displaced ones, and FN' the
    misses plus one per squealing run predicted silent (the run-level counterpart of the silence credit:
    silencing a squealing brake loses as much per run as a correctly silent run earns, so a model cannot buy
    agreement by silencing the brake); e is the normalised |error| summed over the hits, per agreement (in
    [0, 1]). 0 = no gap, 1 = nothing agrees. A model that predicts everything unstable gains little: its F1'
    stays small however close its few right guesses are.
    """
    agree = sums[..., TP] + sums[..., TN_RUN]
    silenced = sums[..., RUN_HEARD] - sums[..., RUN_BOTH]
    fp, fn = sums[..., FP] - sums[..., FP_DISPLACED], sums[..., FN] + silenced
    denom = 2 * agree + fp + fn
    f1 = np.where(denom > 0, 2 * agree / np.where(denom > 0, denom, 1), 1.0)
    norm = np.where(agree > 0, sums[..., SUM_NORM] / np.where(agree > 0, agree, 1), 0.0)
    return 1.0 - f1 * (1.0 - np.clip(norm, 0.0, 1.0))


def metrics_of_sums(sums: np.ndarray, n_runs: int, spearman: float = math.nan) -> GapMetrics:
    """GapMetrics from one row of summed STATS."""
    tp, fp, fn = (round(float(sums[k])) for k in (TP, FP, FN))
    precision = tp / (tp + fp) if tp + fp else math.nan
    recall = tp / (tp + fn) if tp + fn else math.nan
    denom = 2 * tp + fp + fn
    f1 = 2 * tp / denom if denom else 1.0
    agree = (n_runs - sums[RUN_PRED] - sums[RUN_HEARD] + 2 * sums[RUN_BOTH]) / n_runs if n_runs else math.nan
    return GapMetrics(
        n_runs=n_runs,
        true_hits=tp,
        false_alarms=fp,
        misses=fn,
        precision=precision,
        recall=recall,
        f1=f1,
        mean_error_hz=sums[SUM_ERR] / tp if tp else math.nan,
        mean_abs_error_hz=sums[SUM_ABS] / tp if tp else math.nan,
        normalised_error=(sums[SUM_NORM] / tp if tp else (1.0 if denom else 0.0)),
        score=float(score_of_sums(sums)),
        run_agreement=float(agree),
        displaced=round(float(sums[FP_DISPLACED])),
        growth_level_spearman=spearman,
    )


def spearman_of_pairs(pairs: Sequence[Pair]) -> float:
    """Rank correlation of predicted growth rate with measured level over matched pairs (NaN below 3 pairs)."""
    if len(pairs) < 3:
        return math.nan
    g = np.array([p.real_part_per_s for p in pairs])
    lv = np.array([p.level_dba for p in pairs])
    if np.ptp(g) == 0 or np.ptp(lv) == 0:
        return math.nan
    return float(spearmanr(g, lv).statistic)


def evaluate(
    campaign: MeasuredCampaign,
    predictions: Sequence[UnstableModes],
    tolerance_rel: float,
    runs: np.ndarray | None = None,
) -> tuple[GapMetrics, list[Pair], list[Unmatched]]:
    """All step-1 metrics of a model over the campaign (or the runs at index `runs`)."""
    pairs: list[Pair] = []
    unmatched: list[Unmatched] = []
    stats = run_stats(campaign, predictions, tolerance_rel, pairs, unmatched)
    idx = np.arange(len(campaign.runs)) if runs is None else np.asarray(runs, dtype=int)
    keep = set(idx.tolist())
    pairs = [p for p in pairs if p.run in keep]
    unmatched = [u for u in unmatched if u.run in keep]
    sums = stats[idx].sum(axis=0)
    return metrics_of_sums(sums, idx.size, spearman_of_pairs(pairs)), pairs, unmatched


@dataclass
class ModelGap:
    """One model's gap over the whole campaign: its predictions, per-run counts, metrics, pairs and unmatched."""

    predictions: list[UnstableModes]
    stats: np.ndarray  # (n_runs, len(STATS))
    metrics: GapMetrics
    pairs: list[Pair]
    unmatched: list[Unmatched]


def model_gap(campaign: MeasuredCampaign, predictions: Sequence[UnstableModes], tolerance_rel: float) -> ModelGap:
    """Count, pair and measure a model's predictions against every run of the campaign, in one pass."""
    pairs: list[Pair] = []
    unmatched: list[Unmatched] = []
    stats = run_stats(campaign, predictions, tolerance_rel, pairs, unmatched)
    metrics = metrics_of_sums(stats.sum(axis=0), len(campaign.runs), spearman_of_pairs(pairs))
    return ModelGap(list(predictions), stats, metrics, pairs, unmatched)
