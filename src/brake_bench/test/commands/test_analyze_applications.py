"""Brake applications of recordings no controller drove: segmented from the pressure trace; aborted ones apart."""

from __future__ import annotations

import csv
import itertools
import json
from pathlib import Path

import pytest

from brake_bench.cli import main
from brake_bench.testing.plant_bag import Application, write_plant_recording

# 3.9 bar at 50 rpm squeals on the default plant in 10 of 10 applications, 2.0 bar never (docs/drivers.md).
PROCEDURE = [Application(3.9, 50.0), Application(2.0, 50.0), Application(3.9, 50.0), Application(3.9, 50.0)]


def _rows(path: Path) -> list[dict[str, str]]:
    with path.open(newline='') as f:
        return list(csv.DictReader(f))


def _analyze(bag: Path, out: Path) -> tuple[list[dict[str, str]], dict]:
    assert main(['analyze', str(bag), '--out', str(out), '--quiet', '--no-plots']) == 0
    return _rows(out / 'runs.csv'), json.loads((out / 'summary.json').read_text())


def test_four_applications_without_controller_steps(tmp_path: Path) -> None:
    """A 4-application recording without /bench/status gives 4 applications, 3 of 4 squealing."""
    bag = tmp_path / 'procedure'
    truth = write_plant_recording(bag, PROCEDURE)
    assert truth == [True, False, True, True]
    runs, summary = _analyze(bag, tmp_path / 'analysis')
    assert [(r['run_id'], r['step_index'], r['squeal'], r['outcome']) for r in runs] == [
        ('pressure', '0', '1', ''),
        ('pressure', '1', '0', ''),
        ('pressure', '2', '1', ''),
        ('pressure', '3', '1', ''),
    ]
    # the median over samples above half the peak: a 3 s hold with its ~0.5 s rise and fall reads ~0.1 bar low
    assert [float(r['pressure_bar']) for r in runs] == pytest.approx([3.9, 2.0, 3.9, 3.9], abs=0.15)
    # each application: 1.0 s idle + 1.5 s speed settling before the first, 4.5 s between holds
    starts = [float(r['start_s']) for r in runs]
    assert starts[0] == pytest.approx(2.5, abs=0.2)
    assert [b - a for a, b in itertools.pairwise(starts)] == pytest.approx([6.0] * 3, abs=0.1)
    occ = summary['occurrence']
    assert (occ['applications'], occ['applications_with_squeal']) == (4, 3)
    assert occ['share_with_squeal'] == pytest.approx(0.75)
    assert occ['aborted'] == []
    events = _rows(tmp_path / 'analysis' / 'events.csv')
    fundamentals = [e for e in events if e['harmonic_order'] == '1']
    assert {e['step_index'] for e in fundamentals} == {'0', '2', '3'}


def test_application_cut_short_is_listed_apart(tmp_path: Path) -> None:
    """Without steps, an application released after 0.8 s of a 3 s procedure is CUT_SHORT and not counted."""
    procedure = [*PROCEDURE[:3], Application(3.9, 50.0, hold_s=0.8)]
    bag = tmp_path / 'procedure'
    write_plant_recording(bag, procedure)
    runs, summary = _analyze(bag, tmp_path / 'analysis')
    assert len(runs) == 4
    assert runs[3]['outcome'].startswith('CUT_SHORT')
    assert [r['outcome'] for r in runs[:3]] == ['', '', '']
    occ = summary['occurrence']
    assert (occ['applications'], occ['applications_with_squeal']) == (3, 2)
    assert [(a['run_id'], a['step_index']) for a in occ['aborted']] == [('pressure', 3)]
    assert summary['recordings'][0]['aborted_applications'] == 1


def test_stopped_step_is_listed_apart(tmp_path: Path) -> None:
    """A controller step that ended STOPPED keeps its outcome in runs.csv and is left out of the occurrence."""
    procedure = [PROCEDURE[0], PROCEDURE[1], Application(3.9, 50.0, stopped=True)]
    bag = tmp_path / 'campaign'
    write_plant_recording(bag, procedure, with_status=True)
    runs, summary = _analyze(bag, tmp_path / 'analysis')
    assert [(r['run_id'], r['step_index']) for r in runs] == [('r1', '0'), ('r1', '1'), ('r1', '2')]
    assert runs[2]['outcome'] == 'STOPPED: stop requested'
    assert [r['outcome'] for r in runs[:2]] == ['', '']
    occ = summary['occurrence']
    assert (occ['applications'], occ['applications_with_squeal']) == (2, 1)
    (aborted,) = occ['aborted']
    assert (aborted['run_id'], aborted['step_index'], aborted['outcome']) == ('r1', 2, 'STOPPED: stop requested')
    report = (tmp_path / 'analysis' / 'report.md').read_text()
    assert '1 of 2 brake applications squealed' in report
    assert '1 aborted applications' in report


def test_applications_from_the_stop_number(tmp_path: Path) -> None:
    """With the dyno's stop number recorded, each stop is one application, numbered by the dyno."""
    bag = tmp_path / 'procedure'
    write_plant_recording(bag, PROCEDURE, with_stop_number=True)
    runs, summary = _analyze(bag, tmp_path / 'analysis')
    assert [(r['run_id'], r['step_index'], r['squeal']) for r in runs] == [
        ('stop_number', '1', '1'),
        ('stop_number', '2', '0'),
        ('stop_number', '3', '1'),
        ('stop_number', '4', '1'),
    ]
    assert (summary['occurrence']['applications'], summary['occurrence']['applications_with_squeal']) == (4, 3)
