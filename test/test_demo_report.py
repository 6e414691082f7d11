"""`brake-bench demo` end to end: the self-contained report.html and the event operating points.

One run of the demo matrix on the simulated bench (whole graph, real DDS), analysed and reported; the tests
read report.html with html.parser and compare it with runs.csv and events.csv.
"""

from __future__ import annotations

import csv
import math
import subprocess
import sys
from collections import Counter, defaultdict
from html.parser import HTMLParser
from pathlib import Path

import pytest

pytestmark = pytest.mark.dds

THIRD_OCTAVE_EDGES = {  # nominal band centre -> (lower, upper) edge [Hz], IEC 61260 base-10
    c: (1000 * 10 ** ((n - 0.5) / 10), 1000 * 10 ** ((n + 0.5) / 10))
    for c, n in zip(
        (1250, 1600, 2000, 2500, 3150, 4000, 5000, 6300, 8000, 10000, 12500, 16000), range(1, 13), strict=True
    )
}


class Page(HTMLParser):
    """Tables (cells with their attributes), images and headings of an HTML page."""

    def __init__(self) -> None:
        super().__init__()
        self.tables: dict[str, list[list[tuple[dict[str, str], str]]]] = {}
        self.images: list[str] = []
        self.headings: list[str] = []
        self._table: str | None = None
        self._cell: dict[str, str] | None = None
        self._text: list[str] = []
        self._heading = False

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        """Open a table, row, cell or heading; collect images."""
        a = {k: v or '' for k, v in attrs}
        if tag == 'table':
            self._table = a.get('id') or a.get('class', '') or f'table{len(self.tables)}'
            self.tables[self._table] = []
        elif tag == 'tr' and self._table is not None:
            self.tables[self._table].append([])
        elif tag in ('td', 'th') and self._table is not None:
            self._cell, self._text = a, []
        elif tag == 'img':
            self.images.append(a.get('src', ''))
        elif tag in ('h2', 'h3'):
            self._heading, self._text = True, []

    def handle_endtag(self, tag: str) -> None:
        """Close a cell (with its text), table or heading."""
        if tag in ('td', 'th') and self._cell is not None and self._table is not None:
            self.tables[self._table][-1].append((self._cell, ' '.join(''.join(self._text).split())))
            self._cell = None
        elif tag == 'table':
            self._table = None
        elif tag in ('h2', 'h3') and self._heading:
            self.headings.append(''.join(self._text).strip())
            self._heading = False

    def handle_data(self, data: str) -> None:
        """Text of the open cell or heading."""
        self._text.append(data)


@pytest.fixture(scope='module')
def demo(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The analysis folder of one demo run (its own process, on this session's DDS domain)."""
    out = tmp_path_factory.mktemp('demo') / 'out'
    done = subprocess.run(
        [sys.executable, '-m', 'brake_bench.cli', 'demo', '--out', str(out)],  # the default rate: 2x
        capture_output=True,
        text=True,
        timeout=900,
        check=False,
    )
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    return out / 'analysis'


def _rows(path: Path) -> list[dict[str, str]]:
    with path.open(newline='') as f:
        return list(csv.DictReader(f))


def _page(analysis: Path) -> Page:
    page = Page()
    page.feed((analysis / 'report.html').read_text())
    return page


def test_event_pressures_are_their_holds_setpoints(demo: Path) -> None:
    """Every squeal's pressure lies within 0.1 bar of its application's setpoint (the peak's may not)."""
    runs = {r['step_index']: r for r in _rows(demo / 'runs.csv')}
    events = [e for e in _rows(demo / 'events.csv') if e['step_index']]  # an event between applications has none
    assert len(events) >= 3
    for e in events:
        setpoint = float(runs[e['step_index']]['pressure_setpoint_bar'])
        assert abs(float(e['pressure_bar']) - setpoint) <= 0.1, e
        assert e['pressure_at_peak_bar']  # the instantaneous value at the peak is kept


def test_report_html_has_the_header_and_every_image_embedded(demo: Path) -> None:
    """The test header names the matrix, bench, model and revision; all images are data URIs, none a file link."""
    page = _page(demo)
    header = {cells[0][1]: cells[1][1] for cells in page.tables['header']}
    assert header['test matrix'] == 'demo'
    assert header['bench configuration'].endswith('bench.yaml')
    assert header['brake / model file'].endswith('.yaml')
    assert header['software revision'] not in ('', 'not recorded')
    assert header['recorded (UTC)'][:2] == '20'
    assert len(page.images) >= 4 + 1 + 4  # campaign views, an overview, a thumbnail per application
    assert all(src.startswith('data:image/png;base64,') for src in page.images)
    assert any(h.startswith('CEA prediction') for h in page.headings)
    assert any(h.startswith('Sim-to-real gap') for h in page.headings)


def test_band_level_matrix_counts_the_demo_applications(demo: Path) -> None:
    """Per band and level class: the applications whose loudest >= 70 dB(A) squeal in the band is in the class."""
    expected: Counter[tuple[int, int]] = Counter()
    loudest: dict[tuple[str, int], float] = defaultdict(lambda: -math.inf)
    for e in _rows(demo / 'events.csv'):
        f, level = float(e['frequency_hz']), float(e['peak_spl_dba'])
        if e['harmonic_order'] != '1' or level < 70.0 or not e['step_index']:
            continue  # J2521 counts applications: an event between them belongs to none
        band = next(c for c, (lo, hi) in THIRD_OCTAVE_EDGES.items() if lo <= f < hi)
        loudest[(e['step_index'], band)] = max(loudest[(e['step_index'], band)], level)
    for (_, band), level in loudest.items():
        expected[(band, min(3, int((level - 70.0) // 10)))] += 1
    table = _page(demo).tables['band-level-matrix']
    got = Counter()
    for cells in table[1:]:
        band = int(cells[0][1])
        for k, (attrs, _) in enumerate(cells[1:]):
            if int(attrs['data-count']):
                got[(band, k)] += int(attrs['data-count'])
    assert len(table) == 1 + 12
    assert got == expected
    assert sum(expected.values()) >= 3


def _matrix(page: Page, table_id: str) -> dict[tuple[str, str], tuple[int, int]]:
    rows = page.tables[table_id]
    columns = [attrs['data-level'] for attrs, _ in rows[0][1:]]
    out = {}
    for cells in rows[1:]:
        level = cells[0][1]
        for col, (attrs, _) in zip(columns, cells[1:], strict=True):
            out[(level, col)] = (int(attrs['data-applications']), int(attrs['data-squeal']))
    return out


def test_squeal_matrices_count_the_demo_applications(demo: Path) -> None:
    """Pressure x speed: one application per demo step in its setpoint cell; pressure x temperature: same rows."""
    runs = _rows(demo / 'runs.csv')
    assert len(runs) == 4
    page = _page(demo)
    ps = _matrix(page, 'matrix-pressure-speed')
    expected: Counter[tuple[float, float]] = Counter()
    squeal: Counter[tuple[float, float]] = Counter()
    for r in runs:
        key = (float(r['pressure_setpoint_bar']), float(r['speed_setpoint_rpm']))
        expected[key] += 1
        squeal[key] += int(r['squeal'] == '1' and float(r['max_spl_dba'] or 0) >= 70.0)
    got = {(float(p), float(v)): n for (p, v), n in ps.items() if n[0]}
    assert got == {k: (expected[k], squeal[k]) for k in expected}
    pt = _matrix(page, 'matrix-pressure-disc-temperature')
    per_row: Counter[float] = Counter()
    for (p, _), (n, _) in pt.items():
        per_row[float(p)] += n
    assert per_row == Counter({p: sum(n for (pp, _), n in expected.items() if pp == p) for p, _ in expected})
    assert sum(s for _, s in pt.values()) == sum(squeal.values())
