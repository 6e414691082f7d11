"""report.html counts brake applications as summary.json does: aborted ones are left out of its matrices."""

from __future__ import annotations

import re
from pathlib import Path

from squeal_detector.offline.html_report import write_html_report
from squeal_detector.offline.runs import RunRow
from squeal_detector.offline.tables import read_runs_csv, write_runs_csv

EVENTS = (
    'source,channel,start_s,end_s,frequency_hz,peak_spl_dba,harmonic_order,run_id,step_index,confirmed\n'
    'b,audio,1,2,3400,88,1,r,0,1\n'
    'b,audio,11,12,3400,85,1,r,1,1\n'
)


def test_an_aborted_application_is_read_with_its_outcome_and_left_out_of_the_matrices(tmp_path: Path) -> None:
    """Two squealing applications at one cell, the second STOPPED with 1.5 s lost: the matrix counts one."""
    rows = [
        RunRow('b', 'r', 0, 0.0, 10.0, 4.0, 45.0, 60.0, 1, 88.0, (3400.0,), 4.0, 45.0),
        RunRow(
            'b', 'r', 1, 10.0, 20.0, 4.0, 45.0, 61.0, 1, 85.0, (3400.0,), 4.0, 45.0,
            outcome='STOPPED: operator stop', data_lost_s=1.5,
        ),
    ]  # fmt: skip
    write_runs_csv(tmp_path / 'runs.csv', rows)
    read = read_runs_csv(tmp_path / 'runs.csv')
    assert [(r.outcome, r.data_lost_s, r.aborted) for r in read] == [
        ('', 0.0, False),
        ('STOPPED: operator stop', 1.5, True),
    ]
    (tmp_path / 'events.csv').write_text(EVENTS)
    (tmp_path / 'report.md').write_text('# Brake squeal analysis\n')
    page = write_html_report(tmp_path).read_text()
    cells = re.findall(r'data-applications="(\d+)" data-squeal="(\d+)"', page)
    assert cells and set(cells) == {('1', '1')}
