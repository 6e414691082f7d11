"""The blind validation written out: validation.json, validation.md (the table), trials.csv, confusion plot."""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Mapping
from pathlib import Path

from gap_diagnosis.prediction import EffectInfo
from gap_diagnosis.validation.validate import Validation


def _pct(v: float) -> str:
    return 'n/a' if v is None or not math.isfinite(v) else f'{v:.0%}'


def markdown(v: Validation, meta: Mapping[str, object] | None = None) -> str:
    """The validation table and confusion matrix in Markdown."""
    s = v.summary
    lines = ['# Blind validation of the gap diagnosis', '']
    if meta:
        lines.append(', '.join(f'{k}: {val}' for k, val in meta.items()))
        lines.append('')
    lines += [
        '| measure | value | goal |',
        '|---|---|---|',
        f'| trials | {s["trials"]} ({s["candidate_trials"]} with a candidate effect, '
        f'{s["negative_controls"]} negative controls) | >= 50 |',
        f'| top-1 identification accuracy, identifiable strengths | {_pct(s["top1_accuracy_identifiable"])} '
        f'({s["identifiable_trials"]} trials) | >= 90 % |',
        f'| top-1 identification accuracy, all candidate trials | {_pct(s["top1_accuracy_all_candidates"])} | |',
        f'| top-1 identification, identifiable beyond the observation account | '
        f'{_pct(s["top1_accuracy_beyond_observation"])} ({s["identifiable_beyond_observation_trials"]} trials) | |',
        f'| false attributions on negative controls | {_pct(s["false_attribution_rate"])} '
        f'({s["false_attributions_none"]} no-effect, {s["false_attributions_non_candidate"]} non-candidate) '
        '| <= 5 % |',
        f'| median shrink of frequency error (held out) | {_pct(s["median_shrink_frequency_error"])} | |',
        f'| median shrink of 1 - F1 (held out) | {_pct(s["median_shrink_one_minus_f1"])} | |',
        f'| median shrink of the gap score (held out) | {_pct(s["median_shrink_score"])} | |',
        f'| median parameter error, fraction of its range | {_pct(s["median_parameter_error_rel"])} | |',
        f'| median time per trial | {s["median_trial_time_s"]:.1f} s | |',
        '',
    ]
    # identified columns: the candidates and none (a non-candidate is never identified)
    ident_cols = [j for j, lab in enumerate(v.labels) if j <= v.labels.index('none')]
    head = [v.labels[j] for j in ident_cols]
    lines += [
        'Confusion matrix (rows: injected, columns: identified top-1):',
        '',
        '| injected \\ identified | ' + ' | '.join(head) + ' |',
        '|---' * (len(head) + 1) + '|',
    ]
    for i, lab in enumerate(v.labels):
        if v.confusion[i].sum() == 0:
            continue
        lines.append(f'| {lab} | ' + ' | '.join(str(v.confusion[i, j]) for j in ident_cols) + ' |')
    return '\n'.join(lines) + '\n'


def write_validation(
    v: Validation, out_dir: Path, effects: Mapping[str, EffectInfo], meta: Mapping[str, object] | None = None
) -> dict[str, Path]:
    """Write validation.json, validation.md, trials.csv and confusion.png into out_dir."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    doc = {'meta': dict(meta or {}), **v.to_dict()}
    (out_dir / 'validation.json').write_text(json.dumps(doc, indent=2) + '\n')
    (out_dir / 'validation.md').write_text(markdown(v, meta) + '\n![confusion matrix](confusion.png)\n')
    with (out_dir / 'trials.csv').open('w', newline='') as f:
        w = csv.writer(f)
        w.writerow(
            [
                'trial',
                'kind',
                'effect',
                'value',
                'unit',
                'identified',
                'correct',
                'identifiable',
                'oracle_share',
                'beyond_observation',
                'recovered_value',
                'parameter_error',
                'shrink_frequency_error',
                'shrink_one_minus_f1',
                'shrink_score',
                'baseline_score',
                'elapsed_s',
            ]
        )
        for t in v.trials:
            unit = effects[t.spec.effect].unit if t.spec.effect in effects else ''
            w.writerow(
                [
                    t.spec.index,
                    t.spec.kind,
                    t.spec.effect,
                    f'{t.spec.value:.6g}',
                    unit,
                    '+'.join(t.identified) or 'none',
                    int(t.correct),
                    int(t.identifiable),
                    f'{t.oracle_share:.4f}',
                    f'{t.beyond_observation:.4f}',
                    f'{t.recovered_value:.6g}',
                    f'{t.parameter_error:.6g}',
                    *(f'{t.shrink.get(k, math.nan):.4f}' for k in ('frequency_error', 'one_minus_f1', 'score')),
                    f'{t.baseline_score:.4f}',
                    f'{t.elapsed_s:.2f}',
                ]
            )
    _plot(v, out_dir / 'confusion.png')
    return {
        'json': out_dir / 'validation.json',
        'report': out_dir / 'validation.md',
        'trials': out_dir / 'trials.csv',
        'plot': out_dir / 'confusion.png',
    }


def _plot(v: Validation, path: Path) -> None:
    import matplotlib

    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    rows = [i for i in range(len(v.labels)) if v.confusion[i].sum() > 0]
    fig, ax = plt.subplots(figsize=(1.2 + 0.9 * len(v.labels), 1.2 + 0.6 * len(rows)))
    m = v.confusion[rows]
    ax.imshow(m, cmap='Blues')
    for a in range(m.shape[0]):
        for b in range(m.shape[1]):
            if m[a, b]:
                ax.text(b, a, str(m[a, b]), ha='center', va='center', fontsize=9)
    ax.set_xticks(range(len(v.labels)), v.labels, rotation=40, ha='right', fontsize=8)
    ax.set_yticks(range(len(rows)), [v.labels[i] for i in rows], fontsize=8)
    ax.set(xlabel='identified (top-1)', ylabel='injected', title='blind validation: confusion matrix')
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
