"""The analysis report (report.md): sections of Markdown and images, written once and extendable after.

Other tools add their own sections to an analysis folder's report (the demo appends the CEA prediction and
the sim-to-real gap) with append_section(find_report(dir), ReportSection(...)).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from squeal_detector.errors import DetectorError
from squeal_detector.offline.analysis import RecordingAnalysis, damage_line
from squeal_detector.offline.runs import EventRow, RunRow

REPORT_FILE = 'report.md'
DRAWN_SECTIONS = ('Squeals', 'Squeal occurrence')
"""Titles (prefixes) of analysis_sections' sections that report.html draws from the tables itself."""
LEAD_SECTIONS = ('Detection settings', 'Recordings')
"""Titles (prefixes) of analysis_sections' sections that report.html shows after its header, without their images."""


@dataclass(frozen=True)
class ReportSection:
    """One section: a title, a Markdown body and images (paths relative to the report's folder)."""

    title: str
    body: str = ''
    images: Sequence[str] = field(default_factory=tuple)
    level: int = 2
    """Heading level (2 = a top section under the report title)."""


def render_section(section: ReportSection) -> str:
    """The Markdown of a section."""
    parts = [f'{"#" * section.level} {section.title}', '']
    if section.body:
        parts += [section.body.rstrip(), '']
    for image in section.images:
        parts += [f'![{Path(image).stem}]({image})', '']
    return '\n'.join(parts) + '\n'


def write_report(out_dir: Path, title: str, sections: Sequence[ReportSection], intro: str = '') -> Path:
    """Write out_dir/report.md with a title, an intro and the sections; returns its path."""
    text = f'# {title}\n\n' + (intro.rstrip() + '\n\n' if intro else '')
    text += ''.join(render_section(s) for s in sections)
    path = out_dir / REPORT_FILE
    path.write_text(text)
    return path


def append_section(report: Path, section: ReportSection) -> Path:
    """Append a section to an existing report."""
    if not report.is_file():
        msg = f'{report}: no report to append to (run `brake-bench analyze` first)'
        raise DetectorError(msg)
    with report.open('a') as f:
        f.write('\n' + render_section(section))
    return report


def find_report(out_dir: Path) -> Path:
    """The report of an analysis folder."""
    path = out_dir / REPORT_FILE
    if not path.is_file():
        msg = f'{out_dir}: no {REPORT_FILE} in it (not an analysis folder of `brake-bench analyze`)'
        raise DetectorError(msg)
    return path


def markdown_table(header: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    """A Markdown table; floats with 3 significant decimals at most, NaN/None as an empty cell."""

    def cell(v: Any) -> str:
        if v is None or (isinstance(v, float) and not math.isfinite(v)):
            return ''
        if isinstance(v, float):
            return f'{v:.1f}' if abs(v) >= 100 else f'{v:.2f}'
        return str(v).replace('|', '/')

    lines = ['| ' + ' | '.join(header) + ' |', '|' + '---|' * len(header)]
    lines += ['| ' + ' | '.join(cell(v) for v in row) + ' |' for row in rows]
    return '\n'.join(lines)


def _pct(share: float | None) -> str:
    return '' if share is None or not math.isfinite(share) else f'{100 * share:.0f} %'


def analysis_sections(
    analyses: Sequence[RecordingAnalysis],
    events: Sequence[EventRow],
    runs: Sequence[RunRow],
    summary: dict[str, Any],
    images: dict[str, list[str]],
    failures: Sequence[tuple[str, str]] = (),
) -> list[ReportSection]:
    """The detector's sections: settings, recordings, squeals, occurrence (SAE J2521 spirit), campaign views."""
    s = analyses[0].settings if analyses else None
    sections: list[ReportSection] = []
    if s is not None:
        sections.append(
            ReportSection(
                'Detection settings',
                (
                    f'STFT {s.window} window of {s.window_length_s:g} s ({1 / s.window_length_s:g} Hz bins), '
                    f'{100 * s.overlap:g} % overlap (thesis 5.2.2). A squeal is a tone of at least '
                    f'{s.onset_level_dba:g} dB(A) (IEC 61672 A-weighting, SPL re 20 uPa) between '
                    f'{s.squeal_f_min_hz:g} and {s.squeal_f_max_hz:g} Hz (SAE J2521, clipped to Nyquist), lasting '
                    f'at least {s.min_duration_s:g} s, ended when it falls {s.hysteresis_db:g} dB below the onset '
                    'level. Harmonics (2x, 3x ...) are labelled, not counted as squeals. A tone is confirmed when '
                    'microphone and accelerometer agree within '
                    f'{100 * s.confirm_tolerance:g} %.'
                ),
            )
        )
    rows = []
    for a in analyses:
        rec: dict[str, Any] = next((r for r in summary['recordings'] if r['source'] == a.source), {})
        chans = ', '.join(
            f'{n} ({st.sample_rate_hz / 1000:g} kHz'
            + (f', {st.gaps} gaps' if st.gaps else '')
            + (f', {st.nan_frames} NaN frames' if st.nan_frames else '')
            + (f', {st.clipped_frames} clipped frames' if st.clipped_frames else '')
            + ')'
            for n, st in a.channels.items()
        )
        rows.append(
            [
                a.source,
                a.duration_s,
                chans,
                rec.get('squeals', 0),
                rec.get('harmonics', 0),
                rec.get('applications', 0),
                rec.get('applications_with_squeal', 0),
            ]
        )
    body = markdown_table(
        ['recording', 'duration [s]', 'channels', 'squeals', 'harmonics', 'brake applications', 'with squeal'], rows
    )
    if failures:
        body += '\n\nNot analysed:\n\n' + '\n'.join(f'- `{name}`: {err}' for name, err in failures)
    damage = [(a, d) for a in analyses for d in a.damage]
    if damage:
        body += '\n\nDamaged data (its spans are gaps, not analysed; the intact rest is):\n\n' + '\n'.join(
            f'- `{a.source}`: {damage_line(d, a.t0_s)}' for a, d in damage
        )
    sections.append(ReportSection('Recordings', body, images.get('spectrograms', [])))
    harmonics: dict[str, list[EventRow]] = {}  # per recording: a squeal's harmonics are sought in its own only
    for h in events:
        if not h.event.is_squeal:
            harmonics.setdefault(h.source, []).append(h)
    sq_rows = [
        [
            r.source,
            r.run_id,
            '' if r.step_index < 0 else r.step_index,
            r.start_s,
            r.end_s,
            r.event.frequency_hz,
            r.event.peak_spl_dba,
            r.event.prominence_db,
            'yes' if r.event.confirmed else '',
            r.point.pressure_bar,
            r.point.speed_rpm,
            r.point.disc_temperature_c,
            len(
                [
                    h
                    for h in harmonics.get(r.source, ())
                    if abs(h.event.fundamental_hz - r.event.frequency_hz) <= 0.01 * r.event.frequency_hz
                    and h.start_s < r.end_s
                    and h.end_s > r.start_s
                ]
            ),
        ]
        for r in events
        if r.event.is_squeal and math.isfinite(r.event.peak_spl_dba)
    ]
    body = (
        markdown_table(
            [
                'recording',
                'run',
                'step',
                'start [s]',
                'end [s]',
                'frequency [Hz]',
                'peak [dB(A)]',
                'prominence [dB]',
                'confirmed',
                'pressure [bar]',
                'speed [rpm]',
                'disc [degC]',
                'harmonics',
            ],
            sq_rows,
        )
        if sq_rows
        else 'No squeal found.'
    )
    sections.append(
        ReportSection(
            'Squeals',
            body + '\n\nAll events, harmonics included: `events.csv`; accelerometer events: `vibration_events.csv`.',
        )
    )
    occ = summary['occurrence']
    body = (
        f'{occ["applications_with_squeal"]} of {occ["applications"]} brake applications squealed '
        f'({_pct(occ["share_with_squeal"])}); one row per application in `runs.csv`.\n\n'
    )
    if occ.get('aborted'):
        body += (
            f'{len(occ["aborted"])} aborted applications (STOPPED, FAULT, cut short) are '
            + ('counted' if occ.get('aborted_included') else 'left out')
            + ': '
            + '; '.join(f'{a["source"]} {a["run_id"]}/{a["step_index"]} {a["outcome"]}' for a in occ['aborted'])
            + '.\n\n'
        )
    bands = [
        [b['band_centre_hz'], b['applications_with_squeal'], _pct(b['share'])]
        for b in occ['by_band']
        if b['applications_with_squeal']
    ]
    if bands:
        body += 'By one-third-octave band:\n\n' + markdown_table(['band [Hz]', 'applications', 'share'], bands)
        body += '\n\n'
    levels = [
        [
            f'{c["level_dba"][0]:g}-{c["level_dba"][1]:g}' if c['level_dba'][1] else f'>= {c["level_dba"][0]:g}',
            c['applications'],
            _pct(c['share']),
        ]
        for c in occ['by_level']
    ]
    body += 'By loudest squeal [dB(A)]:\n\n' + markdown_table(['level [dB(A)]', 'applications', 'share'], levels)
    for key, label in (
        ('by_pressure', 'pressure [bar]'),
        ('by_speed', 'speed [rpm]'),
        ('by_temperature', 'disc temperature [degC]'),
    ):
        cond = [
            [
                f'{c["setpoint"]:g} (setpoint)' if 'setpoint' in c else f'{c["range"][0]:g}-{c["range"][1]:g}',
                c['applications'],
                c['applications_with_squeal'],
                _pct(c['share']),
            ]
            for c in occ[key]
        ]
        if cond:
            body += f'\n\nBy {label}:\n\n' + markdown_table([label, 'applications', 'with squeal', 'share'], cond)
    sections.append(ReportSection('Squeal occurrence (SAE J2521 spirit)', body, images.get('campaign', [])))
    return sections
