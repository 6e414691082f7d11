"""The whole diagnosis: baseline gap, where it lies, which candidate effect explains it, how far it shrinks.

`diagnose(campaign, solve, effects)` takes the model as a `SolveFn` (the CEA engine through
`prediction.engine_solver()`, or any model of the same shape) and the effect registry; it never sees
which effect, if any, made the measured data. It is a pipeline calling each stage once: the detector
band (`band`), the input guards (`guards`), the baseline's gap (`comparison.metrics`) and where it lies
(`localisation`), the candidates fitted and ranked on held-out runs (`fitting`, `selection`), a second
effect (`forward_selection`), the model against the baseline (`comparison.before_after`), the final
guards (`guards`), and where indistinguishable candidates disagree (`separation`).
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from gap_diagnosis.band import detector_band, out_of_band_modes
from gap_diagnosis.chain import NONE, OBSERVATION, PHYSICS, answer_class, chain_effects, unheard_families
from gap_diagnosis.comparison.before_after import Comparison, Interval, compare
from gap_diagnosis.comparison.matching import DEFAULT_TOLERANCE_REL
from gap_diagnosis.comparison.metrics import GapMetrics, ModelGap, model_gap
from gap_diagnosis.comparison.repeatability import tone_repeatability_hz
from gap_diagnosis.errors import GapError
from gap_diagnosis.fitting.grid import Progress, predictions
from gap_diagnosis.fitting.holdout import Split, bootstrap_weights, cell_groups, make_splits
from gap_diagnosis.forward_selection import ForwardSelection, forward_select
from gap_diagnosis.guards import (
    NO_ENGINE,
    Refusal,
    askable_runs,
    candidate_names,
    complete_runs,
    final_guards,
    share_low_refusal,
    too_few_to_hold_out,
)
from gap_diagnosis.inputs import MeasuredCampaign
from gap_diagnosis.localisation import Localisation, localise
from gap_diagnosis.prediction import (
    J2521_BAND_HZ,
    CachedSolver,
    EffectInfo,
    InBand,
    SolveFn,
    UnstableModes,
    checked_band,
)
from gap_diagnosis.selection import CandidateResult, Decision, SelectionConfig, decide, rank_candidates
from gap_diagnosis.separation import separating_points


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
    bench_chain: bool = True  # observation and measurement accounts ranked beside the physics candidates (when
    # candidates is None; chosen candidates may name them)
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
    baseline_predictions: list[UnstableModes]
    corrected_predictions: list[UnstableModes] | None
    campaign: MeasuredCampaign
    elapsed_s: float
    n_solves: int
    excluded_runs: list[dict[str, object]] = field(default_factory=list)  # runs the model cannot be asked at
    aborted_runs: list[dict[str, object]] = field(default_factory=list)  # STOPPED / FAULT / CUT_SHORT, left out
    band_hz: tuple[float, float] = J2521_BAND_HZ  # the detector band the predictions were seen through
    band_source: str = 'SAE J2521 default'  # where the band came from: config, measured data, default
    out_of_band: list[dict[str, object]] = field(default_factory=list)  # baseline unstable modes outside it
    tone_repeatability_hz: float = math.nan  # the bench's tone drift between repeats (NaN: no repeats)
    second_effect_refused: list[Refusal] = field(default_factory=list)  # why promising second effects were not kept
    answer: dict[str, object] = field(default_factory=dict)  # the answer's class, share, parameters, shrink


TABLE_ONLY_REASON = (
    'baseline from CEA tables, no engine: the gap metrics and where the gap lies only; candidate fitting, '
    'selection and the held-out comparison need the engine and are skipped'
)


def diagnose(
    campaign: MeasuredCampaign,
    solve: SolveFn,
    effects: Mapping[str, EffectInfo],
    config: DiagnosisConfig | None = None,
    progress: Progress | None = None,
    solver: CachedSolver | None = None,
) -> Diagnosis:
    """Diagnose the gap between a model (baseline = no effects) and a measured campaign."""
    t0 = time.perf_counter()
    config = config or DiagnosisConfig()
    sel, tol = config.selection, config.tolerance_rel
    band, band_source = detector_band(campaign, config.band_hz)
    in_band = InBand(
        solver or CachedSolver(solve, min_disc_participation=config.min_disc_participation), band, config.tolerance_rel
    )
    has_engine = bool(effects)  # no effects: a baseline from CEA tables, the gap only
    effects = {**effects, **chain_effects()} if config.bench_chain and has_engine else dict(effects)
    # chosen candidates: only those (chain names allowed)
    names = candidate_names(effects, config.candidates) if has_engine else []
    campaign, aborted = complete_runs(campaign)
    campaign, excluded = askable_runs(campaign, in_band)
    out_of_band = out_of_band_modes(campaign, in_band)

    base = model_gap(campaign, predictions(campaign, in_band, {}), tol)
    repeatability = tone_repeatability_hz(campaign, tol)
    loc = localise(campaign, base.stats, base.pairs, base.unmatched, tol)

    def result(
        decision: Decision,
        ranked: list[CandidateResult] | None = None,
        model: CandidateResult | None = None,
        forward: ForwardSelection | None = None,
        comparison: Comparison | None = None,
        corrected: ModelGap | None = None,
        separating: list[dict[str, object]] | None = None,
        splits: list[Split] | None = None,
    ) -> Diagnosis:
        return _with_answer(
            Diagnosis(
                config=config,
                n_runs=len(campaign.runs),
                n_squeal_runs=int(campaign.squeal().sum()),
                baseline=base.metrics,
                localisation=loc,
                ranked=ranked or [],
                decision=decision,
                model=model,
                second_effect_tried=[] if forward is None else forward.tried,
                second_effect_refused=[] if forward is None else forward.refused,
                comparison=comparison,
                corrected_localisation=None
                if corrected is None
                else localise(campaign, corrected.stats, corrected.pairs, corrected.unmatched, tol),
                separating_points=separating or [],
                splits=splits or [],
                baseline_predictions=base.predictions,
                corrected_predictions=None if corrected is None else corrected.predictions,
                campaign=campaign,
                elapsed_s=time.perf_counter() - t0,
                n_solves=in_band.calls,
                excluded_runs=excluded,
                aborted_runs=aborted,
                band_hz=band,
                band_source=band_source,
                out_of_band=out_of_band,
                tone_repeatability_hz=repeatability,
            ),
            effects,
        )

    if not names:
        return result(Decision.refused(Refusal(NO_ENGINE, TABLE_ONLY_REASON)))
    too_few = too_few_to_hold_out(campaign)
    if too_few is not None:
        return result(Decision.refused(too_few))

    splits = make_splits(campaign, config.folds, config.seed)
    weights = bootstrap_weights(cell_groups(campaign), config.bootstrap, np.random.default_rng(config.seed + 1))
    ranked = rank_candidates(
        campaign,
        in_band,
        effects,
        names,
        base.stats,
        splits,
        weights,
        sel,
        grid_size=config.grid_size,
        refine=config.refine,
        refine_top=config.refine_top,
        tolerance_rel=tol,
        progress=progress,
    )
    decision = decide(ranked, sel)
    observed = _observation_first(decision, ranked, effects)
    model: CandidateResult | None = None
    forward = None
    if observed is not None:
        # what the bench hears is the baseline the other accounts must improve on: each physics and measurement
        # candidate is fitted on top of the observation account, held out as a second effect is
        others = [c.name for c in ranked if effects[c.name].kind != OBSERVATION]
        forward = forward_select(
            campaign, in_band, effects, others, observed, base.stats, splits, weights, sel,
            grid_size=config.grid_size, refine=config.refine, tolerance_rel=tol, progress=progress, on_top=True,
        )  # fmt: skip
        decision = _on_top_of_observation(decision, observed, forward, effects)
        model = forward.model
    else:
        decision = _chain_before_physics(decision, ranked, effects)
        model = ranked[0] if decision.identified else None
    if observed is None and model is not None and config.forward_selection and len(names) > 1:
        others = [c.name for c in ranked if c.name != model.name][: config.forward_candidates]
        forward = forward_select(
            campaign, in_band, effects, others, model, base.stats, splits, weights, sel,
            grid_size=config.grid_size, refine=config.refine, tolerance_rel=tol, progress=progress,
        )  # fmt: skip
        decision = _with_second_effect(decision, forward.model, forward.refused)
        model = forward.model

    shifted_hz = sel.shifted_repeatabilities * repeatability

    def compared(shown: CandidateResult) -> Comparison:
        shown_preds = [
            in_band(r.point, shown.grid.effects_at(int(j))) for r, j in zip(campaign.runs, shown.oof_index, strict=True)
        ]
        return compare(
            campaign, base.predictions, shown_preds, base.stats, shown.oof_stats, weights, tol, sel.confidence,
            shifted_hz,
        )  # fmt: skip

    shown = model or ranked[0]
    comparison = compared(shown)
    refusal = None if model is None else final_guards(model, comparison, base.stats, weights, sel)
    if refusal is None and model is not None and observed is None and len(model.effects) > 1:
        # a second effect is added to an identified first one: the first must hold its share on its own too
        refusal = share_low_refusal(next(c for c in ranked if c.effects == model.effects[:1]), sel)
    if refusal is not None and observed is not None and model is not observed:
        # the effect on top of what the bench hears is refused: the observation account alone is judged
        dropped = decision.identified[0]
        decision = _on_top_of_observation(decision, observed, ForwardSelection(observed), effects)
        decision = dataclasses.replace(decision, reason=f'{decision.reason}; {dropped} refused: {refusal.message}')
        model = observed
        comparison = compared(model)
        refusal = final_guards(model, comparison, base.stats, weights, sel)
    if refusal is not None:
        decision = dataclasses.replace(
            decision,
            identified=(),
            indistinguishable=(),
            unexplained_share=1.0,
            reason=f'best candidate {refusal.message}: none of the candidates',
            refusal=refusal,
        )
        model = None

    corrected = None
    if model is not None:
        corrected = model_gap(campaign, predictions(campaign, in_band, model.grid.effects_at(model.full_index)), tol)
    separating: list[dict[str, object]] = []
    if len(decision.indistinguishable) > 1:
        by_name = {c.name: c for c in ranked}
        separating = separating_points(in_band, [by_name[n] for n in decision.indistinguishable], tol)
    return result(decision, ranked, model, forward, comparison, corrected, separating, splits)


def _observation_first(
    decision: Decision, ranked: list[CandidateResult], effects: Mapping[str, EffectInfo]
) -> CandidateResult | None:
    """The observation account the other candidates are fitted on top of, or None.

    When the best account of the gap is what the bench hears (an observation account is identified, or the
    best candidate cannot be told from one), a physics or measurement effect is identified only by what it
    explains beyond it on held-out runs: fitted as rivals, the observation account absorbs every weak true
    effect whose modes it can also delete.
    """
    if not decision.identified:
        return None
    named = {decision.best, *decision.indistinguishable}
    for c in ranked:
        if c.name in named and effects[c.name].kind == OBSERVATION:
            return c
    return None


def _on_top_of_observation(
    decision: Decision, observed: CandidateResult, forward: ForwardSelection, effects: Mapping[str, EffectInfo]
) -> Decision:
    """The decision with the observation account as the baseline: the effect it adds, else the account itself.

    The named effect comes first in `identified` (it is the answer, its class the answer's), the observation
    account after it (reported beside it in `answer.by_class`).
    """
    refused = '; '.join(r.message for r in forward.refused)
    base_reason = f'{observed.name} (observation) explains {observed.penalised_share:.0%} of the held-out gap'
    if len(forward.model.effects) > 1:
        added = forward.model.effects[-1]
        gain = (forward.model.share - observed.share) / max(1.0 - observed.share, 1e-9)
        reason = (
            f'{added} ({effects[added].kind}) explains {gain:.0%} of the held-out gap left after what the bench '
            f'hears ({base_reason})'
        )
        identified: tuple[str, ...] = (added, *(e for e in forward.model.effects if e != added))
        tied: tuple[str, ...] = ()
        best, share = added, forward.model.penalised_share
    else:
        reason = f'{base_reason}; no physics or measurement effect explains more on top of it'
        identified, best, share = observed.effects, observed.name, observed.penalised_share
        tied = (observed.name, *(n for n in decision.indistinguishable if n != observed.name))
        tied = tied if len(tied) > 1 else ()
    if refused:
        reason += '; refused on top of it: ' + refused
    return dataclasses.replace(
        decision,
        identified=identified,
        best=best,
        explained_share=share,
        unexplained_share=max(0.0, 1.0 - max(share, 0.0)),
        indistinguishable=tied,
        reason=reason,
    )


def _chain_before_physics(
    decision: Decision, ranked: list[CandidateResult], effects: Mapping[str, EffectInfo]
) -> Decision:
    """A physics effect that cannot be told from an observation or measurement account is not identified.

    A physics candidate must explain the gap better than what the bench hears or records, on held-out runs;
    tied with one, the answer is the bench's account (first in the tied list), the physics effect named beside.
    """
    if not decision.identified or effects[decision.best].kind != PHYSICS:
        return decision
    chain = [n for n in decision.indistinguishable if effects[n].kind != PHYSICS]
    if not chain:
        return decision
    ranked.sort(key=lambda c: (c.name != chain[0], -c.penalised_share))
    best = ranked[0]
    return dataclasses.replace(
        decision,
        identified=best.effects,
        best=best.name,
        explained_share=best.penalised_share,
        indistinguishable=(best.name, *(n for n in decision.indistinguishable if n != best.name)),
        reason=f'{best.name} ({effects[best.name].kind}) explains {best.penalised_share:.0%} of the held-out gap; '
        f'{decision.best} (physics) does not explain it better',
    )


def _with_answer(d: Diagnosis, effects: Mapping[str, EffectInfo]) -> Diagnosis:
    """The answer's class (physics / observation / measurement / none) with its share, parameters and shrink."""
    identified = d.decision.identified
    kind = answer_class(identified, effects)
    answer: dict[str, object] = {'class': kind, 'effects': list(identified)}
    if kind != NONE and d.model is not None:
        answer['share'] = d.model.penalised_share
        answer['share_interval'] = list(d.model.share_interval)
        answer['parameters'] = [p.to_dict() for p in d.model.parameters]
        classes = [effects[e].kind for e in d.model.effects]
        answer['classes'] = classes
        if d.comparison is not None:
            answer['shrink'] = {k: v.to_dict() for k, v in d.comparison.shrink.items()}
            before, after = d.comparison.before.to_dict(), d.comparison.after.to_dict()
            answer['metrics_before_after'] = {k: [before[k], after[k]] for k in before}
        if OBSERVATION in classes and d.corrected_predictions is not None:
            answer['unheard'] = unheard_families(d.baseline_predictions, d.corrected_predictions)
    answer['by_class'] = _by_class(d, effects)
    d.answer = answer
    return d


def _by_class(d: Diagnosis, effects: Mapping[str, EffectInfo]) -> list[dict[str, object]]:
    """Each part of the gap by class: the best account of each class held out, and whether it is the answer.

    The identified model first (its share of the held-out gap), then for every other class its best account
    and why it is not part of the answer; last, the share no account explains.
    """
    sel = d.config.selection
    identified = set(d.decision.identified)
    best: dict[str, CandidateResult] = {}
    for c in d.ranked:
        kind = effects[c.name].kind if c.name in effects else PHYSICS
        best.setdefault(kind, c)
    rows: list[tuple[bool, float, dict[str, object]]] = []
    explained = 0.0
    for kind, c in best.items():
        if c.name in identified:
            status = 'identified'
            explained = max(explained, d.model.penalised_share if d.model is not None else c.penalised_share)
        elif c.penalised_share < sel.min_share:
            status = f'explains {c.penalised_share:.1%} held out (< {sel.min_share:.0%})'
        elif c.share_interval[0] <= 0:
            status = f'its share is not established (interval reaches {c.share_interval[0]:.0%})'
        elif identified:
            status = 'explains no more than the identified model on held-out runs'
        else:
            status = f'refused: {d.decision.reason}'
        rows.append(
            (
                status != 'identified',
                -c.penalised_share,
                {
                    'class': kind,
                    'account': c.name,
                    'penalised_share': c.penalised_share,
                    'share_interval': list(c.share_interval),
                    'parameters': [p.to_dict() for p in c.parameters],
                    'status': status,
                },
            )
        )
    parts = [row for *_, row in sorted(rows, key=lambda r: r[:2])]
    parts.append({'class': NONE, 'account': 'unexplained', 'penalised_share': max(0.0, 1.0 - explained)})
    return parts


def _with_second_effect(decision: Decision, model: CandidateResult, refused: list[Refusal]) -> Decision:
    """The decision after forward selection: the refused second effects named, an added one identified."""
    if refused:
        decision = dataclasses.replace(
            decision, reason=decision.reason + '; second effect refused: ' + '; '.join(r.message for r in refused)
        )
    if len(model.effects) > 1:
        decision = dataclasses.replace(
            decision,
            identified=model.effects,
            explained_share=model.penalised_share,
            unexplained_share=max(0.0, 1.0 - max(model.penalised_share, 0.0)),
            reason=decision.reason + f'; adding {model.effects[-1]} explains more on held-out runs',
        )
    return decision


__all__ = ['Comparison', 'Diagnosis', 'DiagnosisConfig', 'Interval', 'diagnose']
