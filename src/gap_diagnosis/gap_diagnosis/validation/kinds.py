"""Validation on data the event-level simulator did not make: signal level, and an independent generator.

A trial is a truth (a drawn candidate at a drawn strength, or a control of config/sim/truth.yaml
`gap_controls`), a campaign made from it elsewhere (the plant's acoustics and the real detector, or the
independent generator's tables), the blind diagnosis, and its score: right when the first identified effect
or account, or the answer's class, is one the truth accepts; a false attribution when a physics candidate is
named where none is at work. Identifiable: the truth itself (its candidate effects and measurement-chain
values, as the diagnosis sees them) explains at least `IDENTIFIABLE_SHARE` of the baseline's gap.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass, field

import numpy as np

from gap_diagnosis.chain import NONE, PHYSICS, PRESSURE_OFFSET, SPEED_GAIN, TEMPERATURE_OFFSET, chain_effects
from gap_diagnosis.comparison.metrics import run_stats
from gap_diagnosis.diagnosis import DiagnosisConfig, diagnose
from gap_diagnosis.fitting.grid import predictions
from gap_diagnosis.inputs import MeasuredCampaign
from gap_diagnosis.jsonsafe import json_safe_dict
from gap_diagnosis.prediction import CachedSolver, EffectInfo, InBand, SolveFn
from gap_diagnosis.selection import shares
from gap_diagnosis.simulation.campaign import MatrixStep
from gap_diagnosis.simulation.controls import Control, RecordedChain
from gap_diagnosis.validation.oracle import beyond_observation, identifiable_beyond
from gap_diagnosis.validation.validate import draw_trials

IDENTIFIABLE_SHARE = 0.2


@dataclass(frozen=True)
class KindSpec:
    """One trial's truth (withheld from the diagnosis)."""

    index: int
    name: str  # the control's name, or 'candidate'
    physics: dict[str, float]  # CEA effects at work
    recorded: RecordedChain  # the measurement chain at work
    expect: tuple[str, ...]  # right answers: effect / account names or classes
    negative: bool  # no candidate effect at work
    seed: int
    radiation_exponent: float | None = None

    @property
    def chain_truth(self) -> dict[str, float]:
        """The measurement accounts' true values (those off their default left out)."""
        r = self.recorded
        values = {
            PRESSURE_OFFSET: r.pressure_offset_bar,
            TEMPERATURE_OFFSET: r.disc_temperature_offset_c,
            SPEED_GAIN: r.speed_gain,
        }
        infos = chain_effects()
        return {k: v for k, v in values.items() if v != infos[k].default}

    def to_dict(self) -> dict[str, object]:
        """Plain dict."""
        d = asdict(self)
        d['expect'] = list(self.expect)
        return d


@dataclass
class KindResult:
    """The blind diagnosis of one trial, scored."""

    spec: KindSpec
    identified: tuple[str, ...]
    top1: str
    answer_class: str
    correct: bool
    false_attribution: bool
    identifiable: bool
    oracle_share: float
    parameter_error_rel: float  # |fitted - true| / range of the first identified effect, when it is the truth's
    shrink: dict[str, float]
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
        d['spec'] = self.spec.to_dict()
        d['identified'] = list(self.identified)
        return json_safe_dict(d)


def kind_specs(
    n_candidates: int, controls: Mapping[str, Control], repeats: int, seed: int, effects: Mapping[str, EffectInfo]
) -> list[KindSpec]:
    """n_candidates drawn candidates (as the event-level validation draws them), then each control `repeats` times."""
    rng = np.random.default_rng(seed + 7919)
    out: list[KindSpec] = []
    physics = {k: e for k, e in effects.items() if e.kind == PHYSICS}
    drawn = [t for t in draw_trials(4 * n_candidates, physics, seed) if t.kind == 'candidate'][:n_candidates]
    for t in drawn:
        out.append(KindSpec(len(out), 'candidate', {t.effect: t.value}, RecordedChain(), (t.effect,), False, t.seed))
    for _ in range(repeats):
        for c in controls.values():
            spec_seed = int(rng.integers(2**31))
            out.append(
                KindSpec(
                    len(out), c.name, dict(c.effects), c.recorded, c.expect, c.negative, spec_seed, c.radiation_exponent
                )
            )
    return out


def score_trial(
    spec: KindSpec,
    campaign: MeasuredCampaign,
    solve: SolveFn,
    effects: Mapping[str, EffectInfo],
    config: DiagnosisConfig,
    solver: CachedSolver | None = None,
) -> KindResult:
    """Diagnose the trial's campaign blind and score it against its truth."""
    t0 = time.perf_counter()
    solver = solver or CachedSolver(solve, min_disc_participation=config.min_disc_participation)
    d = diagnose(campaign, solve, effects, config, solver=solver)
    top1 = d.decision.identified[0] if d.decision.identified else NONE
    kind = str(d.answer.get('class', NONE))
    infos = {**effects, **chain_effects()}
    truth = {k: v for k, v in spec.physics.items() if k in infos and infos[k].candidate} | spec.chain_truth
    oracle = beyond = math.nan
    campaign = d.campaign  # the runs diagnosed (aborted and unaskable ones left out)
    if truth:
        tol = config.tolerance_rel
        base = run_stats(campaign, d.baseline_predictions, tol).sum(axis=0)
        true_model = run_stats(campaign, predictions(campaign, InBand(solver, d.band_hz, tol), truth), tol)
        oracle = float(shares(base, true_model.sum(axis=0)))
        beyond = beyond_observation(d, solver, truth)
    err = math.nan
    if d.model is not None and top1 in truth:
        (p,) = [x for x in d.model.parameters if x.effect == top1]
        err = abs(p.value - truth[top1]) / (infos[top1].high - infos[top1].low)
    return KindResult(
        spec=spec,
        identified=d.decision.identified,
        top1=top1,
        answer_class=kind,
        correct=top1 in spec.expect or kind in spec.expect,
        false_attribution=spec.negative and kind == PHYSICS,
        identifiable=bool(truth) and oracle >= IDENTIFIABLE_SHARE,
        oracle_share=oracle,
        parameter_error_rel=err,
        shrink={} if d.comparison is None else {k: v.value for k, v in d.comparison.shrink.items()},
        n_runs=d.n_runs,
        elapsed_s=time.perf_counter() - t0,
        beyond_observation=beyond,
    )


@dataclass
class KindValidation:
    """All trials of one data kind and the table's numbers."""

    kind: str
    results: list[KindResult]
    summary: dict[str, float | int] = field(default_factory=dict)

    def to_dict(self) -> dict[str, object]:
        """Plain dict for validation.json."""
        return {
            'kind': self.kind,
            'summary': json_safe_dict(self.summary),
            'trials': [r.to_dict() for r in self.results],
        }


def summarise_kind(kind: str, results: Sequence[KindResult]) -> KindValidation:
    """Identification on identifiable trials, false attributions on negative controls, shrink, parameter error."""
    ident = [r for r in results if r.identifiable]
    beyond = [r for r in ident if r.identifiable_beyond_observation]
    neg = [r for r in results if r.spec.negative]

    def med(xs: list[float]) -> float:
        xs = [x for x in xs if x is not None and math.isfinite(x)]
        return float(np.median(xs)) if xs else math.nan

    right = [r for r in ident if r.correct]
    summary: dict[str, float | int] = {
        'trials': len(results),
        'identifiable_trials': len(ident),
        'top1_identifiable': float(np.mean([r.correct for r in ident])) if ident else math.nan,
        'identifiable_beyond_observation_trials': len(beyond),
        'top1_beyond_observation': float(np.mean([r.correct for r in beyond])) if beyond else math.nan,
        'correct_all': float(np.mean([r.correct for r in results])) if results else math.nan,
        'negative_controls': len(neg),
        'false_attributions': sum(r.false_attribution for r in neg),
        'false_attribution_rate': float(np.mean([r.false_attribution for r in neg])) if neg else math.nan,
        'median_shrink_one_minus_f1': med([r.shrink.get('one_minus_f1', math.nan) for r in right]),
        'median_shrink_frequency_error': med([r.shrink.get('frequency_error', math.nan) for r in right]),
        'median_parameter_error_rel': med([r.parameter_error_rel for r in right]),
        'median_trial_time_s': med([r.elapsed_s for r in results]),
    }
    return KindValidation(kind, list(results), summary)


def markdown_kind(v: KindValidation) -> str:
    """The data kind's table: its summary, then one line per trial."""
    s = v.summary

    def pct(x: float | int) -> str:
        return 'n/a' if not math.isfinite(float(x)) else f'{100 * float(x):.0f} %'

    lines = [
        f'### {v.kind}',
        '',
        '| trials | identifiable | top-1 on identifiable | identifiable beyond the observation | top-1 on those '
        '| negative controls | false attributions | median 1 - F1 shrink | median frequency-error shrink '
        '| median parameter error (of range) |',
        '|---|---|---|---|---|---|---|---|---|---|',
        f'| {s["trials"]} | {s["identifiable_trials"]} | {pct(s["top1_identifiable"])} '
        f'| {s["identifiable_beyond_observation_trials"]} | {pct(s["top1_beyond_observation"])} '
        f'| {s["negative_controls"]} '
        f'| {s["false_attributions"]} | {pct(s["median_shrink_one_minus_f1"])} '
        f'| {pct(s["median_shrink_frequency_error"])} | {pct(s["median_parameter_error_rel"])} |',
        '',
        '| # | truth | expected | answer (class) | right | identifiable (oracle share) '
        '| beyond the observation (its increment) | parameter error |',
        '|---|---|---|---|---|---|---|---|',
    ]
    for r in v.results:
        truth = ', '.join(f'{k} {x:.4g}' for k, x in {**r.spec.physics, **r.spec.chain_truth}.items()) or '-'
        if r.spec.radiation_exponent is not None:
            truth += f', radiation exponent {r.spec.radiation_exponent:g}'
        oracle = '-' if not math.isfinite(r.oracle_share) else f'{r.oracle_share:.2f}'
        beyond = '-' if not math.isfinite(r.beyond_observation) else f'{r.beyond_observation:.2f}'
        lines.append(
            f'| {r.spec.index} | {r.spec.name}: {truth} | {" / ".join(r.spec.expect)} | {r.top1} ({r.answer_class}) '
            f'| {"yes" if r.correct else "**no**"} | {"yes" if r.identifiable else "no"} ({oracle}) '
            f'| {"yes" if r.identifiable_beyond_observation else "no"} ({beyond}) | {pct(r.parameter_error_rel)} |'
        )
    return '\n'.join(lines) + '\n'


TrialTask = Callable[[KindSpec], KindResult]


def signal_trial(
    spec: KindSpec,
    steps: Sequence[MatrixStep],
    solve: SolveFn,
    effects: Mapping[str, EffectInfo],
    config: DiagnosisConfig,
    hold_s: float = 5.0,
) -> KindResult:
    """One signal-level trial: the plant renders the truth's campaign, the real detector hears it, diagnosed blind."""
    from gap_diagnosis.simulation.plant import cea_truth, plant_campaign

    campaign = plant_campaign(
        steps,
        seed=spec.seed,
        truth=cea_truth(spec.physics),
        level='signal',
        hold_s=hold_s,
        source=f'signal{spec.index}',
        recorded=spec.recorded,
        radiation_exponent=spec.radiation_exponent,
    )
    return score_trial(spec, campaign, solve, effects, config)


def write_kind(v: KindValidation, out: object, meta: Mapping[str, object]) -> dict[str, object]:
    """validation.json and report.md of one data kind in `out` (created)."""
    import json
    from pathlib import Path

    path = Path(str(out))
    path.mkdir(parents=True, exist_ok=True)
    doc = {'meta': dict(meta), **v.to_dict()}
    (path / 'validation.json').write_text(json.dumps(doc, indent=2, allow_nan=False) + '\n')
    head = ', '.join(f'{k} {x}' for k, x in meta.items())
    (path / 'report.md').write_text(f'# Gap validation: {v.kind}\n\n{head}\n\n' + markdown_kind(v))
    return {'json': path / 'validation.json', 'report': path / 'report.md'}


def independent_trial(
    spec: KindSpec,
    solve: SolveFn,
    effects: Mapping[str, EffectInfo],
    config: DiagnosisConfig,
    n_applications: int = 60,
) -> KindResult:
    """One trial on the independent generator: its tables read by the measured path, diagnosed blind."""
    import tempfile
    from pathlib import Path

    from gap_diagnosis.inputs import read_campaign
    from gap_diagnosis.validation.independent import Chain, generate

    r = spec.recorded
    chain = Chain(r.pressure_offset_bar, r.disc_temperature_offset_c, r.speed_gain)
    with tempfile.TemporaryDirectory(prefix='gap-independent-') as tmp:
        out = generate(
            Path(tmp),
            spec.physics,
            seed=spec.seed,
            n_applications=n_applications,
            chain=chain,
            radiation_exponent=1.0 if spec.radiation_exponent is None else spec.radiation_exponent,
            source=f'independent{spec.index}',
        )
        campaign = read_campaign([out], config.tolerance_rel)
    return score_trial(spec, campaign, solve, effects, config)
