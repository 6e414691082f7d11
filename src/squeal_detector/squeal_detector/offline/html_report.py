"""report.html: one self-contained page per analysis folder (images embedded), readable offline and printable.

Built from what the folder holds, so it can be written again after other tools add to it (the demo appends
the CEA prediction and the gap diagnosis to report.md; those sections come over as HTML): runs.csv, events.csv,
summary.json (the test header), the PNGs, and report.md's sections beyond the detector's own.
"""

from __future__ import annotations

import base64
import contextlib
import json
import math
import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from bench_config.text import plural
from squeal_detector.errors import DetectorError
from squeal_detector.offline.header import TestHeader
from squeal_detector.offline.matrices import (
    PRESSURE,
    SPEED,
    TEMPERATURE,
    band_level_matrix,
    squeal_matrix,
)
from squeal_detector.offline.plots import CAMPAIGN_PLOTS
from squeal_detector.offline.report import DRAWN_SECTIONS, LEAD_SECTIONS, REPORT_FILE
from squeal_detector.offline.spectrogram_plots import APPLICATION_FOLDER, DEFAULT_DB_RANGE
from squeal_detector.offline.tables import read_runs_csv, read_squeals_csv

HTML_FILE = 'report.html'
_IMAGE = re.compile(r'(<img\b[^>]*?\bsrc=")([^"]+)(")')
_IMAGE_MD = re.compile(r'^!\[[^\]]*\]\([^)]*\)\s*$', re.MULTILINE)


@dataclass(frozen=True)
class Figure:
    """An image of the report, embedded as a data URI."""

    title: str
    data_uri: str


def data_uri(path: Path) -> str:
    """A PNG (or other image) as a base64 data URI."""
    kind = {'.png': 'image/png', '.svg': 'image/svg+xml', '.jpg': 'image/jpeg'}.get(path.suffix.lower(), 'image/png')
    return f'data:{kind};base64,' + base64.b64encode(path.read_bytes()).decode('ascii')


def _figure(path: Path, title: str | None = None) -> Figure:
    return Figure(title or path.stem.replace('_', ' '), data_uri(path))


def _fmt(value: float) -> str:
    if value is None or not math.isfinite(value):
        return ''
    return f'{value:.1f}' if abs(value) >= 100 else f'{value:.2f}'


def _pct(share: float) -> str:
    return '' if share is None or not math.isfinite(share) else f'{100 * share:.0f} %'


def _level_class(lo: float, hi: float) -> str:
    return f'{lo:g}-{hi:g}' if math.isfinite(hi) else f'>= {lo:g}'


def markdown_sections(report_md: Path, skip: Sequence[str]) -> list[tuple[str, str]]:
    """(title, Markdown) of each top-level (##) section of a Markdown report whose title is not in skip."""
    if not report_md.is_file():
        return []
    sections: list[tuple[str, list[str]]] = []
    for line in report_md.read_text().splitlines():
        if line.startswith('## '):
            sections.append((line[3:].strip(), [line]))
        elif sections:
            sections[-1][1].append(line)
    return [(t, '\n'.join(body)) for t, body in sections if not any(t.startswith(s) for s in skip)]


def markdown_to_html(text: str, base: Path) -> str:
    """Markdown (tables included) to HTML, its images embedded from paths relative to base."""
    from markdown_it import MarkdownIt

    html = MarkdownIt('commonmark', {'html': False}).enable('table').render(text)

    def embed(m: re.Match[str]) -> str:
        src = m.group(2)
        path = base / src
        if src.startswith('data:') or not path.is_file():
            return m.group(0)
        return m.group(1) + data_uri(path) + m.group(3)

    return _IMAGE.sub(embed, html)


def _header(out_dir: Path) -> TestHeader:
    data: dict[str, Any] = {}
    summary = out_dir / 'summary.json'
    campaign = out_dir / 'campaign.json'
    try:
        if summary.is_file():
            data.update(json.loads(summary.read_text()).get('header', {}))
        if campaign.is_file():  # a simulated campaign (`brake-bench sim campaign`)
            meta = json.loads(campaign.read_text())
            data.setdefault('matrix', meta.get('matrix', ''))
            data.setdefault('bench', f'simulated ({meta.get("level", "event")} level, seed {meta.get("seed", 0)})')
    except (OSError, ValueError, AttributeError) as exc:
        msg = f'{out_dir}: summary.json / campaign.json unreadable: {exc}'
        raise DetectorError(msg) from None
    return TestHeader.from_dict(data)


def _db_range(out_dir: Path) -> str:
    summary = out_dir / 'summary.json'
    lo, hi = DEFAULT_DB_RANGE
    if summary.is_file():
        with contextlib.suppress(ValueError, TypeError):
            lo, hi = json.loads(summary.read_text()).get('spectrogram_db_range') or (lo, hi)
    return f'{lo:g} to {hi:g} dB (per bin, re 20 uPa for microphones)'


def write_html_report(out_dir: Path, title: str = 'Brake squeal report') -> Path:
    """Write out_dir/report.html from the folder's tables, images and report.md; returns its path."""
    from importlib.resources import files

    import jinja2

    runs = [r for r in read_runs_csv(out_dir / 'runs.csv') if not r.aborted]  # as summary.json counts them
    squeals = read_squeals_csv(out_dir / 'events.csv') if (out_dir / 'events.csv').is_file() else []
    band = band_level_matrix(runs, squeals)
    matrices = [squeal_matrix(runs, squeals, PRESSURE, SPEED), squeal_matrix(runs, squeals, PRESSURE, TEMPERATURE)]
    campaign = [_figure(out_dir / name) for name in CAMPAIGN_PLOTS if (out_dir / name).is_file()]
    overview = [_figure(p) for p in sorted(out_dir.glob('spectrogram_*.png'))]
    thumbs = [_figure(p) for p in sorted((out_dir / APPLICATION_FOLDER).glob('*.png'))]
    sections = markdown_sections(out_dir / REPORT_FILE, DRAWN_SECTIONS)
    lead = [
        markdown_to_html(_IMAGE_MD.sub('', md), out_dir)  # the spectrograms come in their own section
        for title, md in sections
        if title.startswith(LEAD_SECTIONS)
    ]
    extra = [markdown_to_html(md, out_dir) for title, md in sections if not title.startswith(LEAD_SECTIONS)]
    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(files('squeal_detector') / 'templates')),
        autoescape=jinja2.select_autoescape(['html', 'j2']),
        undefined=jinja2.StrictUndefined,
    )
    env.globals.update(fmt=_fmt, pct=_pct, plural=plural, level_class=_level_class)
    html = env.get_template('report.html.j2').render(
        title=title,
        header=_header(out_dir),
        band=band,
        matrices=matrices,
        campaign_figures=campaign,
        squeals=squeals,
        overview_figures=overview,
        thumbnails=thumbs,
        db_range=_db_range(out_dir),
        lead_sections=[jinja2.utils.markupsafe.Markup(x) for x in lead],
        extra_sections=[jinja2.utils.markupsafe.Markup(x) for x in extra],
    )
    path = out_dir / HTML_FILE
    path.write_text(html)
    return path
