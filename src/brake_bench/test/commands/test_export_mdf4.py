"""MDF4 round trip: a recording exported with --mdf4, read back with asammdf, analysed: the bag's events."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

from brake_bench.bag import read_messages
from brake_bench.cli import main
from brake_bench.testing.plant_bag import Application, write_plant_recording

PROCEDURE = [Application(3.9, 50.0), Application(2.0, 50.0), Application(3.9, 50.0, stopped=True)]
COMPARED = ('channel', 'start_s', 'end_s', 'frequency_hz', 'peak_spl_dba', 'harmonic_order', 'run_id', 'step_index')


def _rows(path: Path) -> list[dict[str, str]]:
    with path.open(newline='') as f:
        return list(csv.DictReader(f))


def test_mdf4_round_trip_gives_the_bags_events(tmp_path: Path) -> None:
    """Asammdf reads every sample in Pa at its times; analysing the MDF4 gives the bag's events and runs."""
    from asammdf import MDF

    bag = tmp_path / 'campaign'
    write_plant_recording(bag, PROCEDURE, with_status=True)
    mf4 = tmp_path / 'campaign.mf4'
    assert main(['export', str(bag), '--mdf4', str(mf4)]) == 0

    chunks = [m.msg for m in read_messages(bag, ['/bench/audio'])]
    samples = np.concatenate([np.asarray(c.data, dtype=np.float32) for c in chunks])
    with MDF(mf4) as mdf:  # the independent reader
        assert mdf.version == '4.10'
        audio = mdf.get('audio')
        assert audio.unit == 'Pa'
        np.testing.assert_array_equal(audio.samples, samples)
        t0 = chunks[0].header.stamp.sec + chunks[0].header.stamp.nanosec * 1e-9
        start = mdf.header.start_time.timestamp()
        assert start + audio.timestamps[0] == pytest.approx(t0, abs=1e-6)
        assert np.diff(audio.timestamps) == pytest.approx(np.full(len(samples) - 1, 1 / 20000.0), abs=1e-7)
        assert mdf.get('pressure_bar').unit == 'bar'
        assert len(mdf.attachments) == 1  # the controller's steps

    out_bag, out_mdf = tmp_path / 'from_bag', tmp_path / 'from_mdf4'
    assert main(['analyze', str(bag), '--out', str(out_bag), '--quiet', '--no-plots']) == 0
    assert main(['analyze', str(mf4), '--out', str(out_mdf), '--quiet', '--no-plots']) == 0
    bag_events, mdf_events = _rows(out_bag / 'events.csv'), _rows(out_mdf / 'events.csv')
    assert len(bag_events) >= 2
    assert [[e[k] for k in COMPARED] for e in mdf_events] == [[e[k] for k in COMPARED] for e in bag_events]
    runs = ('run_id', 'step_index', 'squeal', 'n_events', 'pressure_bar', 'outcome')
    bag_runs, mdf_runs = _rows(out_bag / 'runs.csv'), _rows(out_mdf / 'runs.csv')
    assert [[r[k] for k in runs] for r in mdf_runs] == [[r[k] for k in runs] for r in bag_runs]
    assert bag_runs[2]['outcome'] == 'STOPPED: stop requested'


def test_export_of_no_recording_is_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A path that is no recording: one line naming it, exit 2."""
    assert main(['export', str(tmp_path / 'nope'), '--mdf4', str(tmp_path / 'x.mf4')]) == 2
    err = capsys.readouterr().err
    assert 'nope' in err
    assert 'Traceback' not in err


def test_analyze_refuses_a_foreign_mdf4_naming_it(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """An .mf4 that is no MDF4 bench file is named and skipped (exit 2: nothing analysable)."""
    bad = tmp_path / 'foreign.mf4'
    bad.write_bytes(b'not an mdf file at all')
    assert main(['analyze', str(bad), '--out', str(tmp_path / 'out'), '--quiet']) == 2
    assert 'foreign.mf4: cannot read as MDF4' in capsys.readouterr().err
