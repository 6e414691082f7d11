"""`brake-bench analyze` refuses each audio file the detector cannot analyse with its reason and analyses the rest."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from brake_bench.cli import main
from squeal_detector.offline.audiofile import write_audio_file
from squeal_detector.synthetic import Tone, synthesize

FS = 20000.0


def test_analyze_refuses_each_unanalysable_file_with_its_reason_and_analyses_the_rest(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    good = tmp_path / 'good.wav'
    write_audio_file(good, synthesize(1.0, FS, [Tone(3400.0, 85.0, 0.2, 0.8)]), FS)
    short = tmp_path / 'short.wav'
    write_audio_file(short, np.zeros(1000), FS)
    nan = tmp_path / 'nan.wav'
    write_audio_file(nan, np.full(20000, np.nan), FS)
    cut = tmp_path / 'cut.wav'
    write_audio_file(cut, synthesize(2.0, FS, [Tone(2450.0, 85.0, 0.2, 0.8)]) * 0.1, FS, subtype='PCM_16')
    cut.write_bytes(cut.read_bytes()[: 44 + 2 * 20000])
    out = tmp_path / 'out'
    code = main(['analyze', str(good), str(short), str(nan), str(cut), '--out', str(out), '--no-plots', '--quiet'])
    err = capsys.readouterr().err
    assert code == 1
    assert f'brake-bench analyze: {short}: too short to analyse' in err
    assert f"brake-bench analyze: {nan}: channel 'audio' has no finite sample" in err
    summary = json.loads((out / 'summary.json').read_text())
    assert {f['input'] for f in summary['failed']} == {str(short), str(nan)}
    by_source = {r['source']: r for r in summary['recordings']}
    assert set(by_source) == {'good.wav', 'cut.wav'}
    (damage,) = by_source['cut.wav']['damage']
    assert 'truncated' in damage['what']
    report = (out / 'report.md').read_text()
    assert 'cut.wav: truncated: its header declares 40000 frames' in report
