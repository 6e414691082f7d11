"""`gap diagnose --cea-table`: the diagnosis on an imported CEA table says which steps need the engine."""

from __future__ import annotations

import json
from pathlib import Path

from bench_config import config_path
from brake_bench.cli import main


def test_gap_diagnose_on_a_cea_table_runs_metrics_and_skips_fitting(tmp_path: Path, capsys) -> None:
    matrix = str(config_path('gap', 'validation_matrix.yaml'))
    campaign = tmp_path / 'campaign'
    effects = 'pad_modulus_temperature=-0.004'
    assert main(['sim', 'campaign', '--matrix', matrix, '--effects', effects, '--out', str(campaign)]) == 0
    table = str(config_path('cea', 'tables', 'baseline.npz'))
    out = tmp_path / 'diag'
    assert main(['gap', 'diagnose', '--measured', str(campaign), '--cea-table', table, '--out', str(out)]) == 0
    assert 'need the engine and are skipped' in capsys.readouterr().out
    gap = json.loads((out / 'gap.json').read_text())
    assert gap['decision']['identified'] is None
    assert 'candidate fitting' in gap['decision']['reason']
    assert gap['baseline']['n_runs'] > 80 and 0.0 < gap['baseline']['f1'] < 1.0  # the gap is measured
    assert gap['localisation']['bins']['pressure_bar']  # and localised
    assert gap['candidates'] == []
