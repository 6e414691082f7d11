"""The diagnosis written out: gap.json (schema in docs/gap.md), a Markdown report, and its plots.

`write_section` is the entry point for other reports (the demo's): it diagnoses an analysed campaign
with the built-in engine and appends the result as a Markdown section.
"""

from __future__ import annotations

import dataclasses
import datetime as dt
import json
import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from gap_diagnosis.comparison.metrics import GapMetrics, run_stats, score_of_sums
from gap_diagnosis.diagnosis import Diagnosis, DiagnosisConfig
from gap_diagnosis.jsonsafe import json_safe_dict

SCHEMA = 'brake_bench.gap/1'


def to_json(d: Diagnosis, inputs: Sequence[str] = ()) -> dict[str, object]:
    """The diagnosis as the gap.json document."""
    c = d.config
    camp = d.campaign
    out = {
        'schema': SCHEMA,
        'created_utc': dt.datetime.now(dt.UTC).isoformat(timespec='seconds'),
        'inputs': list(inputs),
        'config': {
            'tolerance_rel': c.tolerance_rel,
            'grid_size': c.grid_size,
            'folds': c.folds,
            'bootstrap': c.bootstrap,
            'forward_selection': c.forward_selection,
            'seed': c.seed,
            'candidates': [x.name for x in d.ranked],
            **dataclasses.asdict(c.selection),
            'min_disc_participation': c.min_disc_participation,
            'band_hz': list(d.band_hz),
            'band_source': d.band_source,
        },
        'campaign': {
            'n_runs': d.n_runs,
            'n_squeal_runs': d.n_squeal_runs,
            'n_events': len(camp.events),
            'n_harmonic_events': int(sum(camp.n_harmonics)),
            'unassigned_events': camp.unassigned_events,
            'pressure_range_bar': _range(camp.column('pressure_bar')),
            'speed_range_rpm': _range(camp.column('speed_rpm')),
            'disc_temperature_range_c': _range(camp.column('disc_temperature_c')),
            'excluded_runs': d.excluded_runs,
            'n_aborted_runs': len(d.aborted_runs),
            'aborted_runs': d.aborted_runs,
            'tone_repeatability_hz': d.tone_repeatability_hz,
        },
        'baseline': d.baseline.to_dict(),
        'out_of_band': d.out_of_band,
        'localisation': d.localisation.to_dict(),
        'candidates': [x.to_dict() for x in d.ranked],
        'decision': d.decision.to_dict(),
        'answer': d.answer,
        'separating_points': d.separating_points,
        'forward_selection': [x.to_dict() for x in d.second_effect_tried],
        'model': None
        if d.model is None
        else {'effects': list(d.model.effects), 'parameters': [p.to_dict() for p in d.model.parameters]},
        'heldout': None if d.comparison is None else d.comparison.to_dict(),
        'corrected_localisation': None if d.corrected_localisation is None else d.corrected_localisation.to_dict(),
        'splits': [
            {'name': s.name, 'kind': s.kind, 'n_train': int(s.train.size), 'n_test': int(s.test.size)} for s in d.splits
        ],
        'timing': {'elapsed_s': d.elapsed_s, 'n_solves': d.n_solves},
    }
    return json_safe_dict(out)


def _range(x: np.ndarray) -> list[float]:
    return [float(x.min()), float(x.max())] if x.size else []


def _fmt(v: float, spec: str = '.3f', unit: str = '') -> str:
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return 'n/a'
    return f'{v:{spec}}{unit}'


def _metrics_rows(m: GapMetrics) -> list[tuple[str, str]]:
    return [
        ('runs', str(m.n_runs)),
        ('true hits', str(m.true_hits)),
        ('false alarms', str(m.false_alarms)),
        ('misses', str(m.misses)),
        ('false alarms displaced (a missed tone within 3 tolerances)', str(m.displaced)),
        ('precision', _fmt(m.precision)),
        ('recall', _fmt(m.recall)),
        ('F1', _fmt(m.f1)),
        ('mean error (measured - predicted)', _fmt(m.mean_error_hz, '+.1f', ' Hz')),
        ('mean absolute error', _fmt(m.mean_abs_error_hz, '.1f', ' Hz')),
        ("gap score 1 - F1' (1 - normalised error)", _fmt(m.score)),
        ('run-level squeal agreement', _fmt(m.run_agreement, '.1%')),
        ('rank correlation growth rate vs level', _fmt(m.growth_level_spearman, '+.2f')),
    ]


def _by_class_lines(d: Diagnosis) -> list[str]:
    """Each part of the gap by class (the answer's `by_class`), one bullet each."""
    parts = d.answer.get('by_class')
    if not isinstance(parts, list) or len(parts) < 2:
        return []
    out = ['', 'The gap by class (held-out shares):']
    for p in parts:
        if p['account'] == 'unexplained':
            out.append(f'- unexplained by any account: {p["penalised_share"]:.0%}')
            continue
        params = ', '.join(f'{x["parameter"]} = {x["value"]:.4g} {x["unit"]}' for x in p['parameters'])
        low, high = p['share_interval']
        out.append(
            f'- {p["class"]}: {p["account"]} ({params}) {p["penalised_share"]:.0%} [{low:.0%}, {high:.0%}]: '
            f'{p["status"]}'
        )
    return out


def _answer_lines(d: Diagnosis) -> list[str]:
    """The answer's class in a sentence or two: physics, observation, measurement or none; then the gap by class."""
    return [*_answer_sentence(d), *_by_class_lines(d)]


def _answer_sentence(d: Diagnosis) -> list[str]:
    a = d.answer
    kind = a.get('class', 'none')
    if kind == 'none' or d.model is None:
        return ['Answer class: **none** (no physics effect, observation or measurement account explains the gap).']
    params = '; '.join(f'{p.parameter} = {p.value:.4g} {p.unit}' for p in d.model.parameters)
    low, high = d.model.share_interval
    words = {
        'physics': 'a physics effect of the model',
        'observation': 'what the bench hears (these predicted modes are not heard)',
        'measurement': 'the measurement (the recorded operating point is not the true one)',
    }
    out = [
        f'Answer class: **{kind}**, {words.get(str(kind), str(kind))}: {params}; '
        f'{d.model.penalised_share:.0%} of the held-out gap [{low:.0%}, {high:.0%}].'
    ]
    unheard = a.get('unheard')
    if isinstance(unheard, list) and unheard:
        out.append(
            'Not heard: '
            + '; '.join(
                f'{u["label"]} ({u["n_unheard"]} runs, disc participation {_fmt(u["disc_participation"], ".2f")})'
                for u in unheard[:4]
            )
            + '.'
        )
    return out


def markdown(d: Diagnosis, plots: dict[str, str], level: int = 1) -> str:
    """The diagnosis as Markdown (headings start at `level`; plots: name -> relative path)."""
    h = '#' * level
    lines = [f'{h} Sim-to-real gap diagnosis', '']
    dec = d.decision
    if dec.identified:
        verdict = ' + '.join(dec.identified)
        lines.append(f'**Identified effect: {verdict}** ({dec.reason}).')
    else:
        lines.append(
            f'**Identified effect: none of the candidates** ({dec.reason}); '
            f'unexplained share of the gap: {dec.unexplained_share:.0%}.'
        )
    lines += ['', *_answer_lines(d)]
    if dec.indistinguishable:
        lines.append('')
        lines.append(
            f'Not separable on the measured points: {", ".join(dec.indistinguishable)}. '
            'Operating points that would separate them:'
        )
        lines.extend(
            f'- {p["pressure_bar"]} bar, {p["speed_rpm"]} rpm, {p["disc_temperature_c"]} degC: {p["predictions"]}'
            for p in d.separating_points
        )
    lines += [
        '',
        f'Campaign: {d.n_runs} brake applications, {d.n_squeal_runs} with squeal. '
        f'Tolerance {d.config.tolerance_rel:.0%} of the predicted frequency. '
        f'Tone repeatability between repeats {_fmt(d.tone_repeatability_hz, ".1f", " Hz")} (median distance '
        f"to the same cell's nearest tone in another run). "
        f'Diagnosis time {d.elapsed_s:.1f} s ({d.n_solves} CEA solves).',
        '',
    ]
    if d.aborted_runs:
        lines += [
            f'{len(d.aborted_runs)} aborted application(s) left out (STOPPED, FAULT, cut short: their tones cover '
            'part of a hold): '
            + '; '.join(f'{x["run_id"]}/{x["step_index"]}: {x["outcome"]}' for x in d.aborted_runs[:5]),
            '',
        ]
    if d.excluded_runs:
        lines += [
            f'{len(d.excluded_runs)} run(s) left out, the model cannot be asked there: '
            + '; '.join(f'{x["run_id"]}/{x["step_index"]}: {x["reason"]}' for x in d.excluded_runs[:5]),
            '',
        ]
    lo, hi = d.band_hz
    lines += [
        f'Predicted squeal: the unstable modes inside the detector band {lo:.0f}-{hi:.0f} Hz '
        f'({d.band_source}).'
        + ''.join(
            f' {m["label"]} near {m["frequency_hz"]:.0f} Hz, unstable in {m["n_runs"]} runs, lies '
            f'{m["side"]} the band: never heard, not counted as a false alarm.'
            for m in d.out_of_band
        ),
        '',
    ]
    lines += [f'{h}# Gap of the baseline CEA (all runs)', '', '| metric | value |', '|---|---|']
    lines += [f'| {k} | {v} |' for k, v in _metrics_rows(d.baseline)]
    lines += ['', f'{h}# Where it lies', '']
    lines += [f'- {f}' for f in d.localisation.findings] or ['- no concentration found']
    if 'residual_maps' in plots:
        lines += ['', f'![residual maps]({plots["residual_maps"]})']
    if 'frequency_map' in plots:
        lines += ['', f'![frequency map]({plots["frequency_map"]})']
    if d.ranked:
        lines += [
            '',
            f'{h}# Candidate effects, ranked on held-out runs',
            '',
            '| rank | candidate | held-out share of the gap [90 % interval] | penalised | fitted parameter | '
            'extrapolation splits |',
            '|---|---|---|---|---|---|',
        ]
        for i, c in enumerate(d.ranked, 1):
            par = '; '.join(
                f'{p.parameter} = {p.value:.4g} {p.unit} [{p.interval[0]:.4g}, {p.interval[1]:.4g}]'
                for p in c.parameters
            )
            ext = '; '.join(f'{k}: {v:+.0%}' for k, v in c.split_shares.items())
            lines.append(
                f'| {i} | {c.name} | {c.share:+.0%} [{c.share_interval[0]:+.0%}, '
                f'{c.share_interval[1]:+.0%}] | {c.penalised_share:+.0%} | {par} | {ext} |'
            )
        if d.second_effect_tried:
            lines += [
                '',
                'Second effects tried (forward selection, on top of the best): '
                + ', '.join(f'{c.name} {c.share:+.0%}' for c in d.second_effect_tried),
            ]
        if 'ranking' in plots:
            lines += ['', f'![ranking]({plots["ranking"]})']
    if d.comparison is not None:
        cmp_ = d.comparison
        title = 'corrected model' if d.model is not None else f'best candidate ({d.ranked[0].name}, not adopted)'
        lines += [
            '',
            f'{h}# Before and after, on held-out runs ({title})',
            '',
            '| metric | baseline | corrected |',
            '|---|---|---|',
        ]
        for (k, b), (_, a) in zip(_metrics_rows(cmp_.before), _metrics_rows(cmp_.after), strict=True):
            lines.append(f'| {k} | {b} | {a} |')
        lines += ['', '| shrink | value [90 % interval] |', '|---|---|']
        for k, v in cmp_.shrink.items():
            lines.append(
                f'| {k.replace("_", " ")} | {_fmt(v.value, "+.0%")} [{_fmt(v.low, "+.0%")}, {_fmt(v.high, "+.0%")}] |'
            )
        if 'before_after' in plots:
            lines += ['', f'![before and after]({plots["before_after"]})']
    if d.model is not None:
        lines += ['', 'Fitted parameters (all runs; bootstrap 90 % interval; grid step):', '']
        lines += [
            f'- {p.effect}: {p.parameter} = {p.value:.4g} {p.unit} [{p.interval[0]:.4g}, '
            f'{p.interval[1]:.4g}], step {p.grid_step:.3g}'
            for p in d.model.parameters
        ]
    if d.corrected_localisation is not None:
        lines += ['', 'What remains after the correction:', '']
        lines += [f'- {f}' for f in d.corrected_localisation.findings] or ['- nothing concentrated']
    return '\n'.join(lines) + '\n'


PRESSURE_JITTER_BAR = 0.02
"""Per-run gap scores are drawn this much (standard deviation) to the side in pressure, so repeats show; the
axis label says so."""


def _pyplot():
    import matplotlib

    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    return plt


def residual_figure(d: Diagnosis):
    """Per-run gap score over pressure x speed, and the matched pairs' frequency error, baseline (and corrected)."""
    from gap_diagnosis.comparison.metrics import evaluate

    plt = _pyplot()
    camp = d.campaign
    tol = d.config.tolerance_rel
    p, v, t = camp.column('pressure_bar'), camp.column('speed_rpm'), camp.column('disc_temperature_c')
    base_score = score_of_sums(run_stats(camp, d.baseline_predictions, tol))
    panels = [('baseline CEA', base_score, d.baseline_predictions)]
    if d.corrected_predictions is not None:
        corrected_score = score_of_sums(run_stats(camp, d.corrected_predictions, tol))
        panels.append(('corrected model', corrected_score, d.corrected_predictions))
    fig, axes = plt.subplots(2, len(panels), figsize=(6.0 * len(panels), 8), squeeze=False, layout='constrained')
    for j, (title, sc, panel_preds) in enumerate(panels):
        ax = axes[0, j]
        im = ax.scatter(
            p + np.random.default_rng(0).normal(0, PRESSURE_JITTER_BAR, p.size),
            v,
            c=sc,
            s=20 + 0.3 * (t - t.min()),
            cmap='viridis_r',
            vmin=0,
            vmax=1,
            edgecolors='k',
            linewidths=0.3,
        )
        ax.set(
            xlabel=f'pressure [bar] (points jittered by {PRESSURE_JITTER_BAR:g} bar so repeats show)',
            ylabel='speed [rpm]',
        )
        ax.set_title(f'per-run gap score, {title}', fontsize=10)
        fig.colorbar(im, ax=ax, label='gap score, 0 = agrees (marker size: disc temperature)')
        ax = axes[1, j]
        _, pairs, _ = evaluate(camp, panel_preds, tol)
        if pairs:
            runs = [q.run for q in pairs]
            err = np.array([q.measured_hz - q.predicted_hz for q in pairs])
            im = ax.scatter(p[runs], err, c=t[runs], cmap='coolwarm', s=12)
            fig.colorbar(im, ax=ax, label='disc temperature [degC]')
        ax.axhline(0, color='k', lw=0.8)
        ax.set(xlabel='pressure [bar]', ylabel='measured - predicted [Hz]')
        ax.set_title(f'frequency error of matched pairs,\n{title}', fontsize=10)
    return fig


def frequency_figure(d: Diagnosis):
    """Measured squeal tones and predicted unstable modes over pressure, each at its run's pressure."""
    plt = _pyplot()
    camp = d.campaign
    p = camp.column('pressure_bar')
    fig, ax = plt.subplots(figsize=(7, 4.5), layout='constrained')
    for i, tones in enumerate(camp.tones):
        if tones:
            ax.scatter(
                [p[i]] * len(tones),
                [x.frequency_hz for x in tones],
                c='k',
                s=14,
                marker='o',
                label='measured tone' if i == int(np.argmax([len(x) for x in camp.tones])) else None,
            )
    for preds, marker, colour, name in (
        (d.baseline_predictions, 'x', 'tab:red', 'baseline unstable'),
        (d.corrected_predictions, '+', 'tab:blue', 'corrected unstable'),
    ):
        if preds is None:
            continue
        xs = np.concatenate([[p[i]] * q.n for i, q in enumerate(preds)] or [[]])
        ys = np.concatenate([q.frequency_hz for q in preds] or [np.empty(0)])
        ax.scatter(xs, ys, marker=marker, c=colour, s=22, label=name, gid=name)
    ax.set(xlabel='pressure [bar]', ylabel='frequency [Hz]', title='squeal tones vs predicted unstable modes')
    ax.legend(fontsize=8)
    return fig


def plot(d: Diagnosis, out_dir: Path, prefix: str = '') -> dict[str, str]:
    """Write the report's plots as PNG into out_dir; returns name -> file name."""
    plt = _pyplot()
    out_dir.mkdir(parents=True, exist_ok=True)
    files: dict[str, str] = {}
    fig = residual_figure(d)
    files['residual_maps'] = f'{prefix}gap_residual_maps.png'
    fig.savefig(out_dir / files['residual_maps'], dpi=110)
    plt.close(fig)
    fig = frequency_figure(d)
    files['frequency_map'] = f'{prefix}gap_frequency_map.png'
    fig.savefig(out_dir / files['frequency_map'], dpi=110)
    plt.close(fig)

    if d.ranked:
        fig, ax = plt.subplots(figsize=(7, 0.5 + 0.5 * len(d.ranked)))
        names = [c.name for c in d.ranked][::-1]
        sh = np.array([c.share for c in d.ranked])[::-1]
        lo = np.array([c.share_interval[0] for c in d.ranked])[::-1]
        hi = np.array([c.share_interval[1] for c in d.ranked])[::-1]
        ax.barh(names, sh, xerr=[sh - lo, hi - sh], color='tab:blue', capsize=3)
        ax.axvline(d.config.selection.min_share, color='tab:red', ls='--', label='identification threshold')
        ax.axvline(0, color='k', lw=0.8)
        ax.set(xlabel='share of the baseline gap explained on held-out runs', title='candidate ranking')
        ax.legend(fontsize=8)
        fig.tight_layout()
        files['ranking'] = f'{prefix}gap_ranking.png'
        fig.savefig(out_dir / files['ranking'], dpi=110)
        plt.close(fig)

    if d.comparison is not None:
        cmp_ = d.comparison
        fig, axes = plt.subplots(1, 3, figsize=(11, 3.5))
        for ax, key, label in zip(
            axes,
            ('f1', 'mean_abs_error_hz', 'score'),
            ('F1 (0-1)', 'mean |error| [Hz]', 'gap score (0-1)'),
            strict=True,
        ):
            b, a = cmp_.intervals[key]
            vals = [b.value, a.value]
            err = [
                [max(0.0, x.value - x.low) if math.isfinite(x.low) else 0 for x in (b, a)],
                [max(0.0, x.high - x.value) if math.isfinite(x.high) else 0 for x in (b, a)],
            ]
            ax.bar(
                ['baseline', 'corrected'],
                [x if math.isfinite(x) else 0 for x in vals],
                yerr=err,
                color=['tab:red', 'tab:blue'],
                capsize=4,
            )
            ax.set(title=f'{label}, held-out runs')
        fig.tight_layout()
        files['before_after'] = f'{prefix}gap_before_after.png'
        fig.savefig(out_dir / files['before_after'], dpi=110)
        plt.close(fig)
    return files


def write(d: Diagnosis, out_dir: Path, inputs: Sequence[str] = ()) -> dict[str, Path]:
    """Write gap.json, gap_report.md and the plots into out_dir; returns what was written."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    doc = to_json(d, inputs)
    (out_dir / 'gap.json').write_text(json.dumps(doc, indent=2) + '\n')
    plots = plot(d, out_dir)
    (out_dir / 'gap_report.md').write_text(markdown(d, plots))
    return {
        'gap.json': out_dir / 'gap.json',
        'report': out_dir / 'gap_report.md',
        **{k: out_dir / v for k, v in plots.items()},
    }


def write_section(
    report_md: Path, measured: Sequence[Path], out_dir: Path, level: int = 2, config: DiagnosisConfig | None = None
) -> Diagnosis:
    """Diagnose an analysed campaign (dirs with events.csv + runs.csv) with the built-in CEA and append it.

    Writes gap.json and the plots into out_dir, and appends a Markdown section (headings at `level`,
    plot links relative to report_md's folder) to report_md. For the demo's report.
    """
    import os

    from gap_diagnosis.diagnosis import diagnose
    from gap_diagnosis.inputs import read_campaign
    from gap_diagnosis.prediction import engine_solver

    config = config or DiagnosisConfig()
    campaign = read_campaign([Path(x) for x in measured], config.tolerance_rel)
    solve, effects = engine_solver()
    d = diagnose(campaign, solve, effects, config)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / 'gap.json').write_text(json.dumps(to_json(d, [str(x) for x in measured]), indent=2) + '\n')
    plots = plot(d, out_dir)
    rel = os.path.relpath(out_dir, Path(report_md).parent)
    links = {k: f'{rel}/{v}' for k, v in plots.items()}
    with Path(report_md).open('a') as f:
        f.write('\n' + markdown(d, links, level))
    return d
