"""A model against a reference (the baseline, or the first effect alone) on the same runs: before and after.

Every step-1 metric before and after, with bootstrap intervals; the shrink of frequency error, 1 - F1 and
the gap score; the tones matched both times (`KeptPairs`); and the mode family whose hits heard shifted
the model deletes most (`DeletedShifted`). The final guards and the forward selection judge on this.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from gap_diagnosis.comparison.metrics import FN, FP, SUM_ABS, TP, GapMetrics, Pair, evaluate, score_of_sums
from gap_diagnosis.fitting.holdout import bootstrap_interval
from gap_diagnosis.inputs import MeasuredCampaign
from gap_diagnosis.prediction import UnstableModes


@dataclass
class Interval:
    """A value with its bootstrap interval."""

    value: float
    low: float
    high: float

    @classmethod
    def of(cls, value: float, samples: np.ndarray, confidence: float) -> Interval:
        """The value with the `confidence` interval of its bootstrap samples (NaN ends without finite samples)."""
        return cls(value, *bootstrap_interval(samples, confidence))

    def to_dict(self) -> dict[str, float | None]:
        """Plain dict (NaN as None)."""
        return {
            k: (v if math.isfinite(v) else None)
            for k, v in (('value', self.value), ('low', self.low), ('high', self.high))
        }


class KeptPairs(NamedTuple):
    """The tones matched both before and after a correction: how many, and their mean |error| each time [Hz]."""

    n: int = 0
    mean_abs_error_before_hz: float = math.nan
    mean_abs_error_after_hz: float = math.nan

    @property
    def shrink(self) -> float:
        """Shrink of their mean |error| (NaN without any)."""
        return (
            1.0 - self.mean_abs_error_after_hz / self.mean_abs_error_before_hz
            if self.n and (self.mean_abs_error_before_hz > 0)
            else math.nan
        )


class DeletedShifted(NamedTuple):
    """The mode family most deleted while heard shifted: its label, such hits turned into misses, its hits."""

    label: str = ''
    n: int = 0
    family_hits: int = 0


@dataclass
class Comparison:
    """Every step-1 metric before and after the correction, on the held-out (out-of-fold) runs."""

    before: GapMetrics
    after: GapMetrics
    intervals: dict[str, tuple[Interval, Interval]]  # metric -> (before, after)
    shrink: dict[str, Interval]  # 'frequency_error', 'one_minus_f1', 'score'
    kept_pairs: KeptPairs = field(default_factory=KeptPairs)
    deleted_shifted: DeletedShifted = field(
        default_factory=DeletedShifted
    )  # hits farther than shifted_above_hz from their tones
    shifted_above_hz: float = math.nan

    def to_dict(self) -> dict[str, object]:
        """Plain dict for gap.json."""
        return {
            'before': self.before.to_dict(),
            'after': self.after.to_dict(),
            'intervals': {k: {'before': b.to_dict(), 'after': a.to_dict()} for k, (b, a) in self.intervals.items()},
            'shrink': {k: v.to_dict() for k, v in self.shrink.items()},
            'kept_pairs': self.kept_pairs._asdict(),  # NaN: null, by report.to_json
            'deleted_shifted': {**self.deleted_shifted._asdict(), 'shifted_above_hz': self.shifted_above_hz},
        }

    @property
    def kept_pairs_shrink(self) -> float:
        """Shrink of the mean |error| over the tones matched both before and after (NaN without any)."""
        return self.kept_pairs.shrink


def f1_of_sums(s: np.ndarray) -> np.ndarray:
    """F1 of summed STATS (1 where nothing is predicted or heard), vectorised over the leading axes."""
    d = 2 * s[..., TP] + s[..., FP] + s[..., FN]
    return np.where(d > 0, 2 * s[..., TP] / np.where(d > 0, d, 1), 1.0)


def mean_abs_error_of_sums(s: np.ndarray) -> np.ndarray:
    """Mean |error| [Hz] of the hits of summed STATS (NaN without hits), vectorised over the leading axes."""
    return np.where(s[..., TP] > 0, s[..., SUM_ABS] / np.where(s[..., TP] > 0, s[..., TP], 1), np.nan)


def _shrink(before: np.ndarray, after: np.ndarray) -> np.ndarray:
    return np.where(before > 0, 1.0 - after / np.where(before > 0, before, 1.0), np.nan)


def compare(
    campaign: MeasuredCampaign,
    base_preds: Sequence[UnstableModes],
    model_preds: Sequence[UnstableModes],
    base_stats: np.ndarray,
    model_stats: np.ndarray,
    weights: np.ndarray,
    tolerance_rel: float,
    confidence: float,
    shifted_hz: float = math.nan,
) -> Comparison:
    """Before/after metrics with bootstrap intervals, and the shrink of frequency error, 1 - F1 and score.

    Also the tones matched both before and after (their mean |error| each time), and the hits before that sat
    more than `shifted_hz` from their tones and are misses after (NaN: not counted).
    """
    before, base_pairs, _ = evaluate(campaign, base_preds, tolerance_rel)
    after, model_pairs, _ = evaluate(campaign, model_preds, tolerance_rel)
    b_err = {(p.run, p.measured_hz): abs(p.measured_hz - p.predicted_hz) for p in base_pairs}
    m_err = {(p.run, p.measured_hz): abs(p.measured_hz - p.predicted_hz) for p in model_pairs}
    kept = sorted(set(b_err) & set(m_err))
    kept_pairs = KeptPairs(
        len(kept),
        float(np.mean([b_err[k] for k in kept])) if kept else math.nan,
        float(np.mean([m_err[k] for k in kept])) if kept else math.nan,
    )
    deleted_shifted = most_deleted_family(base_pairs, set(m_err), shifted_hz)
    bs, ms = weights @ base_stats, weights @ model_stats
    f1, mae = f1_of_sums, mean_abs_error_of_sums

    def iv(value: float, samples: np.ndarray) -> Interval:
        return Interval.of(value, samples, confidence)

    intervals = {
        'f1': (iv(before.f1, f1(bs)), iv(after.f1, f1(ms))),
        'mean_abs_error_hz': (iv(before.mean_abs_error_hz, mae(bs)), iv(after.mean_abs_error_hz, mae(ms))),
        'score': (iv(before.score, score_of_sums(bs)), iv(after.score, score_of_sums(ms))),
    }
    full_b, full_m = base_stats.sum(axis=0), model_stats.sum(axis=0)
    shrinks = {
        'frequency_error': iv(float(_shrink(mae(full_b), mae(full_m))), _shrink(mae(bs), mae(ms))),
        'one_minus_f1': iv(float(_shrink(1 - f1(full_b), 1 - f1(full_m))), _shrink(1 - f1(bs), 1 - f1(ms))),
        'score': iv(
            float(_shrink(score_of_sums(full_b), score_of_sums(full_m))),
            _shrink(score_of_sums(bs), score_of_sums(ms)),
        ),
    }
    return Comparison(before, after, intervals, shrinks, kept_pairs, deleted_shifted, shifted_hz)


def most_deleted_family(base_pairs: Sequence[Pair], kept: set[tuple[int, float]], shifted_hz: float) -> DeletedShifted:
    """The mode family whose hits heard shifted a correction deletes most (hits not in `kept` after it).

    Shifted: farther than `shifted_hz` from their tones (NaN: none counted). Families with at least 3 such hits
    come first (fewer are too few to judge, and must not hide one that can be). Empty when none is deleted.
    """
    hits: dict[str, int] = {}
    deleted: dict[str, int] = {}
    for p in base_pairs:
        hits[p.label] = hits.get(p.label, 0) + 1
        if (p.run, p.measured_hz) not in kept and abs(p.measured_hz - p.predicted_hz) > shifted_hz:
            deleted[p.label] = deleted.get(p.label, 0) + 1
    if not deleted:
        return DeletedShifted()
    label = max(deleted, key=lambda k: (deleted[k] >= 3, deleted[k] / hits[k], deleted[k]))
    return DeletedShifted(label, deleted[label], hits[label])
