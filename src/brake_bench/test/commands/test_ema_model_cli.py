"""`brake-bench ema analyze` and `brake-bench model calibrate` from the command line: files, table, exit codes."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import yaml

from bench_config import config_path
from brake_bench.cli import main
from modal_analysis import uff
from modal_analysis.sim import HammerSettings, ModalSystem, hammer_test

THESIS = yaml.safe_load(config_path('cea', 'thesis.yaml').read_text())


def test_ema_analyze_writes_modes_and_plots(tmp_path: Path, capsys) -> None:
    angles = np.linspace(0.0, 2.0 * np.pi, 8, endpoint=False)
    shapes = np.stack([np.cos(n * angles) for n in (2, 3)], axis=1)
    system = ModalSystem(
        np.array([932.0, 1784.0]), np.array([0.002, 0.002]), shapes, tuple(f'{i}+Z' for i in range(1, 9)), 0
    )
    uff.write_time(hammer_test(system, HammerSettings(hits=5, record_s=0.5)), tmp_path / 'disc.uff')
    assert (
        main(
            [
                'ema',
                'analyze',
                str(tmp_path / 'disc.uff'),
                '--lower-hz',
                '500',
                '--upper-hz',
                '2500',
                '--out',
                str(tmp_path / 'out'),
            ]
        )
        == 0
    )
    out = capsys.readouterr().out
    assert 'rejected disc.uff load case 3' in out and 'double hit' in out
    rows = (tmp_path / 'out' / 'modes.csv').read_text().splitlines()
    assert rows[0].startswith('frequency_hz,damping_ratio,complexity,stable_orders,shape_1+Z_re')
    assert [round(float(r.split(',')[0])) for r in rows[1:]] == [932, 1784]
    for name in ('frf.npz', 'frf.png', 'stabilisation.png', 'mac.png', 'report.md'):
        assert (tmp_path / 'out' / name).stat().st_size > 0


def test_ema_analyze_refuses_bad_input_in_one_line(tmp_path: Path, capsys) -> None:
    (tmp_path / 'bad.uff').write_text('garbage')
    assert main(['ema', 'analyze', str(tmp_path / 'bad.uff'), '--out', str(tmp_path / 'o')]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith('brake-bench ema: ') and 'bad.uff' in err[0]


def _modes_csv(path: Path, freqs: list[float]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text('frequency_hz,damping_ratio\n' + ''.join(f'{f},nan\n' for f in freqs))


def test_model_calibrate_on_the_thesis_tables(tmp_path: Path, capsys) -> None:
    ema = THESIS['ema_free_free_hz']
    for c in ('disc', 'pad', 'caliper', 'carrier'):
        _modes_csv(tmp_path / 'components' / c / 'modes.csv', ema[c])
    _modes_csv(tmp_path / 'assembly' / 'modes.csv', THESIS['assembly_2bar_hz'])
    (tmp_path / 'cea.yaml').write_text(yaml.safe_dump({'unstable_modes_hz': THESIS['baseline']['unstable_modes_hz']}))
    out = tmp_path / 'my_brake.yaml'
    args = [
        'model',
        'calibrate',
        '--components',
        str(tmp_path / 'components'),
        '--assembly',
        str(tmp_path / 'assembly'),
    ]
    assert main([*args, '--baseline-cea', str(tmp_path / 'cea.yaml'), '--out', str(out)]) == 0
    table = (tmp_path / 'my_brake.correlation.csv').read_text().splitlines()
    assert table[0] == 'stage,item,test_hz,model_hz,error_pct,mac,parameter'
    assert sum(r.startswith('assembly,') for r in table) == 3
    assert sum(r.startswith('baseline CEA,') for r in table) == 7
    assert 'fitted pad.modulus_z_pa' in capsys.readouterr().out
    assert main(['cea', 'query', '--model', str(out), '--pressure-bar', '4', '--speed-rpm', '45', '--json']) == 0
    _modes_csv(tmp_path / 'few' / 'caliper' / 'modes.csv', [1836.0])
    assert main(['model', 'calibrate', '--components', str(tmp_path / 'few'), '--out', str(tmp_path / 'x.yaml')]) == 2
    assert '1 caliper test modes for 8 model modes' in capsys.readouterr().err
