"""Proven blind: simulate campaigns with a randomly drawn effect, diagnose them without being told, score.

Each trial draws an effect (a candidate, none, or a non-candidate as negative controls) and a strength
within its range, simulates an event-level campaign whose truth is the model plus that effect (with
noise and pad scatter), diagnoses it with the effect withheld, and scores identification, recovered
parameter and shrink. A trial counts as identifiable when the true effect at its true strength,
given to the diagnosis as an oracle, would itself remove at least `identifiable_share` of the
baseline's gap on the trial's runs: below that the effect leaves no footprint the data could show.
"""

from __future__ import annotations

import functools
import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass, field

import numpy as np

from gap_diagnosis.comparison.metrics import run_stats
from gap_diagnosis.diagnosis import Diagnosis, DiagnosisConfig, diagnose
from gap_diagnosis.fitting.grid import predictions
from gap_diagnosis.inputs import MeasuredCampaign
from gap_diagnosis.jsonsafe import json_safe, json_safe_dict
from gap_diagnosis.prediction import CachedSolver, EffectInfo, InBand, SolveFn
from gap_diagnosis.selection import shares
from gap_diagnosis.simulation.campaign import BenchModel, MatrixStep, simulate_campaign
from gap_diagnosis.validation.oracle import beyond_observation, identifiable_beyond

NONE = 'none'
NEGATIVE_EVERY = 4  # every 4th trial a negative control (alternating no effect / non-candidate)


@dataclass(frozen=True)
class TrialSpec:
    """What one trial injects (withheld from the diagnosis)."""

    index: int
    kind: str  # 'candidate', 'none' or 'non_candidate'
    effect: str  # effect name, or 'none'
    value: float  # injected parameter value (nan for none)
    seed: int


@dataclass
class TrialResult:
    """The blind diagnosis of one trial, scored against what was injected."""

    spec: TrialSpec
    identified: tuple[str, ...]
    top1: str  # first identified effect, or 'none'
    correct: bool  # top1 == injected (or none for both negative controls)
    false_attribution: bool  # a negative control given a candidate
    identifiable: bool
    oracle_share: float
    recovered_value: float
    parameter_error: float  # recovered - injected, in the parameter's unit
    parameter_error_rel: float  # |error| / range width
    shrink: dict[str, float]
    baseline_score: float
    n_runs: int
    elapsed_s: float
    beyond_observation: float = math.nan  # what the truth adds on top of the best observation account (`oracle`)

    @property
    def identifiable_beyond_observation(self) -> bool:
        """Identifiable, and not made alike by the observation account (`oracle.MIN_BEYOND_OBSERVATION`)."""
        return identifiable_beyond(self.identifiable, self.beyond_observation)

    def to_dict(self) -> dict[str, object]:
        """Plain dict (NaN as None)."""
        d = asdict(self)
        d['identified'] = list(self.identified)
        return json_safe_dict(d)


def draw_strength(info: EffectInfo, rng: np.random.Generator, min_fraction: float = 0.2) -> float:
    """A strength away from the effect's off value: |value - default| uniform in [min_fraction, 1] of the reach."""
    sides = [s for s in ((info.high - info.default), (info.low - info.default)) if abs(s) > 0]
    reach = sides[int(rng.integers(len(sides)))]
    return float(info.default + reach * rng.uniform(min_fraction, 1.0))


def draw_trials(n: int, effects: Mapping[str, EffectInfo], seed: int) -> list[TrialSpec]:
    """Draw n trials: candidates in turn at random strengths, every NEGATIVE_EVERY-th a negative control."""
    rng = np.random.default_rng(seed)
    cands = [k for k, e in effects.items() if e.candidate]
    others = [k for k, e in effects.items() if not e.candidate]
    out: list[TrialSpec] = []
    c = neg = 0
    for i in range(n):
        trial_seed = int(rng.integers(2**31))
        if i % NEGATIVE_EVERY == NEGATIVE_EVERY - 1:
            if neg % 2 == 0 or not others:
                out.append(TrialSpec(i, 'none', NONE, math.nan, trial_seed))
            else:
                name = others[(neg // 2) % len(others)]
                out.append(TrialSpec(i, 'non_candidate', name, draw_strength(effects[name], rng), trial_seed))
            neg += 1
        else:
            name = cands[c % len(cands)]
            out.append(TrialSpec(i, 'candidate', name, draw_strength(effects[name], rng), trial_seed))
            c += 1
    return out


def run_trial(
    spec: TrialSpec,
    steps: Sequence[MatrixStep],
    solve: SolveFn,
    effects: Mapping[str, EffectInfo],
    config: DiagnosisConfig,
    bench: BenchModel | None = None,
    solver: CachedSolver | None = None,
    identifiable_share: float = 0.2,
    campaign: MeasuredCampaign | None = None,
) -> tuple[TrialResult, Diagnosis]:
    """Simulate (unless a campaign made elsewhere, e.g. at signal level, is given), diagnose blind, score."""
    t0 = time.perf_counter()
    truth = {} if spec.effect == NONE else {spec.effect: spec.value}
    if campaign is None:
        campaign = simulate_campaign(steps, truth, solve, effects, bench, seed=spec.seed, source=f'trial{spec.index}')
    solver = solver or CachedSolver(solve, min_disc_participation=config.min_disc_participation)
    d = diagnose(campaign, solve, effects, config, solver=solver)
    top1 = d.decision.identified[0] if d.decision.identified else NONE
    negative = spec.kind != 'candidate'
    oracle = beyond = math.nan
    identifiable = False
    if spec.kind == 'candidate':
        tol = config.tolerance_rel
        base = run_stats(campaign, d.baseline_predictions, tol).sum(axis=0)
        true_preds = predictions(campaign, InBand(solver, d.band_hz, tol), truth)  # seen as the diagnosis sees
        true_model = run_stats(campaign, true_preds, tol).sum(axis=0)
        oracle = float(shares(base, true_model))
        identifiable = oracle >= identifiable_share
        beyond = beyond_observation(d, solver, truth)
    recovered = err = err_rel = math.nan
    if d.model is not None and spec.effect in d.model.effects:
        (p,) = [x for x in d.model.parameters if x.effect == spec.effect]
        recovered = p.value
        err = p.value - spec.value
        info = effects[spec.effect]
        err_rel = abs(err) / (info.high - info.low)
    shrink = {} if d.comparison is None else {k: v.value for k, v in d.comparison.shrink.items()}
    result = TrialResult(
        spec=spec,
        identified=d.decision.identified,
        top1=top1,
        correct=(top1 == NONE) if negative else (top1 == spec.effect),
        false_attribution=negative and top1 != NONE,
        identifiable=identifiable,
        oracle_share=oracle,
        recovered_value=recovered,
        parameter_error=err,
        parameter_error_rel=err_rel,
        shrink=shrink,
        baseline_score=d.baseline.score,
        n_runs=d.n_runs,
        elapsed_s=time.perf_counter() - t0,
        beyond_observation=beyond,
    )
    return result, d


@dataclass
class Validation:
    """All trials and the summary table."""

    trials: list[TrialResult]
    labels: list[str]  # confusion matrix rows/columns
    confusion: np.ndarray  # [true, identified] counts
    summary: dict[str, float | int] = field(default_factory=dict)

    def to_dict(self) -> dict[str, object]:
        """Plain dict for validation.json."""
        return {
            'summary': json_safe(self.summary),
            'labels': self.labels,
            'confusion': self.confusion.astype(int).tolist(),
            'trials': [t.to_dict() for t in self.trials],
        }


def summarise(trials: Sequence[TrialResult], effects: Mapping[str, EffectInfo]) -> Validation:
    """Confusion matrix and the validation table's numbers."""
    cands = [k for k, e in effects.items() if e.candidate]
    labels = [*cands, NONE, *[k for k, e in effects.items() if not e.candidate]]
    cols = [*cands, NONE]
    conf = np.zeros((len(labels), len(labels)), dtype=int)
    for t in trials:
        i = labels.index(t.spec.effect)
        j = labels.index(t.top1) if t.top1 in cols else labels.index(NONE)
        conf[i, j] += 1
    cand = [t for t in trials if t.spec.kind == 'candidate']
    ident = [t for t in cand if t.identifiable]
    beyond = [t for t in ident if t.identifiable_beyond_observation]
    neg = [t for t in trials if t.spec.kind != 'candidate']

    def med(xs: list[float]) -> float:
        xs = [x for x in xs if x is not None and math.isfinite(x)]
        return float(np.median(xs)) if xs else math.nan

    summary: dict[str, float | int] = {
        'trials': len(trials),
        'candidate_trials': len(cand),
        'identifiable_trials': len(ident),
        'top1_accuracy_identifiable': float(np.mean([t.correct for t in ident])) if ident else math.nan,
        'top1_accuracy_all_candidates': float(np.mean([t.correct for t in cand])) if cand else math.nan,
        'identifiable_beyond_observation_trials': len(beyond),
        'top1_accuracy_beyond_observation': float(np.mean([t.correct for t in beyond])) if beyond else math.nan,
        'negative_controls': len(neg),
        'false_attribution_rate': float(np.mean([t.false_attribution for t in neg])) if neg else math.nan,
        'false_attributions_none': sum(t.false_attribution for t in neg if t.spec.kind == 'none'),
        'false_attributions_non_candidate': sum(t.false_attribution for t in neg if t.spec.kind == 'non_candidate'),
        'median_shrink_frequency_error': med([t.shrink.get('frequency_error', math.nan) for t in ident if t.correct]),
        'median_shrink_one_minus_f1': med([t.shrink.get('one_minus_f1', math.nan) for t in ident if t.correct]),
        'median_shrink_score': med([t.shrink.get('score', math.nan) for t in ident if t.correct]),
        'median_parameter_error_rel': med([t.parameter_error_rel for t in ident if t.correct]),
        'median_trial_time_s': med([t.elapsed_s for t in trials]),
    }
    return Validation(list(trials), labels, conf, summary)


TrialMap = Callable[
    [Callable[[TrialSpec], TrialResult], Sequence[TrialSpec], Callable[[int, TrialResult], None]],
    list[TrialResult],
]
"""How trials run elsewhere: (task, specs, on_result) -> the results in the specs' order (a batch's map)."""


def validate(
    n: int,
    seed: int,
    steps: Sequence[MatrixStep],
    solve: SolveFn,
    effects: Mapping[str, EffectInfo],
    config: DiagnosisConfig | None = None,
    bench: BenchModel | None = None,
    progress: Callable[[TrialResult], None] | None = None,
    map_trials: TrialMap | None = None,
) -> Validation:
    """Run n blind trials: here one after the other (one solver cache), or through map_trials (e.g. on Dask).

    With map_trials each trial is a task of its own (picklable: `solve` must be) with a fresh solver cache;
    the cache holds exact solves, so the trials' results are the same either way. progress(result) is called
    as each trial ends, in the order they end.
    """
    config = config or DiagnosisConfig()
    specs = draw_trials(n, effects, seed)
    if map_trials is None:
        results: list[TrialResult] = []
        solver = CachedSolver(solve, min_disc_participation=config.min_disc_participation)
        for spec in specs:
            r, _ = run_trial(spec, steps, solve, effects, config, bench, solver)
            results.append(r)
            if progress is not None:
                progress(r)
        return summarise(results, effects)

    def ended(_: int, result: TrialResult) -> None:
        if progress is not None:
            progress(result)

    task = functools.partial(trial_only, steps=steps, solve=solve, effects=effects, config=config, bench=bench)
    return summarise(map_trials(task, specs, ended), effects)


def trial_only(
    spec: TrialSpec,
    steps: Sequence[MatrixStep],
    solve: SolveFn,
    effects: Mapping[str, EffectInfo],
    config: DiagnosisConfig,
    bench: BenchModel | None,
) -> TrialResult:
    """One trial with its own solver cache, its result alone (the task a batch runs per trial)."""
    return run_trial(spec, steps, solve, effects, config, bench)[0]
