"""The thesis campaign simulated (`brake-bench sim campaign`): its report.html shows the squeal window."""

from __future__ import annotations

from html.parser import HTMLParser
from pathlib import Path

import pytest

from bench_config.paths import config_path
from brake_bench.cli import main


class MatrixCells(HTMLParser):
    """(row level, column level) -> (applications, with squeal) of the pressure x speed matrix of a page."""

    def __init__(self) -> None:
        super().__init__()
        self.cells: dict[tuple[float, float], tuple[int, int]] = {}
        self.images: list[str] = []
        self._inside = False
        self._columns: list[float] = []
        self._row: float | None = None
        self._k = 0

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        """Follow the matrix table's header, rows and cells."""
        a = {k: v or '' for k, v in attrs}
        if tag == 'img':
            self.images.append(a.get('src', ''))
        if tag == 'table':
            self._inside = a.get('id') == 'matrix-pressure-speed'
        elif self._inside and tag == 'th' and 'data-level' in a:
            self._columns.append(float(a['data-level']))
        elif self._inside and tag == 'tr' and 'data-level' in a:
            self._row, self._k = float(a['data-level']), 0
        elif self._inside and tag == 'td' and self._row is not None:
            column = self._columns[self._k]
            self.cells[(self._row, column)] = (int(a['data-applications']), int(a['data-squeal']))
            self._k += 1

    def handle_endtag(self, tag: str) -> None:
        """Leave the table."""
        if tag == 'table':
            self._inside = False


def test_thesis_campaign_report_shows_the_squeal_window(tmp_path: Path) -> None:
    """7 pressures x 9 speeds, one application each; squeal only at 3.3-4.3 bar, most of 40-60 rpm there."""
    out = tmp_path / 'sim'
    matrix = config_path('matrices', 'thesis_campaign.yaml')
    truth = config_path('sim', 'truth.yaml')
    assert main(['sim', 'campaign', '--matrix', str(matrix), '--truth', str(truth), '--out', str(out)]) == 0
    page = MatrixCells()
    page.feed((out / 'report.html').read_text())
    cells = page.cells
    assert sorted({p for p, _ in cells}) == [3.0, 3.3, 3.5, 3.8, 4.0, 4.3, 4.6]
    assert sorted({v for _, v in cells}) == [35.0, 40.0, 45.0, 50.0, 60.0, 70.0, 80.0, 85.0, 90.0]
    assert all(n == 1 for n, _ in cells.values())
    squealing = [(p, v) for (p, v), (_, s) in cells.items() if s]
    assert squealing
    assert all(3.3 <= p <= 4.3 for p, _ in squealing)
    window = [s for (p, v), (_, s) in cells.items() if 3.3 <= p <= 4.3 and 40 <= v <= 60]
    assert sum(window) / len(window) >= 0.5


@pytest.mark.parametrize('level', ['plant', 'signal'])
def test_thesis_campaign_on_the_plant_shows_the_window_in_pressure_and_speed(tmp_path: Path, level: str) -> None:
    """On the simulated plant the window shows along both axes: 3.3-4.3 bar and 40-60 rpm (thesis Figs. 5.5-5.7).

    At plant level the plant's own tones are the events; at signal level the squeal detector finds them in the
    rendered microphone signal.

    Squeal only at 3.3-4.3 bar and 40-90 rpm; nearly every cell of 3.3-4.3 bar x 40-60 rpm squeals, at most half of
    those pressures at 70-90 rpm do; more than half of the squealing applications run at 40-50 rpm.
    """
    out = tmp_path / 'plant'
    matrix = config_path('matrices', 'thesis_campaign.yaml')
    truth = config_path('sim', 'truth.yaml')
    argv = ['sim', 'campaign', '--matrix', str(matrix), '--truth', str(truth), '--level', level, '--out', str(out)]
    argv += ['--workers', '1']
    assert main(argv) == 0
    page = MatrixCells()
    page.feed((out / 'report.html').read_text())
    cells = page.cells
    assert len(cells) == 63 and all(n == 1 for n, _ in cells.values())
    squealing = [(p, v) for (p, v), (_, s) in cells.items() if s]
    assert all(3.3 <= p <= 4.3 and 40 <= v <= 90 for p, v in squealing)

    def share(pressures: tuple[float, float], speeds: tuple[float, float]) -> float:
        inside = [
            s for (p, v), (_, s) in cells.items() if pressures[0] <= p <= pressures[1] and speeds[0] <= v <= speeds[1]
        ]
        return sum(inside) / len(inside)

    assert share((3.3, 4.3), (40, 60)) >= 0.85
    assert share((3.3, 4.3), (70, 90)) <= 0.5
    assert share((3.0, 3.0), (35, 90)) == share((4.6, 4.6), (35, 90)) == share((3.0, 4.6), (35, 35)) == 0.0
    assert sum(1 for _, v in squealing if 40 <= v <= 50) > len(squealing) / 2
