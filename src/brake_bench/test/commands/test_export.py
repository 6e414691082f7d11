"""`brake-bench export --wav`: cuts of every application and event that analyse again to the same events."""

from __future__ import annotations

import csv
import io
import sys
from pathlib import Path

import pytest

from brake_bench.cli import main
from brake_bench.testing.recordings import Application, write_campaign_bag
from squeal_detector.offline.audiofile import analyze_audio_file, read_metadata

APPS = [
    Application(0.0, 4.0, 3.8, 45.0, [(3400.0, 85.0, 0.9, 3.8)]),  # dies in the release ramp
    Application(4.0, 7.0, 2.0, 80.0),
    Application(7.0, 11.0, 4.2, 80.0, [(2450.0, 80.0, 7.7, 10.2), (5130.0, 76.0, 8.1, 9.6)]),
]


@pytest.fixture(scope='module')
def campaign(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """(bag, analysis folder) of a 3-application campaign whose audio stream starts at sample 12345."""
    root = tmp_path_factory.mktemp('export')
    bag = root / 'campaign'
    write_campaign_bag(bag, APPS, first_sample_index=12345)
    assert main(['analyze', str(bag), '--out', str(root / 'analysis'), '--quiet', '--no-plots']) == 0
    return bag, root / 'analysis'


def _rows(path: Path) -> list[dict[str, str]]:
    with path.open(newline='') as f:
        return list(csv.DictReader(f))


@pytest.mark.parametrize('flac', [False, True])
def test_exported_cuts_analyse_to_the_same_events(campaign: tuple[Path, Path], tmp_path: Path, flac: bool) -> None:
    """Each event and application file gives the recording's events: frequency within 0.01 %, level 0.1 dB.

    Files are named by run, step and frequency and state their unit and sensitivity.
    """
    bag, analysis = campaign
    out = tmp_path / 'cuts'
    args = ['export', str(bag), '--wav', '--out', str(out)] + (['--flac'] if flac else [])
    assert main(args) == 0
    original = _rows(analysis / 'events.csv')
    assert len(original) == 3
    index = _rows(out / 'export.csv')
    ext = '.flac' if flac else '.wav'
    apps = [r for r in index if r['kind'] == 'application']
    events = [r for r in index if r['kind'] == 'event']
    assert [Path(r['file']).name for r in apps] == [f'campaign_r1_step{k:03d}{ext}' for k in range(3)]
    assert sorted(Path(r['file']).name.split('_')[3] for r in events) == ['2450Hz', '3400Hz', '5130Hz']
    for r in index:
        meta = read_metadata(out / r['file'])
        assert meta['unit'] == 'Pa'
        assert float(meta['sensitivity_mv_per_pa']) == (5.0 if flac else 1000.0)
    for r in events:
        found = analyze_audio_file(out / r['file'], channels=('audio',)).sound_events
        e = next(o for o in original if abs(float(o['frequency_hz']) - float(r['frequency_hz'])) < 1.0)
        same = [x for x in found if abs(x.frequency_hz - float(e['frequency_hz'])) < 1.0]  # others may overlap it
        assert len(same) == 1
        assert same[0].frequency_hz == pytest.approx(float(e['frequency_hz']), rel=1e-4)
        assert same[0].peak_spl_dba == pytest.approx(float(e['peak_spl_dba']), abs=0.1)
    runs = _rows(analysis / 'runs.csv')
    for k, r in enumerate(apps):
        # A cut keeps 0.5 s either side: the events of this application are those peaking inside its span.
        lo, hi = float(runs[k]['start_s']), float(runs[k]['end_s'])
        offset = float(r['start_s'])
        found = [
            e
            for e in analyze_audio_file(out / r['file'], channels=('audio',)).sound_events
            if lo <= e.peak_time_s + offset <= hi
        ]
        mine = [o for o in original if o['step_index'] == str(k)]
        assert len(found) == len(mine) == len(APPS[k].tones)
        for o in mine:
            e = next(x for x in found if abs(x.frequency_hz - float(o['frequency_hz'])) < 1.0)
            assert e.frequency_hz == pytest.approx(float(o['frequency_hz']), rel=1e-4)
            assert e.peak_spl_dba == pytest.approx(float(o['peak_spl_dba']), abs=0.1)
            assert e.start_s + offset == pytest.approx(float(o['start_s']), abs=1e-3)


def test_export_without_a_kind_or_input_says_so(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """No --wav, or a missing input: exit 2 with one line."""
    assert main(['export', str(tmp_path), '--out', str(tmp_path / 'x')]) == 2
    assert main(['export', str(tmp_path / 'none.mcap'), '--wav', '--out', str(tmp_path / 'x')]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 2 and 'no such file' in err[1]


class _Terminal(io.StringIO):
    """A stderr that says it is a terminal, so a progress bar draws on it."""

    def isatty(self) -> bool:
        return True


def test_export_shows_progress_on_a_terminal_only_and_not_with_quiet(
    campaign: tuple[Path, Path], tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """Bars for the analysis and the files written (with their count) on a terminal; --quiet or a pipe: none."""
    bag, _ = campaign
    terminal = _Terminal()
    monkeypatch.setattr(sys, 'stderr', terminal)
    assert main(['export', str(bag), '--wav', '--out', str(tmp_path / 'a')]) == 0
    drawn = terminal.getvalue()
    assert 'export: analysing campaign: 100%' in drawn
    assert 'export: writing' in drawn and '6/6' in drawn  # 3 applications and 3 events
    quiet = _Terminal()
    monkeypatch.setattr(sys, 'stderr', quiet)
    assert main(['export', str(bag), '--wav', '--out', str(tmp_path / 'b'), '--quiet']) == 0
    assert quiet.getvalue() == ''
    monkeypatch.undo()
    capsys.readouterr()
    assert main(['export', str(bag), '--wav', '--out', str(tmp_path / 'c')]) == 0
    captured = capsys.readouterr()
    assert captured.err == ''  # not a terminal: no bar
    assert captured.out.startswith('wrote 3 application and 3 event files')
