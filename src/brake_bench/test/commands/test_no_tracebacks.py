"""Every `brake-bench` command given bad input: one line naming the file, field or value, exit 2, no traceback.

Each case runs the real console entry point in a process of its own (`python -m brake_bench.cli`), as a user
would. The bench commands that need a running bench (stop, status) answer exit 1 with one line when there is
none. The cases are those a hostile probe of the CLI tried (issue 13, Found 9) and the others of their kind.
"""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from brake_bench.cli import COMMANDS
from squeal_detector.offline.audiofile import write_audio_file
from squeal_detector.offline.tables import RUN_COLUMNS

BINARY = bytes(range(256)) * 8
DEMO_MATRIX = 'config/matrices/demo.yaml'


def _out(f: dict[str, Path]) -> list[str]:
    return ['--out', str(f['new'])]


def _files(tmp: Path) -> dict[str, Path]:
    """The bad (and one good) inputs every case draws on."""
    f = {
        'wav': tmp / 'good.wav',
        'binary': tmp / 'binary.yaml',
        'binary_csv': tmp / 'measured' / 'events.csv',
        'text': tmp / 'truth.txt',
        'bad_truth': tmp / 'bad_truth.yaml',
        'taken_file': tmp / 'taken.txt',
        'taken_dir': tmp / 'taken_dir',
        'a_file': tmp / 'a_file',
        'new': tmp / 'new_out',
        'recording': tmp / 'recording',
    }
    write_audio_file(f['wav'], np.zeros(20000), 20000.0)
    f['binary'].write_bytes(BINARY)
    f['binary_csv'].parent.mkdir()
    f['binary_csv'].write_bytes(BINARY)  # beside a good runs.csv
    (f['binary_csv'].parent / 'runs.csv').write_text(','.join(RUN_COLUMNS) + '\n')
    f['text'].write_text('this is a note, not a truth file\n')
    f['bad_truth'].write_text('model: cea_engine\ncea_engine:\n  speed_growth_per_s: [[60, -7.5], [50, 0]]\n')
    f['taken_file'].write_text('keep me\n')
    f['taken_dir'].mkdir()
    (f['taken_dir'] / 'keep.txt').write_text('keep me\n')
    f['a_file'].write_text('a file, not a folder\n')
    return f


Case = tuple[Callable[[dict[str, Path]], list[str]], int, Callable[[dict[str, Path]], str]]

CASES: dict[str, Case] = {
    'analyze --sensitivity-mv-per-pa 0': (
        lambda f: ['analyze', str(f['wav']), '--out', str(f['new']), '--sensitivity-mv-per-pa', '0'],
        2,
        lambda f: '--sensitivity-mv-per-pa = 0.0: the sensitivity must be a positive, finite number of mV',
    ),
    'analyze --out an existing file': (
        lambda f: ['analyze', str(f['wav']), '--out', str(f['taken_file'])],
        2,
        lambda f: f'--out {f["taken_file"]}: exists and is not a folder',
    ),
    'analyze --out under a file': (
        lambda f: ['analyze', str(f['wav']), '--out', str(f['a_file'] / 'out')],
        2,
        lambda f: f'cannot be created: {f["a_file"]} is a file, not a folder',
    ),
    'analyze --config binary': (
        lambda f: ['analyze', str(f['wav']), '--out', str(f['new']), '--config', str(f['binary'])],
        2,
        lambda f: f'{f["binary"]}: not a text parameter file (byte 0x80 at offset 128 is not UTF-8)',
    ),
    'gap diagnose --out an existing file': (
        lambda f: ['gap', 'diagnose', '--measured', str(f['taken_dir']), '--out', str(f['taken_file'])],
        2,
        lambda f: f'--out {f["taken_file"]}: exists and is not a folder',
    ),
    'gap diagnose --out under a file': (
        lambda f: ['gap', 'diagnose', '--measured', str(f['taken_dir']), '--out', str(f['a_file'] / 'gap')],
        2,
        lambda f: f'cannot be created: {f["a_file"]} is a file, not a folder',
    ),
    'gap diagnose binary events.csv': (
        lambda f: ['gap', 'diagnose', '--measured', str(f['binary_csv'].parent), '--out', str(f['new'])],
        2,
        lambda f: f"'{f['binary_csv']}' is not a text CSV table",
    ),
    'gap validate --matrix binary': (
        lambda f: ['gap', 'validate', '--trials', '1', '--matrix', str(f['binary']), '--out', str(f['new'])],
        2,
        lambda f: f'{f["binary"]}: not a text matrix file (byte 0x80 at offset 128 is not UTF-8)',
    ),
    'gap validate --truth binary': (
        lambda f: [
            'gap',
            'validate',
            '--trials',
            '1',
            '--signal-trials',
            '1',
            '--truth',
            str(f['binary']),
            '--out',
            str(f['new']),
        ],
        2,
        lambda f: f'{f["binary"]}: not a text truth file (byte 0x80 at offset 128 is not UTF-8)',
    ),
    'gap validate --control-repeats -1': (
        lambda f: ['gap', 'validate', '--trials', '1', '--control-repeats', '-1', '--out', str(f['new'])],
        2,
        lambda f: '--control-repeats -1 must be >= 0',
    ),
    'sim campaign --matrix binary': (
        lambda f: ['sim', 'campaign', '--matrix', str(f['binary']), '--out', str(f['new'])],
        2,
        lambda f: f'{f["binary"]}: not a text matrix file (byte 0x80 at offset 128 is not UTF-8)',
    ),
    'sim campaign --truth text': (
        lambda f: ['sim', 'campaign', '--matrix', DEMO_MATRIX, '--truth', str(f['text']), '--out', str(f['new'])],
        2,
        lambda f: f"truth file '{f['text']}' has no cea_engine section",
    ),
    'sim campaign --level plant --truth binary': (
        lambda f: ['sim', 'campaign', '--matrix', DEMO_MATRIX, '--level=plant', '--truth', str(f['binary']), *_out(f)],
        2,
        lambda f: 'not a text truth file',
    ),
    'sim campaign --level plant --truth with speeds descending': (
        lambda f: [
            'sim',
            'campaign',
            '--matrix',
            DEMO_MATRIX,
            '--level=plant',
            '--truth',
            str(f['bad_truth']),
            *_out(f),
        ],
        2,
        lambda f: f'{f["bad_truth"]}: cea_engine.speed_growth_per_s entry [50, 0] must be [rpm, growth 1/s]',
    ),
    'sim campaign --workers 0': (
        lambda f: ['sim', 'campaign', '--matrix', DEMO_MATRIX, '--level=signal', '--workers', '0', *_out(f)],
        2,
        lambda f: '--workers 0: the number of workers must be >= 1',
    ),
    'play --rate inf': (
        lambda f: ['play', str(f['taken_dir']), '--rate', 'inf'],
        2,
        lambda f: '--rate must be a finite number > 0 (1.0 = real time), got inf',
    ),
    'play a path that is no recording': (
        lambda f: ['play', str(f['taken_dir'])],
        2,
        lambda f: f'{f["taken_dir"]}: not a rosbag2 recording',
    ),
    'record --out an existing folder': (
        lambda f: ['record', '--out', str(f['taken_dir'])],
        2,
        lambda f: f'{f["taken_dir"]}: recording folder exists already; choose a new output path',
    ),
    'record --config binary': (
        lambda f: ['record', '--out', str(f['new']), '--config', str(f['binary'])],
        2,
        lambda f: f'{f["binary"]}: not a text parameter file',
    ),
    'play --config binary': (
        lambda f: ['play', str(f['taken_dir']), '--config', str(f['binary'])],
        2,
        lambda f: f'{f["binary"]}: not a text parameter file',
    ),
    'cea import a binary manifest': (
        lambda f: ['cea', 'import', '--manifest', str(f['binary_csv']), '--out', str(f['new'] / 't.npz')],
        2,
        lambda f: f'cannot read manifest {f["binary_csv"]}',
    ),
    'record --split-s inf': (
        lambda f: ['record', '--out', str(f['new']), '--split-s', 'inf'],
        2,
        lambda f: '--split-s must be a finite number of seconds > 0, got inf',
    ),
    'demo --rate inf': (
        lambda f: ['demo', '--out', str(f['new']), '--rate', 'inf'],
        2,
        lambda f: '--rate must be a finite number >= 0, got inf',
    ),
    'demo --out an existing file': (
        lambda f: ['demo', '--out', str(f['taken_file'])],
        2,
        lambda f: f'{f["taken_file"]} exists and is not an empty folder; choose a new --out',
    ),
    'demo --config binary': (
        lambda f: ['demo', '--out', str(f['new']), '--config', str(f['binary'])],
        2,
        lambda f: f'{f["binary"]}: not a text parameter file',
    ),
    'up --config binary': (
        lambda f: ['up', '--config', str(f['binary'])],
        2,
        lambda f: f'{f["binary"]}: not a text parameter file',
    ),
    'run --timeout-s -1': (
        lambda f: ['run', 'demo', '--timeout-s', '-1'],
        2,
        lambda f: '--timeout-s must be > 0 s, got -1.0',
    ),
    'cea query --pressure-bar nan': (
        lambda f: ['cea', 'query', '--pressure-bar', 'nan', '--speed-rpm', '45'],
        2,
        lambda f: 'pressure_bar',
    ),
    'cea sweep with a backwards axis': (
        lambda f: ['cea', 'sweep', '--pressure-bar', '2:1:0.5', '--out', str(f['new'] / 't.npz')],
        2,
        lambda f: "axis pressure_bar = '2:1:0.5'",
    ),
    'export of no recording': (
        lambda f: ['export', str(f['new']), '--mdf4', str(f['new'].parent / 'x.mf4')],
        2,
        lambda f: f'{f["new"]}: no such file or folder',
    ),
    'export --mdf4 under a file': (
        lambda f: ['export', str(f['recording']), '--mdf4', str(f['a_file'] / 'x.mf4')],
        2,
        lambda f: f'{f["a_file"]} is a file, not a folder',
    ),
    'export of a recording that does not exist': (
        lambda f: ['export', str(f['a_file'].with_name('none.mcap')), '--wav', *_out(f)],
        2,
        lambda f: 'none.mcap: no such file or folder',
    ),
    'export without a kind': (
        lambda f: ['export', str(f['wav']), *_out(f)],
        2,
        lambda f: 'choose what to export: --wav (with --out DIR) or --mdf4 FILE',
    ),
    'calibrate-mic of a file that is no audio': (
        lambda f: ['calibrate-mic', str(f['binary']), '--no-store'],
        2,
        lambda f: 'cannot read as WAV/FLAC',
    ),
    'calibrate-mic of a recording without the tone': (
        lambda f: ['calibrate-mic', str(f['wav']), '--no-store'],
        2,
        lambda f: "not within 2 % of the calibrator's 1000 Hz",
    ),
    'ema analyze a binary file': (
        lambda f: ['ema', 'analyze', str(f['binary']), '--out', str(f['new'])],
        2,
        lambda f: f"{f['binary']}: unknown input type '.yaml'",
    ),
    'ema analyze --out an existing file': (
        lambda f: ['ema', 'analyze', str(f['wav']), '--out', str(f['taken_file'])],
        2,
        lambda f: f'--out {f["taken_file"]}: exists and is not a folder',
    ),
    'ema analyze --trigger-n 0': (
        lambda f: ['ema', 'analyze', str(f['wav']), '--trigger-n', '0', '--out', str(f['new'])],
        2,
        lambda f: '--trigger-n = 0.0 must be a positive number',
    ),
    'ema analyze --record-s nan': (
        lambda f: ['ema', 'analyze', str(f['wav']), '--record-s', 'nan', '--out', str(f['new'])],
        2,
        lambda f: '--record-s = nan must be a positive number',
    ),
    'ema analyze a folder that is no hammer recording': (
        lambda f: ['ema', 'analyze', str(f['taken_dir']), '--out', str(f['new'])],
        2,
        lambda f: f'{f["taken_dir"]}',
    ),
    'model calibrate --components a file': (
        lambda f: ['model', 'calibrate', '--components', str(f['a_file']), '--out', str(f['new'] / 'b.yaml')],
        2,
        lambda f: f'{f["a_file"]}: no component modes',
    ),
    'model calibrate --components an .op2': (
        lambda f: ['model', 'calibrate', '--components', str(f['new'] / 'disc.op2'), '--out', str(f['new'] / 'b.yaml')],
        2,
        lambda f: f'{f["new"] / "disc.op2"}: Nastran .op2 is not read: pyNastran releases (up to 1.4.1) require',
    ),
    'model calibrate --template binary': (
        lambda f: [
            *['model', 'calibrate', '--components', str(f['taken_dir']), '--template', str(f['binary'])],
            *['--out', str(f['new'] / 'b.yaml')],
        ],
        2,
        lambda f: f'cannot read model file {f["binary"]}',
    ),
    'monitor with no refresh rate': (
        lambda f: ['monitor', '--refresh-hz', '0'],
        2,
        lambda f: '--refresh-hz must be > 0',
    ),
    'stop without a bench': (lambda f: ['stop'], 1, lambda f: 'service /bench/stop_run not available within'),
    'status without a bench': (lambda f: ['status'], 1, lambda f: 'not available within'),
}


def test_every_command_has_a_bad_input_case() -> None:
    """A command added to the CLI without a case here fails this test."""
    covered = {name.split()[0] for name in CASES}
    assert set(COMMANDS) <= covered, f'commands without a bad-input case: {sorted(set(COMMANDS) - covered)}'


@pytest.mark.dds
@pytest.mark.parametrize('name', sorted(CASES))
def test_bad_input_is_one_line_naming_it_never_a_traceback(name: str, tmp_path: Path) -> None:
    argv, code, expected = CASES[name]
    files = _files(tmp_path)
    env = {**os.environ}
    env.pop('BRAKE_BENCH_TRACEBACK', None)
    proc = subprocess.run(
        [sys.executable, '-m', 'brake_bench.cli', *argv(files)],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=env.get('BRAKE_BENCH_ROOT') or None,
        env=env,
        check=False,
    )
    assert 'Traceback' not in proc.stdout + proc.stderr, proc.stderr
    lines = [line for line in proc.stderr.splitlines() if line.strip()]
    assert len(lines) == 1, proc.stderr
    assert expected(files) in lines[0]
    assert proc.returncode == code, proc.stderr
    assert files['taken_file'].read_text() == 'keep me\n'
    assert (files['taken_dir'] / 'keep.txt').read_text() == 'keep me\n'
    if code == 2:
        assert not files['new'].exists()  # refused before anything was written
