"""The whole diagnosis: baseline gap, where it lies, which candidate effect explains it, how far it shrinks.

`diagnose(campaign, solve, effects)` takes the model as a `SolveFn` (the CEA engine through
`model.engine_solver()`, or any model of the same shape) and the effect registry; it never sees
which effect, if any, made the measured data.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from gap_diagnosis.comparison.matching import DEFAULT_TOLERANCE_REL
from gap_diagnosis.comparison.metrics import (
    FP,
    FP_DISPLACED,
    SUM_ABS,
    TP,
    GapMetrics,
    Pair,
    evaluate,
    metrics_of_sums,
    run_stats,
    score_of_sums,
)
from gap_diagnosis.comparison.repeatability import tone_repeatability_hz
from gap_diagnosis.errors import GapError
from gap_diagnosis.fitting.grid import CandidateGrid, Progress, insample_share, predictions, refine_grid, solve_grid
from gap_diagnosis.fitting.holdout import Split, bootstrap_weights, cell_groups, make_splits
from gap_diagnosis.inputs import Campaign
from gap_diagnosis.localisation import Localisation, localise
from gap_diagnosis.prediction import (
    J2521_BAND_HZ,
    CachedSolver,
    EffectInfo,
    InBand,
    Prediction,
    SolveFn,
    checked_band,
)
from gap_diagnosis.selection import (
    CandidateResult,
    Decision,
    SelectionConfig,
    decide,
    score_candidate,
    shares,
)

MIN_RUNS = 6
MIN_CELLS = 3
SEPARATING_PRESSURES_BAR = (1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0)
SEPARATING_SPEEDS_RPM = (20.0, 45.0, 80.0, 150.0)
SEPARATING_TEMPERATURES_C = (25.0, 60.0, 100.0, 150.0)


@dataclass(frozen=True)
class DiagnosisConfig:
    """Settings of one diagnosis (defaults documented in docs/gap.md)."""

    tolerance_rel: float = DEFAULT_TOLERANCE_REL
    grid_size: int = 5  # coarse values per candidate over its range
    refine: int = 4  # values added around the best coarse one
    refine_top: int = 2  # refined: the best in sample, and any above min_share
    folds: int = 5
    bootstrap: int = 300
    forward_selection: bool = True
    forward_candidates: int = 2  # second effects tried: the best-ranked others
    seed: int = 0
    candidates: tuple[str, ...] | None = None  # None = every effect with candidate=True
    min_disc_participation: float = 0.0  # > 0: only modes moving the disc this much radiate (predicted)
    band_hz: tuple[float, float] | None = None  # detector band [Hz]; None: the data's, else SAE J2521
    selection: SelectionConfig = field(default_factory=SelectionConfig)

    def __post_init__(self) -> None:
        if not 0 < self.tolerance_rel < 0.5:
            msg = f'tolerance_rel = {self.tolerance_rel} must lie in (0, 0.5)'
            raise GapError(msg)
        if self.grid_size < 3:
            msg = f'grid_size = {self.grid_size} must be at least 3'
            raise GapError(msg)
        if self.folds < 2:
            msg = f'folds = {self.folds} must be at least 2'
            raise GapError(msg)
        if self.bootstrap < 20:
            msg = f'bootstrap = {self.bootstrap} must be at least 20 resamples'
            raise GapError(msg)
        if self.band_hz is not None:
            checked_band(self.band_hz)


@dataclass
class Interval:
    """A value with its bootstrap interval."""

    value: float
    low: float
    high: float

    def to_dict(self) -> dict[str, float | None]:
        """Plain dict (NaN as None)."""
        return {
            k: (v if math.isfinite(v) else None)
            for k, v in (('value', self.value), ('low', self.low), ('high', self.high))
        }


@dataclass
class Comparison:
    """Every step-1 metric before and after the correction, on the held-out (out-of-fold) runs."""

    before: GapMetrics
    after: GapMetrics
    intervals: dict[str, tuple[Interval, Interval]]  # metric -> (before, after)
    shrink: dict[str, Interval]  # 'frequency_error', 'one_minus_f1', 'score'
    kept_pairs: tuple[int, float, float] = (0, math.nan, math.nan)  # tones matched before and after:
    # how many, mean |error| before, after [Hz]
    deleted_shifted: tuple[str, int, int] = ('', 0, 0)  # the mode family most deleted while heard shifted:
    # label, its hits farther than shifted_above_hz from
    # their tones before that are misses after, its hits
    shifted_above_hz: float = math.nan

    def to_dict(self) -> dict[str, object]:
        """Plain dict for gap.json."""
        return {
            'before': self.before.to_dict(),
            'after': self.after.to_dict(),
            'intervals': {k: {'before': b.to_dict(), 'after': a.to_dict()} for k, (b, a) in self.intervals.items()},
            'shrink': {k: v.to_dict() for k, v in self.shrink.items()},
            'kept_pairs': {
                'n': self.kept_pairs[0],
                'mean_abs_error_before_hz': self.kept_pairs[1],
                'mean_abs_error_after_hz': self.kept_pairs[2],
            },  # NaN: null, by report.to_json
            'deleted_shifted': {
                'label': self.deleted_shifted[0],
                'n': self.deleted_shifted[1],
                'family_hits': self.deleted_shifted[2],
                'shifted_above_hz': self.shifted_above_hz,
            },
        }

    @property
    def kept_pairs_shrink(self) -> float:
        """Shrink of the mean |error| over the tones matched both before and after (NaN without any)."""
        n, before, after = self.kept_pairs
        return 1.0 - after / before if n and before > 0 else math.nan


@dataclass
class Diagnosis:
    """Everything `gap diagnose` reports (serialised as gap.json by `report.to_json`)."""

    config: DiagnosisConfig
    n_runs: int
    n_squeal_runs: int
    baseline: GapMetrics
    localisation: Localisation
    ranked: list[CandidateResult]
    decision: Decision
    model: CandidateResult | None  # the corrected model (None when none identified)
    second_effect_tried: list[CandidateResult]
    comparison: Comparison | None  # before/after on held-out runs (best candidate if none)
    corrected_localisation: Localisation | None
    separating_points: list[dict[str, object]]
    splits: list[Split]
    baseline_predictions: list[Prediction]
    corrected_predictions: list[Prediction] | None
    campaign: Campaign
    elapsed_s: float
    n_solves: int
    excluded_runs: list[dict[str, object]] = field(default_factory=list)  # runs the model cannot be asked at
    band_hz: tuple[float, float] = J2521_BAND_HZ  # the detector band the predictions were seen through
    band_source: str = 'SAE J2521 default'  # where the band came from: config, measured data, default
    out_of_band: list[dict[str, object]] = field(default_factory=list)  # baseline unstable modes outside it
    tone_repeatability_hz: float = math.nan  # the bench's tone drift between repeats (NaN: no repeats)


TABLE_ONLY_REASON = (
    'baseline from CEA tables, no engine: the gap metrics and where the gap lies only; candidate fitting, '
    'selection and the held-out comparison need the engine and are skipped'
)


def diagnose(
    campaign: Campaign,
    solve: SolveFn,
    effects: Mapping[str, EffectInfo],
    config: DiagnosisConfig | None = None,
    progress: Progress | None = None,
    solver: CachedSolver | None = None,
) -> Diagnosis:
    """Diagnose the gap between a model (baseline = no effects) and a measured campaign."""
    t0 = time.perf_counter()
    config = config or DiagnosisConfig()
    band, band_source = detector_band(campaign, config)
    solver = InBand(solver or CachedSolver(solve, min_disc_participation=config.min_disc_participation), band)
    names = _candidates(effects, config.candidates) if effects else []
    tol = config.tolerance_rel
    campaign, excluded = _askable(campaign, solver)
    n_runs = len(campaign.runs)
    bench_facts = {'band_hz': band, 'band_source': band_source, 'out_of_band': out_of_band_modes(campaign, solver)}

    base_preds = predictions(campaign, solver, {})
    base_metrics, base_pairs, base_unmatched = evaluate(campaign, base_preds, tol)
    base_stats = run_stats(campaign, base_preds, tol)
    bench_facts['tone_repeatability_hz'] = repeatability = tone_repeatability_hz(campaign, tol)
    shifted_hz = config.selection.shifted_repeatabilities * repeatability
    loc = localise(campaign, base_stats, base_pairs, base_unmatched, tol)
    n_cells = int(np.unique(cell_groups(campaign)).size)
    if n_runs < MIN_RUNS or n_cells < MIN_CELLS or not names:
        reason = (
            f'{n_runs} runs in {n_cells} operating cells: too few to hold runs out (need at least '
            f'{MIN_RUNS} runs in {MIN_CELLS} cells); the gap and where it lies only'
            if names
            else TABLE_ONLY_REASON
        )
        return Diagnosis(
            config=config,
            n_runs=n_runs,
            n_squeal_runs=int(campaign.squeal().sum()),
            baseline=base_metrics,
            localisation=loc,
            ranked=[],
            decision=Decision((), (), '', 0.0, 1.0, reason),
            model=None,
            second_effect_tried=[],
            comparison=None,
            corrected_localisation=None,
            separating_points=[],
            splits=[],
            baseline_predictions=base_preds,
            corrected_predictions=None,
            campaign=campaign,
            elapsed_s=time.perf_counter() - t0,
            n_solves=solver.calls,
            excluded_runs=excluded,
            **bench_facts,
        )

    splits = make_splits(campaign, config.folds, config.seed)
    groups = cell_groups(campaign)
    rng = np.random.default_rng(config.seed + 1)
    weights = bootstrap_weights(groups, config.bootstrap, rng)

    grids: dict[str, CandidateGrid] = {}
    for k, name in enumerate(names):
        if progress is not None:
            progress(f'candidate {name} ({k + 1}/{len(names)})', 0, config.grid_size)
        grids[name] = solve_grid(campaign, solver, name, effects[name].grid(config.grid_size), tol, progress=progress)
    # refine the promising ones: the best few in sample, and any that could reach the threshold
    optimistic = {n: insample_share(g, base_stats) for n, g in grids.items()}
    order = sorted(names, key=lambda n: -optimistic[n])
    for n in order:
        if order.index(n) < config.refine_top or optimistic[n] >= config.selection.min_share:
            grids[n] = refine_grid(campaign, solver, grids[n], config.refine, tol, progress)
    ranked = sorted(
        (score_candidate(n, grids[n], effects, base_stats, splits, weights, config.selection) for n in names),
        key=lambda c: -c.penalised_share,
    )
    decision = decide(ranked, config.selection)

    model: CandidateResult | None = ranked[0] if decision.identified else None
    tried: list[CandidateResult] = []
    if model is not None and config.forward_selection and len(names) > 1:
        others = [c.name for c in ranked if c.name != model.name][: config.forward_candidates]
        model, tried, refused = _forward(
            campaign, solver, effects, others, model, base_stats, splits, weights, config, progress
        )
        if refused:
            decision = dataclasses.replace(
                decision, reason=decision.reason + '; second effect refused: ' + '; '.join(refused)
            )
        if len(model.effects) > 1:
            decision = Decision(
                model.effects,
                decision.indistinguishable,
                decision.best,
                model.penalised_share,
                max(0.0, 1.0 - max(model.penalised_share, 0.0)),
                decision.reason + f'; adding {model.effects[-1]} explains more on held-out runs',
            )

    shown = model or ranked[0]
    oof_preds = [
        solver(r.point, shown.grid.effects_at(int(j))) for r, j in zip(campaign.runs, shown.oof_index, strict=True)
    ]
    comparison = compare(
        campaign,
        base_preds,
        oof_preds,
        base_stats,
        shown.oof_stats,
        weights,
        tol,
        config.selection.confidence,
        shifted_hz,
    )
    refusal = None if model is None else final_guards(model, comparison, base_stats, weights, config.selection)
    if refusal is not None:
        decision = Decision(
            (), (), decision.best, decision.explained_share, 1.0, f'best candidate {refusal}: none of the candidates'
        )
        model = None
    corrected_loc = corrected_preds = None
    if model is not None:
        corrected_preds = predictions(campaign, solver, model.grid.effects_at(model.full_index))
        _, cp, cu = evaluate(campaign, corrected_preds, tol)
        corrected_loc = localise(campaign, run_stats(campaign, corrected_preds, tol), cp, cu, tol)
    separating: list[dict[str, object]] = []
    if len(decision.indistinguishable) > 1:
        by_name = {c.name: c for c in ranked}
        separating = separating_points(solver, [by_name[n] for n in decision.indistinguishable], tol)

    return Diagnosis(
        config=config,
        n_runs=n_runs,
        n_squeal_runs=int(campaign.squeal().sum()),
        baseline=base_metrics,
        localisation=loc,
        ranked=ranked,
        decision=decision,
        model=model,
        second_effect_tried=tried,
        comparison=comparison,
        corrected_localisation=corrected_loc,
        separating_points=separating,
        splits=splits,
        baseline_predictions=base_preds,
        corrected_predictions=corrected_preds,
        campaign=campaign,
        elapsed_s=time.perf_counter() - t0,
        n_solves=solver.calls,
        excluded_runs=excluded,
        **bench_facts,
    )


def detector_band(campaign: Campaign, config: DiagnosisConfig) -> tuple[tuple[float, float], str]:
    """The band inside which a predicted unstable mode counts as predicted squeal, and where it came from.

    The configured band first; else the band the measured data record (the detector's settings in
    `brake-bench analyze`'s summary.json); else SAE J2521's 1.25-16 kHz, the squeal detector's default.
    """
    if config.band_hz is not None:
        return (float(config.band_hz[0]), float(config.band_hz[1])), 'config'
    if campaign.band_hz is not None:
        return (float(campaign.band_hz[0]), float(campaign.band_hz[1])), 'measured data'
    return J2521_BAND_HZ, 'SAE J2521 default'


def out_of_band_modes(campaign: Campaign, solver: InBand) -> list[dict[str, object]]:
    """The baseline's unstable modes outside the detector band, per mode: never heard, so not false alarms.

    Modes are grouped by label and by frequency (a new group where the sorted frequencies jump by > 10 %).
    """
    found: dict[str, list[float]] = {}
    for r in campaign.runs:
        out = solver.outside(r.point, {})
        for f, label in zip(out.frequency_hz, out.labels, strict=True):
            found.setdefault(label, []).append(float(f))
    low = solver.band_hz[0]
    modes = []
    for label, fs in found.items():
        fs.sort()
        groups = [[fs[0]]]
        for f in fs[1:]:
            if f > 1.1 * groups[-1][-1]:
                groups.append([])
            groups[-1].append(f)
        for g in groups:
            centre = float(np.median(g))
            modes.append(
                {'label': label, 'frequency_hz': centre, 'n_runs': len(g), 'side': 'below' if centre < low else 'above'}
            )
    modes.sort(key=lambda m: -int(m['n_runs']))  # type: ignore[call-overload]
    return modes


def _askable(campaign: Campaign, solver: InBand) -> tuple[Campaign, list[dict[str, object]]]:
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


def _candidates(effects: Mapping[str, EffectInfo], chosen: Sequence[str] | None) -> list[str]:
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


def _forward(
    campaign: Campaign,
    solver: InBand,
    effects: Mapping[str, EffectInfo],
    names: Sequence[str],
    first: CandidateResult,
    base_stats: np.ndarray,
    splits: Sequence[Split],
    weights: np.ndarray,
    config: DiagnosisConfig,
    progress: Progress | None,
) -> tuple[CandidateResult, list[CandidateResult], list[str]]:
    """Try each other candidate on top of the first (held at its full-data value); keep one only if it adds.

    The increment is measured against the first effect at the same full-data value, so the first
    effect's own fit enters both sides alike and the comparison stays held out for the second.
    """
    sel = config.selection
    fixed = first.grid.effects_at(first.full_index)
    ref_stats = first.grid.stats[first.full_index]
    ref_samples = shares(weights @ base_stats, weights @ ref_stats)
    ref_share = float(shares(base_stats.sum(axis=0), ref_stats.sum(axis=0)))
    a = (1.0 - sel.confidence) / 2.0
    ref_preds = predictions(campaign, solver, fixed)  # the first effect alone (all solved in its grid)
    tried = []
    refused: list[str] = []
    best, best_gain = first, sel.min_increment
    for name in names:
        if name in fixed:
            continue
        grid = solve_grid(
            campaign,
            solver,
            name,
            effects[name].grid(config.grid_size),
            config.tolerance_rel,
            fixed=fixed,
            progress=progress,
        )
        if insample_share(grid, base_stats) - ref_share >= sel.min_increment:
            grid = refine_grid(campaign, solver, grid, config.refine, config.tolerance_rel, progress)
        cand = score_candidate(f'{first.name} + {name}', grid, effects, base_stats, splits, weights, sel)
        tried.append(cand)
        gain_samples = cand.share_samples - ref_samples
        gain = cand.share - ref_share - sel.penalty_per_parameter
        if gain >= best_gain and float(np.quantile(gain_samples, a)) > 0:
            losses = extrapolation_losses(first, cand, sel.max_extrapolation_loss)
            if losses:
                refused.append(
                    f'{name} would add {gain:.0%} but loses '
                    + ', '.join(f'{v:.0%} on "{k}"' for k, v in losses.items())
                    + ' (extrapolation)'
                )
                continue
            # against the first effect alone, the pair must make the model agree more with what is heard
            pair_preds = [
                solver(r.point, cand.grid.effects_at(int(j)))
                for r, j in zip(campaign.runs, cand.oof_index, strict=True)
            ]
            versus_first = compare(
                campaign,
                ref_preds,
                pair_preds,
                ref_stats,
                cand.oof_stats,
                weights,
                config.tolerance_rel,
                sel.confidence,
            )
            disagreement = agreement_refusal(versus_first, sel)
            if disagreement is not None:
                refused.append(f'{name} would add {gain:.0%} but {disagreement} (against {first.name} alone)')
                continue
            best, best_gain = cand, gain
    return best, tried, refused


def final_guards(
    model: CandidateResult, comparison: Comparison, base_stats: np.ndarray, weights: np.ndarray, sel: SelectionConfig
) -> str | None:
    """Why an identified model is refused (the first guard it fails, in words), or None: it stands.

    Each guard refuses a fit that earns its share without being a cause of the gap; docs/gap.md, "Final
    guards", gives the cases that made each necessary.
    """
    f1_shrink = comparison.shrink['one_minus_f1'].value
    if math.isfinite(f1_shrink) and f1_shrink < -sel.max_f1_loss:
        # a correction that makes the reported 1 - F1 grow on held-out runs is a degenerate fit (e.g. an
        # effect silencing the whole brake scores on the silent runs), not an explanation
        return f'{model.name} would raise the held-out 1 - F1 by {-f1_shrink:.0%} (> {sel.max_f1_loss:.0%})'
    disagreement = agreement_refusal(comparison, sel)
    if disagreement is not None:
        return f'{model.name} {disagreement}'
    deleted = deleted_heard_share(base_stats, model.oof_stats)
    if deleted > sel.max_deleted_heard:
        # the share is earned by deleting a mode the bench hears shifted (in the runs where detection missed
        # it), not by moving it onto its tone: that is not the mode's cause either
        return (
            f'{model.name} removes false alarms mostly by deleting modes the bench hears shifted ({deleted:.0%} '
            f'of the removed false alarms were displaced tones, > {sel.max_deleted_heard:.0%})'
        )
    shifted = deleted_shifted_refusal(comparison, sel)
    if shifted is not None:
        return f'{model.name} {shifted}'
    gained = gained_hit_error(base_stats, model.oof_stats, weights, sel.confidence)
    if gained is not None and gained[3] > sel.max_gained_error_ratio:
        # the cause of a gap moves modes onto the tones the bench hears, as close as the baseline's own hits
        # (the bench's drift and scatter); hits gained far looser are modes made unstable near a tone
        n_gained, ratio, err, low = gained
        return (
            f'{model.name} gains {n_gained:.0f} held-out hits matched {err:.1f} Hz off on average, {ratio:.1f} '
            f"times the baseline hits' error (interval from {low:.1f}, > {sel.max_gained_error_ratio:g}): modes "
            f'made unstable near the tones, not moved onto them'
        )
    return None


def agreement_refusal(comparison: Comparison, sel: SelectionConfig) -> str | None:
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
        return (
            f'shrinks neither the held-out 1 - F1 ({f1_shrink:.0%}) nor the error of the tones matched before '
            f'and after ({kept_shrink:.0%}) by {sel.min_agreement_gain:.0%} (F1 before '
            f'{comparison.before.f1:.2f}): it does not make the model agree more with what the bench hears'
        )
    return None


def deleted_shifted_refusal(comparison: Comparison, sel: SelectionConfig) -> str | None:
    """Why a correction deletes the hits the bench hears shifted instead of moving them, or None.

    The hit-side counterpart of `deleted_heard_share`, per mode family (the model's mode label): a baseline
    hit farther from its tone than `shifted_repeatabilities` of the bench's tone repeatability is the mode
    heard shifted. A cause of the shift moves the family onto its tones; a correction that turns most of the
    family's hits into misses (more than `max_deleted_heard`, at least 3) has made a heard mode stable.
    """
    label, n, hits = comparison.deleted_shifted
    if n >= 3 and n > sel.max_deleted_heard * hits:
        return (
            f'turns {n} of the {hits} held-out hits of the {label} modes into misses, hits the bench hears '
            f'shifted (more than {comparison.shifted_above_hz:.0f} Hz, {sel.shifted_repeatabilities:g} tone '
            f'repeatabilities, from their tones; > {sel.max_deleted_heard:.0%}): it deletes the mode instead '
            f'of moving it onto its tones'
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
) -> tuple[float, float, float, float] | None:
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
        low = float(np.quantile(np.nan_to_num(samples, nan=0.0), (1.0 - confidence) / 2.0))
    return float(n), float(r), float(err), low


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


def compare(
    campaign: Campaign,
    base_preds: Sequence[Prediction],
    model_preds: Sequence[Prediction],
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
    kept_pairs = (
        len(kept),
        float(np.mean([b_err[k] for k in kept])) if kept else math.nan,
        float(np.mean([m_err[k] for k in kept])) if kept else math.nan,
    )
    deleted_shifted = _most_deleted_family(base_pairs, set(m_err), shifted_hz)
    bs, ms = weights @ base_stats, weights @ model_stats
    a = (1.0 - confidence) / 2.0

    def f1(s: np.ndarray) -> np.ndarray:
        d = 2 * s[..., TP] + s[..., 1] + s[..., 2]
        return np.where(d > 0, 2 * s[..., TP] / np.where(d > 0, d, 1), 1.0)

    def mae(s: np.ndarray) -> np.ndarray:
        return np.where(s[..., TP] > 0, s[..., SUM_ABS] / np.where(s[..., TP] > 0, s[..., TP], 1), np.nan)

    def iv(value: float, samples: np.ndarray) -> Interval:
        samples = samples[np.isfinite(samples)]
        if samples.size == 0:
            return Interval(value, math.nan, math.nan)
        return Interval(value, float(np.quantile(samples, a)), float(np.quantile(samples, 1 - a)))

    intervals = {
        'f1': (iv(before.f1, f1(bs)), iv(after.f1, f1(ms))),
        'mean_abs_error_hz': (iv(before.mean_abs_error_hz, mae(bs)), iv(after.mean_abs_error_hz, mae(ms))),
        'score': (iv(before.score, score_of_sums(bs)), iv(after.score, score_of_sums(ms))),
    }

    def shrink(b: np.ndarray, m: np.ndarray) -> np.ndarray:
        return np.where(b > 0, 1.0 - m / np.where(b > 0, b, 1.0), np.nan)

    full_b, full_m = base_stats.sum(axis=0), model_stats.sum(axis=0)
    shrinks = {
        'frequency_error': iv(float(shrink(mae(full_b), mae(full_m))), shrink(mae(bs), mae(ms))),
        'one_minus_f1': iv(float(shrink(1 - f1(full_b), 1 - f1(full_m))), shrink(1 - f1(bs), 1 - f1(ms))),
        'score': iv(
            float(shrink(score_of_sums(full_b), score_of_sums(full_m))), shrink(score_of_sums(bs), score_of_sums(ms))
        ),
    }
    return Comparison(before, after, intervals, shrinks, kept_pairs, deleted_shifted, shifted_hz)


def _most_deleted_family(
    base_pairs: Sequence[Pair], kept: set[tuple[int, float]], shifted_hz: float
) -> tuple[str, int, int]:
    """(label, deleted shifted hits, hits) of the mode family whose hits a correction deletes most, heard shifted.

    Shifted: farther than `shifted_hz` from their tones (NaN: none counted). Families with at least 3 such hits
    come first (fewer are too few to judge, and must not hide one that can be). ('', 0, 0) when none is deleted.
    """
    hits: dict[str, int] = {}
    deleted: dict[str, int] = {}
    for p in base_pairs:
        hits[p.label] = hits.get(p.label, 0) + 1
        if (p.run, p.measured_hz) not in kept and abs(p.measured_hz - p.predicted_hz) > shifted_hz:
            deleted[p.label] = deleted.get(p.label, 0) + 1
    if not deleted:
        return ('', 0, 0)
    label = max(deleted, key=lambda k: (deleted[k] >= 3, deleted[k] / hits[k], deleted[k]))
    return (label, deleted[label], hits[label])


def separating_points(
    solver: InBand, group: Sequence[CandidateResult], tolerance_rel: float, top: int = 3
) -> list[dict[str, object]]:
    """Operating points where the fitted models of an indistinguishable group disagree most.

    Disagreement between two models at a point: modes one calls unstable that the other does not
    match within the tolerance, plus their matched pairs' normalised frequency difference.
    """
    from gap_diagnosis.comparison.matching import match
    from gap_diagnosis.prediction import OperatingPoint

    models = [(c.name, c.grid.effects_at(c.full_index)) for c in group]
    found = []
    for p in SEPARATING_PRESSURES_BAR:
        for s in SEPARATING_SPEEDS_RPM:
            for t in SEPARATING_TEMPERATURES_C:
                point = OperatingPoint(pressure_bar=p, speed_rpm=s, disc_temperature_c=t)
                preds = [(n, solver(point, eff)) for n, eff in models]
                worst, what = 0.0, ''
                for i in range(len(preds)):
                    for j in range(i + 1, len(preds)):
                        (na, a), (nb, b) = preds[i], preds[j]
                        pi, mi = match(a.frequency_hz, b.frequency_hz, tolerance_rel)
                        d = (a.n - pi.size) + (b.n - pi.size)
                        if pi.size:
                            d += float(
                                np.sum(
                                    np.abs(b.frequency_hz[mi] - a.frequency_hz[pi])
                                    / (tolerance_rel * a.frequency_hz[pi])
                                )
                            )
                        if d > worst:
                            worst = d
                            what = f'{na}: {_modes_text(a)}; {nb}: {_modes_text(b)}'
                if worst > 0:
                    found.append(
                        {
                            'pressure_bar': p,
                            'speed_rpm': s,
                            'disc_temperature_c': t,
                            'disagreement': round(worst, 3),
                            'predictions': what,
                        }
                    )
    found.sort(key=lambda d: -float(d['disagreement']))  # type: ignore[arg-type]
    return found[:top]


def _modes_text(p: Prediction) -> str:
    if p.n == 0:
        return 'stable'
    return ', '.join(f'{f:.0f} Hz' for f in p.frequency_hz)


__all__ = ['Comparison', 'Diagnosis', 'DiagnosisConfig', 'Interval', 'diagnose', 'metrics_of_sums']
