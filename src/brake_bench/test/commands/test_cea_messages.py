"""`brake-bench cea`: sweeps write NPZ where asked, and dimensionless numbers print without a '-' unit.

A sweep never overwrites the predictor's table unasked nor writes an NPZ under another name.
"""

from __future__ import annotations

import hashlib
import re
from pathlib import Path

import pytest

from bench_config.paths import config_path
from brake_bench.cli import main
from cea_predictor.effects import check_effects
from cea_predictor.errors import CeaError

ONE_POINT = ['--pressure-bar', '4', '--speed-rpm', '45', '--mu', '0.4', '--temperature-c', '35']


def _digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def test_sweep_without_out_writes_beside_not_over_the_tracked_table(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """No --out: cea_sweep.npz in the working folder; config/cea/tables/baseline.npz unchanged."""
    baseline = config_path('cea', 'tables', 'baseline.npz')
    before = _digest(baseline)
    monkeypatch.chdir(tmp_path)
    assert main(['cea', 'sweep', *ONE_POINT]) == 0
    assert (tmp_path / 'cea_sweep.npz').stat().st_size > 0
    assert _digest(baseline) == before


def test_sweep_refuses_a_name_that_is_not_npz(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """--out x.csv: exit 2 with one line, nothing written."""
    assert main(['cea', 'sweep', *ONE_POINT, '--out', str(tmp_path / 'x.csv')]) == 2
    assert '*.npz' in capsys.readouterr().err
    assert not (tmp_path / 'x.csv').exists()


def test_query_prints_damping_ratio_without_minus_zero(capsys: pytest.CaptureFixture[str]) -> None:
    """The mode table's header names the damping ratio (no '[-]'), and no value prints as '-0.00e+00'."""
    assert main(['cea', 'query', '--pressure-bar', '4', '--speed-rpm', '45', '--all']) == 0
    out = capsys.readouterr().out
    assert 'damping ratio' in out and '[-]' not in out
    assert not re.search(r'-0\.00e\+00', out)


def test_a_dimensionless_effect_out_of_range_names_no_minus_unit() -> None:
    """material_damping out of range: '= 9.0 is outside', not '= 9.0 - is outside'."""
    with pytest.raises(CeaError, match=r'= 9\.0 is outside'):
        check_effects({'material_damping': 9.0})


def test_query_outside_the_calibration_says_it_extrapolates(capsys: pytest.CaptureFixture[str]) -> None:
    """40 bar: one warning naming the calibrated 2-6 bar and the bench's pressure limit; 4 bar: none."""
    from bench_config.limits import load_limits

    assert main(['cea', 'query', '--pressure-bar', '40', '--speed-rpm', '45']) == 0
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    limit = f"bench's {load_limits().max_pressure_bar:g} bar limit"
    assert 'calibrated 2-6' in err[0] and limit in err[0] and 'extrapolation' in err[0]
    assert main(['cea', 'query', '--pressure-bar', '4', '--speed-rpm', '45']) == 0
    assert capsys.readouterr().err == ''
