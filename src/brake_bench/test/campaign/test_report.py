"""Tests of the demo's report sections: CEA per brake application, gap section, report discovery."""

from __future__ import annotations

import csv
import importlib.util
from pathlib import Path

import pytest

from brake_bench.campaign.report import append_cea_section, append_gap_section, find_report

RUNS = [
    'source',
    'run_id',
    'step_index',
    'start_s',
    'end_s',
    'pressure_bar',
    'speed_rpm',
    'disc_temperature_c',
    'squeal',
    'n_events',
    'max_spl_dba',
]
EVENTS = [
    'source',
    'channel',
    'start_s',
    'end_s',
    'frequency_hz',
    'peak_spl_dba',
    'peak_spl_db',
    'prominence_db',
    'harmonic_order',
    'pressure_bar',
    'speed_rpm',
    'disc_temperature_c',
    'run_id',
    'step_index',
]


def _write(path: Path, header: list[str], rows: list[list[object]]) -> None:
    with path.open('w', newline='') as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)


def _analysis(tmp_path: Path) -> Path:
    _write(
        tmp_path / 'runs.csv',
        RUNS,
        [['r', 'x', 0, 0, 8, 2.0, 80, 30, 0, 0, ''], ['r', 'x', 1, 9, 17, 4.0, 45, 31, 1, 2, 95.0]],
    )
    _write(
        tmp_path / 'events.csv',
        EVENTS,
        [
            ['r', 'audio', 10, 14, 3401.2, 95, 96, 40, 1, 4.0, 45, 31, 'x', 1],
            ['r', 'audio', 10, 14, 6802.4, 80, 81, 30, 2, 4.0, 45, 31, 'x', 1],  # harmonic: not listed as a tone
            ['r', 'audio', 11, 13, 2400.4, 85, 86, 30, 1, 4.0, 45, 31, 'x', 1],
        ],
    )
    return tmp_path


def test_find_report_prefers_the_analysis_report_and_creates_one_otherwise(tmp_path: Path) -> None:
    """An existing report.md is used; without one a report.md listing the tables is created."""
    _analysis(tmp_path)
    created = find_report(tmp_path)
    assert created == tmp_path / 'report.md'
    assert 'events.csv, runs.csv' in created.read_text()
    assert find_report(tmp_path) == created


@pytest.mark.skipif(importlib.util.find_spec('cea_predictor.engine') is None, reason='CEA engine not installed')
def test_cea_section_has_one_row_per_application_with_measured_tones(tmp_path: Path) -> None:
    """Each run becomes a row with its operating point and measured fundamentals; silent runs say so."""
    analysis = _analysis(tmp_path)
    report = find_report(analysis)
    append_cea_section(report, analysis, 'demo')
    text = report.read_text()
    assert '## CEA prediction per brake application (matrix demo)' in text
    rows = [line for line in text.splitlines() if line.startswith('| 0 ') or line.startswith('| 1 ')]
    assert len(rows) == 2
    assert rows[0].split('|')[5].strip() == 'silent'
    assert rows[1].split('|')[5].strip() == '2400, 3401'
    assert rows[1].split('|')[2].strip() == '4.00' and rows[1].split('|')[3].strip() == '45.0'


def test_cea_section_without_runs_says_so(tmp_path: Path) -> None:
    """No runs.csv: the section explains instead of failing."""
    report = tmp_path / 'report.md'
    report.write_text('# r\n')
    append_cea_section(report, tmp_path, 'demo')
    text = report.read_text()
    assert 'no brake applications' in text or 'not installed' in text


def test_gap_section_is_appended(tmp_path: Path) -> None:
    """The gap section is appended (or says why it could not run)."""
    analysis = _analysis(tmp_path)
    report = find_report(analysis)
    before = report.read_text()
    append_gap_section(report, analysis)
    after = report.read_text()
    assert after.startswith(before)
    assert 'gap' in after[len(before) :].lower()


def test_cea_section_names_a_damaged_runs_csv_instead_of_guessing(tmp_path: Path) -> None:
    """runs.csv is read by the detector's one strict reader: a non-numeric pressure is named, not taken as NaN."""
    analysis = _analysis(tmp_path)
    text = (analysis / 'runs.csv').read_text().splitlines()
    cells = text[1].split(',')
    cells[5] = 'four'
    (analysis / 'runs.csv').write_text('\n'.join([text[0], ','.join(cells), *text[2:]]) + '\n')
    report = find_report(analysis)
    append_cea_section(report, analysis, 'demo')
    section = report.read_text()
    assert 'The analysis tables cannot be read: ' in section
    assert "runs.csv' line 2: field 'pressure_bar' = 'four' is not a number" in section
