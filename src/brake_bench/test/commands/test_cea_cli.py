"""`brake-bench cea` and `brake-bench sim effects`: the commands' outputs and refusals."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from brake_bench.cli import main
from cea_predictor.effects import EFFECTS
from cea_predictor.table import CeaTable

DATA = Path(__file__).resolve().parents[3] / 'cea_predictor' / 'test' / 'data'


def test_sim_effects_json_lists_every_effect(capsys: pytest.CaptureFixture[str]) -> None:
    """The JSON lists each effect with parameter, unit, range, default and candidate flag."""
    assert main(['sim', 'effects', '--json']) == 0
    specs = json.loads(capsys.readouterr().out)
    assert [s['name'] for s in specs] == list(EFFECTS)
    for s in specs:
        assert {'parameter', 'unit', 'low', 'high', 'default', 'description', 'candidate'} <= set(s)
        assert s['low'] <= s['default'] <= s['high']


def test_query_json_is_the_baseline(capsys: pytest.CaptureFixture[str]) -> None:
    """`cea query --json` at the thesis point reports seven unstable modes, one of them the 5ND disc mode."""
    assert main(['cea', 'query', '--pressure-bar', '4', '--speed-rpm', '45', '--mu', '0.4', '--json']) == 0
    out = json.loads(capsys.readouterr().out)
    assert out['unstable_count'] == 7
    assert any(m['label'] == 'disc 5ND' for m in out['unstable_modes'])
    assert out['solve_ms'] > 0


def test_query_refuses_bad_input_naming_the_field(capsys: pytest.CaptureFixture[str]) -> None:
    """A NaN pressure exits 2 with the field named."""
    assert main(['cea', 'query', '--pressure-bar', 'nan', '--speed-rpm', '45']) == 2
    assert 'pressure_bar' in capsys.readouterr().err


def test_sweep_then_query_the_table(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A small sweep writes a table that `cea query --table` answers, flagging a point outside it."""
    out = tmp_path / 't.npz'
    assert (
        main(
            [
                'cea',
                'sweep',
                '--pressure-bar',
                '3:5:1',
                '--speed-rpm',
                '0,100',
                '--mu',
                '0.4',
                '--temperature-c',
                '35',
                '--out',
                str(out),
            ]
        )
        == 0
    )
    assert CeaTable.load(out).shape[:4] == (3, 2, 1, 1)
    capsys.readouterr()
    assert (
        main(['cea', 'query', '--table', str(out), '--pressure-bar', '4', '--speed-rpm', '45', '--mu', '0.4', '--json'])
        == 0
    )
    inside = json.loads(capsys.readouterr().out)
    assert not inside['outside_grid'] and inside['grid_distance'] == pytest.approx(0.45)
    assert (
        main(['cea', 'query', '--table', str(out), '--pressure-bar', '6', '--speed-rpm', '45', '--mu', '0.4', '--json'])
        == 0
    )
    outside = json.loads(capsys.readouterr().out)
    assert outside['outside_grid'] and outside['unstable_modes'] == []


def test_import_abaqus_manifest(tmp_path: Path) -> None:
    """`cea import` turns the sample Abaqus .dat files into a table."""
    out = tmp_path / 'abaqus.npz'
    assert main(['cea', 'import', '--manifest', str(DATA / 'manifest.csv'), '--out', str(out)]) == 0
    assert CeaTable.load(out).meta['source'] == 'abaqus'


def test_plot_writes_the_thesis_figures(tmp_path: Path) -> None:
    """`cea plot` writes the five figures as non-empty PNG files."""
    assert main(['cea', 'plot', '--out', str(tmp_path)]) == 0
    names = sorted(p.name for p in tmp_path.glob('*.png'))
    assert names == [
        'fig5_8_complex_plane.png',
        'fig5_9_unstable_vs_mu.png',
        'fig6_1_unstable_vs_pressure.png',
        'fig6_2_pad_sets.png',
        'fig6_4_slots.png',
    ]
    assert all((tmp_path / n).read_bytes()[:8] == b'\x89PNG\r\n\x1a\n' for n in names)
