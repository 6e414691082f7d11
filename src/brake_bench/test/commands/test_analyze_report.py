"""`brake-bench analyze` writes report.html: header, band x level matrix, the two squeal matrices, images embedded."""

from __future__ import annotations

import csv
from html.parser import HTMLParser
from pathlib import Path

from brake_bench.cli import main
from brake_bench.testing.recordings import Application, write_campaign_bag

APPS = [
    Application(0.0, 4.0, 3.8, 45.0, [(3400.0, 88.0, 1.0, 3.5)]),
    Application(4.0, 7.0, 2.0, 80.0),
    Application(7.0, 11.0, 4.0, 80.0, [(3420.0, 95.0, 7.8, 10.2)]),
    Application(11.0, 15.0, 3.8, 45.0, [(2450.0, 81.0, 11.8, 14.0)]),
]


class Tables(HTMLParser):
    """Each table's rows as lists of (cell attributes, cell text), and every image source."""

    def __init__(self) -> None:
        super().__init__()
        self.tables: dict[str, list[list[tuple[dict[str, str], str]]]] = {}
        self.images: list[str] = []
        self._table: str | None = None
        self._cell: dict[str, str] | None = None
        self._text: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        """Open a table, row or cell; collect images."""
        a = {k: v or '' for k, v in attrs}
        if tag == 'table':
            self._table = a.get('id') or a.get('class') or f'table{len(self.tables)}'
            self.tables[self._table] = []
        elif tag == 'tr' and self._table is not None:
            self.tables[self._table].append([])
        elif tag in ('td', 'th') and self._table is not None:
            self._cell, self._text = a, []
        elif tag == 'img':
            self.images.append(a.get('src', ''))

    def handle_endtag(self, tag: str) -> None:
        """Close a cell (with its text) or a table."""
        if tag in ('td', 'th') and self._cell is not None and self._table is not None:
            self.tables[self._table][-1].append((self._cell, ' '.join(''.join(self._text).split())))
            self._cell = None
        elif tag == 'table':
            self._table = None

    def handle_data(self, data: str) -> None:
        """Text of the open cell."""
        self._text.append(data)


def _cells(rows: list[list[tuple[dict[str, str], str]]]) -> dict[tuple[float, str], tuple[int, int]]:
    columns = [attrs['data-level'] for attrs, _ in rows[0][1:]]
    return {
        (float(cells[0][1]), column): (int(attrs['data-applications']), int(attrs['data-squeal']))
        for cells in rows[1:]
        for column, (attrs, _) in zip(columns, cells[1:], strict=True)
    }


def test_analyze_writes_a_self_contained_report_html(tmp_path: Path) -> None:
    """The header names the recording; the matrices count its 4 applications where their setpoints put them."""
    bag, out = tmp_path / 'campaign', tmp_path / 'analysis'
    write_campaign_bag(bag, APPS)
    assert main(['analyze', str(bag), '--out', str(out), '--quiet']) == 0
    with (out / 'runs.csv').open(newline='') as f:
        runs = list(csv.DictReader(f))
    assert [r['squeal'] for r in runs] == ['1', '0', '1', '1']
    page = Tables()
    page.feed((out / 'report.html').read_text())
    header = {cells[0][1]: cells[1][1] for cells in page.tables['header']}
    assert header['test matrix'] == 'synthetic'
    assert header['brake / model file'].endswith('.yaml')
    assert header['software revision'] not in ('', 'not recorded')
    band_level = page.tables['band-level-matrix']
    counts = {
        (int(cells[0][1]), k): int(attrs['data-count'])
        for cells in band_level[1:]
        for k, (attrs, _) in enumerate(cells[1:])
        if int(attrs['data-count'])
    }
    assert counts == {(3150, 1): 1, (3150, 2): 1, (2500, 1): 1}  # 88 and 95 dB(A) near 3.4 kHz, 81 at 2.45 kHz
    speed = {k: v for k, v in _cells(page.tables['matrix-pressure-speed']).items() if v[0]}
    assert {(p, float(v)): n for (p, v), n in speed.items()} == {
        (3.8, 45.0): (2, 2),
        (2.0, 80.0): (1, 0),
        (4.0, 80.0): (1, 1),
    }
    temperature = _cells(page.tables['matrix-pressure-disc-temperature'])
    assert sum(n for n, _ in temperature.values()) == 4 and sum(s for _, s in temperature.values()) == 3
    assert page.images and all(src.startswith('data:image/png;base64,') for src in page.images)
