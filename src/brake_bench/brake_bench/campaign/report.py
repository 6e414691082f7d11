"""The demo's additions to the analysis report: the baseline CEA prediction per brake application, and the gap.

The analysis report itself (events, campaign views, J2521 occurrence) is `brake-bench analyze`'s; this module
appends two Markdown sections to it: what the baseline CEA predicts at each measured operating point next to
what the bench measured, and the sim-to-real gap diagnosis of `gap_diagnosis` when it is installed.
"""

from __future__ import annotations

import importlib.util
import math
from collections.abc import Sequence
from pathlib import Path

from squeal_detector.errors import DetectorError
from squeal_detector.offline.tables import (
    RUN_OPERATING_POINT,
    EventRecord,
    RunRecord,
    read_event_records,
    read_run_records,
)

REPORT_NAMES = ('report.md', 'campaign_report.md', 'analysis.md')
DISC_PARTICIPATION_MIN = 0.3  # a mode the disc radiates: the ones that can be heard as squeal [-]


def find_report(analysis: Path) -> Path:
    """The analysis's Markdown report, or a new report.md beside its tables when it wrote none."""
    for name in REPORT_NAMES:
        if (analysis / name).is_file():
            return analysis / name
    found = sorted(analysis.glob('*.md'))
    if found:
        return found[0]
    path = analysis / 'report.md'
    tables = ', '.join(p.name for p in sorted(analysis.glob('*.csv'))) or 'none'
    path.write_text(f'# Brake squeal campaign report\n\nAnalysis tables in this folder: {tables}.\n')
    return path


def read_tables(analysis: Path) -> tuple[list[RunRecord], list[EventRecord]]:
    """The analysis's runs and events by the detector's one reader (no runs.csv: none); DetectorError if damaged.

    A run's operating point may be empty (a recording without it); such runs are not predicted.
    """
    runs_csv, events_csv = analysis / 'runs.csv', analysis / 'events.csv'
    if not runs_csv.is_file():
        return [], []
    runs = read_run_records(runs_csv, RunRecord, optional=RUN_OPERATING_POINT)
    return runs, read_event_records(events_csv) if events_csv.is_file() else []


def cea_rows(runs: Sequence[RunRecord], events: Sequence[EventRecord], mu: float = 0.4) -> list[list[str]]:
    """One table row per brake application: operating point, measured tones, baseline CEA unstable modes."""
    from cea_predictor.conditions import OperatingConditions
    from cea_predictor.engine import solve

    tones: dict[tuple[str, int], list[float]] = {}
    for e in events:
        if e.is_fundamental:
            tones.setdefault((e.run_id, e.step_index), []).append(e.frequency_hz)
    rows = []
    for r in runs:
        p, v, t = r.pressure_bar, r.speed_rpm, r.disc_temperature_c
        if not (math.isfinite(p) and math.isfinite(v)):
            continue
        conditions = OperatingConditions(
            pressure_bar=p, speed_rpm=v, mu=mu, disc_temperature_c=t if math.isfinite(t) else 35.0
        )
        result = solve(conditions)
        disc = [m for m in result.unstable if m.disc_participation >= DISC_PARTICIPATION_MIN]
        others = [m for m in result.unstable if m.disc_participation < DISC_PARTICIPATION_MIN]
        measured = sorted({round(f) for f in tones.get((r.run_id, r.step_index), [])})
        rows.append(
            [
                str(r.step_index),
                f'{p:.2f}',
                f'{v:.1f}',
                f'{t:.1f}' if math.isfinite(t) else 'not recorded',
                ', '.join(f'{f:d}' for f in measured) or 'silent',
                ', '.join(f'{m.frequency_hz:.0f} ({m.real_part_per_s:+.0f}/s)' for m in disc) or 'none',
                ', '.join(f'{m.frequency_hz:.0f} {m.label}' for m in others) or 'none',
            ]
        )
    return rows


def append_cea_section(report: Path, analysis: Path, matrix: str, level: int = 2) -> None:
    """Append the baseline CEA prediction next to the measurement, per brake application."""
    h = '#' * level
    lines = [f'\n{h} CEA prediction per brake application (matrix {matrix})\n']
    try:
        runs, events = read_tables(analysis)
        unreadable = ''
    except DetectorError as exc:  # the report says why instead of losing the rest of it
        runs, events, unreadable = [], [], str(exc)
    if unreadable:
        lines.append(f'The analysis tables cannot be read: {unreadable}\n')
    elif importlib.util.find_spec('cea_predictor.engine') is None:
        lines.append('The CEA engine (`cea_predictor.engine`) is not installed: no prediction.\n')
    elif not runs:
        lines.append(f'No runs.csv in {analysis}: no brake applications to predict.\n')
    else:
        try:
            rows = cea_rows(runs, events)
        except Exception as exc:  # the report says why instead of losing the rest of it
            lines.append(f'The CEA prediction failed: {exc}\n')
        else:
            lines.append(
                "Baseline CEA (thesis model, mu 0.4, no unmodelled effects) at each application's "
                'measured operating point. Disc modes (disc participation >= '
                f'{DISC_PARTICIPATION_MIN:g}) are the ones that radiate; other unstable modes '
                '(clip modes) radiate little and are listed apart.\n'
            )
            lines.append(
                '| step | pressure [bar] | speed [rpm] | disc [degC] | measured squeal [Hz] | '
                'CEA unstable disc modes [Hz] (growth) | other unstable modes [Hz] |'
            )
            lines.append('|---|---|---|---|---|---|---|')
            lines.extend('| ' + ' | '.join(row) + ' |' for row in rows)
            lines.append('')
    with report.open('a') as f:
        f.write('\n'.join(lines) + '\n')


def write_html(analysis: Path) -> Path | None:
    """report.html of the analysis folder written again, with the sections appended to its Markdown report."""
    from squeal_detector.errors import DetectorError
    from squeal_detector.offline.html_report import write_html_report

    try:
        return write_html_report(analysis)
    except DetectorError as exc:  # the Markdown report stands; say why the HTML one does not
        print(f'report.html not written: {exc}')
        return None


def append_gap_section(report: Path, analysis: Path, level: int = 2) -> None:
    """Append the sim-to-real gap diagnosis (gap_diagnosis) of the analysed campaign."""
    h = '#' * level
    if importlib.util.find_spec('gap_diagnosis.report.diagnosis_report') is None:
        with report.open('a') as f:
            f.write(f'\n{h} Sim-to-real gap\n\nThe gap diagnosis (`gap_diagnosis`) is not installed.\n')
        return
    from gap_diagnosis.report.diagnosis_report import write_section

    try:
        write_section(report, [analysis], analysis / 'gap', level=level)
    except Exception as exc:  # the report says why instead of losing the rest of it
        with report.open('a') as f:
            f.write(f'\n{h} Sim-to-real gap\n\nThe gap diagnosis could not run on this campaign: {exc}\n')
