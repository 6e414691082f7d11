"""What `brake-bench analyze` says: counts in the right number, uncalibrated PCM warned about once, all topics."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from brake_bench.cli import main
from brake_bench.testing.recordings import Application, write_campaign_bag
from squeal_detector.offline.audiofile import write_audio_file
from squeal_detector.offline.plots import scatter_figure
from squeal_detector.synthetic import Tone, synthesize

FS = 20000.0


def _wav(path: Path, subtype: str = 'FLOAT', scale: float = 1.0) -> Path:
    """3 s with one 3400 Hz squeal at 85 dB SPL (samples in Pa x scale)."""
    write_audio_file(path, scale * synthesize(3.0, FS, [Tone(3400.0, 85.0, 0.5, 2.5)], noise_spl_db=45.0), FS, subtype)
    return path


def test_a_wav_is_one_application_and_counts_read_in_the_right_number(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """One squeal in a WAV: '1 squeal, 1 brake application' on the console, as in the report."""
    wav = _wav(tmp_path / 'one.wav')
    assert main(['analyze', str(wav), '--out', str(tmp_path / 'a')]) == 0
    err = capsys.readouterr().err
    assert '1 squeal, 1 brake application' in err
    assert '1 squeals' not in err and '0 brake applications' not in err
    assert '1 of 1 brake applications squealed' in (tmp_path / 'a' / 'report.md').read_text()


def test_without_an_operating_point_the_plot_says_so_instead_of_empty_axes() -> None:
    """A squeal with no pressure recorded: the axes say 'no pressure recorded for 1 squeal'."""
    fig = scatter_figure([float('nan')], [3400.0], [85.0], 'pressure [bar]', 't', missing='pressure')
    texts = [t.get_text() for t in fig.axes[0].texts]
    assert texts == ['no pressure recorded for 1 squeal']
    fig = scatter_figure([], [], [], 'pressure [bar]', 't', missing='pressure')
    assert [t.get_text() for t in fig.axes[0].texts] == ['no squeal']


def test_integer_wavs_without_a_sensitivity_are_warned_about_once(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Two 16-bit WAVs of volts (50 mV/Pa): one warning naming both; with the sensitivity, none and the squeal found."""
    a = _wav(tmp_path / 'a.wav', 'PCM_16', scale=0.05)
    b = _wav(tmp_path / 'b.wav', 'PCM_16', scale=0.05)
    assert main(['analyze', str(a), str(b), '--out', str(tmp_path / 'x')]) == 0
    warnings = [line for line in capsys.readouterr().err.splitlines() if 'warning' in line]
    assert len(warnings) == 1
    assert str(a) in warnings[0] and str(b) in warnings[0] and '--sensitivity-mv-per-pa' in warnings[0]
    assert main(['analyze', str(a), '--out', str(tmp_path / 'y'), '--sensitivity-mv-per-pa', '50']) == 0
    assert 'warning' not in capsys.readouterr().err
    summary = json.loads((tmp_path / 'y' / 'summary.json').read_text())
    assert summary['recordings'][0]['squeals'] == 1


def test_summary_lists_every_recorded_topic_once(tmp_path: Path) -> None:
    """A recording of two splits with 3 + 2 topics the analysis does not read: all 6 topics, each once."""
    rec = tmp_path / 'rec'
    rec.mkdir()
    extra = ('/diagnostics', '/clock', '/bench/squeal/events')
    write_campaign_bag(rec / 'split_0', [Application(0.0, 3.0, 3.8, 45.0)], extra_topics=extra)
    write_campaign_bag(
        rec / 'split_1',
        [Application(0.0, 3.0, 3.8, 45.0)],
        t0_s=504.0,
        extra_topics=('/diagnostics', '/bench/pressure_raw'),
    )
    assert main(['analyze', str(rec), '--out', str(tmp_path / 'a'), '--quiet', '--no-plots']) in (0, 1)
    meta = json.loads((tmp_path / 'a' / 'summary.json').read_text())['recordings'][0]['metadata']
    topics = meta['topics'].split(', ')
    assert sorted(topics) == sorted(
        {'/bench/audio', '/bench/operating_point', '/bench/status', *extra, '/bench/pressure_raw'}
    )
    assert meta['analysed_topics'] == '/bench/audio, /bench/operating_point, /bench/status'
    assert np.all([topics.count(t) == 1 for t in topics])
