"""The campaign dataset: appended by analyze, re-runs skip what it holds, filters, and the notebook API."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest

from brake_bench import dataset
from brake_bench.cli import main
from brake_bench.dataset.schema import TABLES
from brake_bench.errors import BenchError
from brake_bench.testing.simulated_recordings import write_simulated_recording
from squeal_detector.offline.tables import EVENT_COLUMNS, RUN_COLUMNS


@pytest.fixture(scope='module')
def recordings(tmp_path_factory: pytest.TempPathFactory) -> list[Path]:
    root = tmp_path_factory.mktemp('recs')
    paths = []
    for seed in range(4):
        path = root / f'rec{seed}'
        write_simulated_recording(path, seed, duration_s=4.0, applications=2, matrix='j2521')
        paths.append(path)
    return paths


def _analyze(*argv: str) -> int:
    return main(['analyze', *argv, '--quiet', '--no-plots', '--workers', '1'])


def test_tables_carry_the_analysis_columns() -> None:
    assert TABLES['applications'][: len(RUN_COLUMNS)] == RUN_COLUMNS
    assert TABLES['events'][: len(EVENT_COLUMNS)] == EVENT_COLUMNS


def test_dataset_holds_what_the_csv_tables_hold(recordings: list[Path], tmp_path: Path) -> None:
    data, out = tmp_path / 'data', tmp_path / 'out'
    assert _analyze(*map(str, recordings), '--dataset', str(data), '--out', str(out), '--date', '2026-12-14') == 0
    apps = dataset.applications(data)
    with (out / 'runs.csv').open() as f:
        runs = list(csv.DictReader(f))
    assert len(apps) == len(runs) == 8
    assert list(apps['source']) == [r['source'] for r in runs]
    assert set(apps['campaign']) == {'j2521'}  # the recorded matrix name
    assert set(apps['date']) == {'2026-12-14'}
    for (_, a), r in zip(apps.iterrows(), runs, strict=True):
        assert a['pressure_bar'] == pytest.approx(float(r['pressure_bar']), abs=5e-4)
        assert bool(a['squeal']) == (r['squeal'] == '1')
        assert [round(f, 1) for f in a['squeal_frequencies_hz']] == [
            float(x) for x in r['squeal_frequencies_hz'].split(';') if x
        ]
    ev = dataset.events(data)
    with (out / 'events.csv').open() as f:
        csv_events = list(csv.DictReader(f))
    sound = ev[ev['kind'] == 'sound']
    assert len(sound) == len(csv_events) > 0
    assert sorted(round(x, 2) for x in sound['frequency_hz']) == sorted(float(e['frequency_hz']) for e in csv_events)
    recs = dataset.recordings(data)
    assert list(recs['source']) == [p.name for p in recordings]
    assert recs['recording_hash'].str.len().eq(64).all()
    assert recs['recording_hash'].nunique() == 4


def test_rerun_analyses_only_new_recordings(recordings: list[Path], tmp_path: Path) -> None:
    data = tmp_path / 'data'
    assert _analyze(*map(str, recordings[:2]), '--dataset', str(data)) == 0
    parts = {p: p.stat().st_mtime_ns for p in data.rglob('*.parquet')}
    assert _analyze(*map(str, recordings), '--dataset', str(data)) == 0
    assert len(dataset.recordings(data)) == 4
    assert {p: p.stat().st_mtime_ns for p in parts} == parts  # the first two were not written again
    # other settings are another analysis: analysed again, kept beside the first
    assert _analyze(str(recordings[0]), '--dataset', str(data), '--channels', 'audio') == 0
    recs = dataset.recordings(data)
    assert len(recs) == 5
    assert recs['settings_hash'].nunique() == 2


def test_filters_by_campaign_date_and_pad_set(recordings: list[Path], tmp_path: Path) -> None:
    data = tmp_path / 'data'
    a, b, c, d = map(str, recordings)
    assert _analyze(a, b, '--dataset', str(data), '--campaign', 'c1', '--date', '2026-12-01') == 0
    assert _analyze(c, '--dataset', str(data), '--campaign', 'c1', '--date', '2026-12-09', '--pad-set', 'B') == 0
    assert _analyze(d, '--dataset', str(data), '--campaign', 'c2', '--date', '2026-12-09', '--pad-set', 'B') == 0
    assert len(dataset.applications(data)) == 8
    assert len(dataset.applications(data, campaign='c1')) == 6
    assert len(dataset.applications(data, campaign=['c1', 'c2'], pad_set='B')) == 4
    assert len(dataset.applications(data, date='2026-12-09')) == 4
    assert len(dataset.applications(data, date=('2026-11-30', '2026-12-08'))) == 4
    assert dataset.applications(data, campaign='c3').empty
    assert set(dataset.events(data, pad_set='B')['source']) <= {'rec2', 'rec3'}
    assert (data / 'applications' / 'campaign=c2' / 'date=2026-12-09').is_dir()


def test_signals_come_back_with_their_time_base(recordings: list[Path], tmp_path: Path) -> None:
    data = tmp_path / 'data'
    assert _analyze(str(recordings[1]), '--dataset', str(data)) == 0
    sig = dataset.signals(data, 'rec1')['audio']
    assert sig.unit == 'Pa'
    assert sig.sample_rate_hz == 20000.0
    assert len(sig.values) == len(sig.times_s) == 80000
    assert sig.times_s[0] == pytest.approx(500.0)  # the recording's own time base (its first stamp)
    assert np.allclose(np.diff(sig.times_s), 1 / 20000.0, atol=1e-6)
    rms = math.sqrt(float(np.mean(sig.values**2)))
    assert 20 * math.log10(rms / 20e-6) > 70.0  # a squeal in it
    with pytest.raises(BenchError, match='no recording'):
        dataset.signals(data, 'nope')


def test_bad_dataset_inputs_are_one_line_errors(tmp_path: Path, recordings: list[Path]) -> None:
    with pytest.raises(BenchError, match='not a campaign dataset'):
        dataset.applications(tmp_path)
    assert _analyze(str(recordings[0]), '--dataset', str(tmp_path / 'd'), '--campaign', 'a b') == 2
    assert _analyze(str(recordings[0]), '--dataset', str(tmp_path / 'd'), '--date', '2026-13-01') == 2


def test_gap_diagnose_reads_a_dataset_filtered(recordings: list[Path], tmp_path: Path) -> None:
    data, out = tmp_path / 'data', tmp_path / 'out'
    a, b, c, d = map(str, recordings)
    assert _analyze(a, b, c, '--dataset', str(data), '--campaign', 'c1', '--out', str(out)) == 0
    assert _analyze(d, '--dataset', str(data), '--campaign', 'c2', '--pad-set', 'B') == 0
    small = ['--candidates', 'pad_compressibility,material_damping', '--grid-size', '3', '--bootstrap', '20']
    docs = {}
    for name, measured in (('csv', [str(out)]), ('dataset', [str(data), '--campaign', 'c1'])):
        argv = ['gap', 'diagnose', '--measured', *measured, '--out', str(tmp_path / name), *small]
        assert main([*argv, '--no-forward', '--quiet']) == 0
        docs[name] = json.loads((tmp_path / name / 'gap.json').read_text())
    csv_doc, data_doc = docs['csv'], docs['dataset']
    assert data_doc['campaign']['n_runs'] == csv_doc['campaign']['n_runs'] == 6  # c1 only: 3 recordings x 2
    assert data_doc['campaign']['n_squeal_runs'] == csv_doc['campaign']['n_squeal_runs']
    numbers = {k: v for k, v in csv_doc['baseline'].items() if isinstance(v, float)}
    assert numbers  # the baseline's F1, errors and score
    assert {k: data_doc['baseline'][k] for k in numbers} == pytest.approx(numbers, rel=1e-3)
    assert data_doc['decision']['identified'] == csv_doc['decision']['identified']
    argv = ['gap', 'diagnose', '--measured', str(data), '--campaign', 'c3', '--out', str(tmp_path / 'none')]
    assert main([*argv, *small, '--quiet']) == 2  # nothing matches: one line naming the filter
