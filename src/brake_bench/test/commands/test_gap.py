"""The `brake-bench gap` and `sim campaign` commands on the built-in CEA engine (small, restricted runs)."""

from __future__ import annotations

import json

import pytest

from brake_bench.cli import main


def _sim(tmp_path, *extra):
    matrix = tmp_path / 'm.yaml'
    matrix.write_text('grid:\n  pressures_bar: [3.0, 4.0, 5.0]\n  speeds_rpm: [45, 90]\n  temperatures_c: [30, 80]\n')
    return main(['sim', 'campaign', '--matrix', str(matrix), '--seed', '3', '--out', str(tmp_path / 'camp'), *extra])


def test_sim_campaign_writes_the_analysis_tables(tmp_path):
    """12 applications -> runs.csv with 12 rows, events.csv, and the truth kept aside in campaign.json."""
    assert _sim(tmp_path, '--effects', 'pad_compressibility=0.3') == 0
    runs = (tmp_path / 'camp' / 'runs.csv').read_text().splitlines()
    assert len(runs) == 13
    assert runs[0].startswith('source,run_id,step_index,start_s,end_s,pressure_bar,speed_rpm,disc_temperature_c,squeal')
    meta = json.loads((tmp_path / 'camp' / 'campaign.json').read_text())
    assert meta['truth_effects'] == {'pad_compressibility': 0.3}


def test_sim_campaign_refuses_an_out_of_range_effect_naming_it(tmp_path, capsys):
    """A strength outside the effect's range is refused with the name and value; nothing written."""
    assert _sim(tmp_path, '--effects', 'material_damping=5') == 2
    assert 'material_damping = 5.0' in capsys.readouterr().err
    assert not (tmp_path / 'camp').exists()


def test_gap_diagnose_writes_gap_json_and_report(tmp_path):
    """Diagnose a simulated campaign with two candidates: gap.json has the documented top-level keys."""
    assert _sim(tmp_path, '--effects', 'pad_compressibility=0.3', '--repeats', '1') == 0
    rc = main(
        [
            'gap',
            'diagnose',
            '--measured',
            str(tmp_path / 'camp'),
            '--out',
            str(tmp_path / 'gap'),
            '--candidates',
            'pad_compressibility,material_damping',
            '--grid-size',
            '4',
            '--bootstrap',
            '40',
            '--no-forward',
            '--quiet',
        ]
    )
    assert rc == 0
    doc = json.loads((tmp_path / 'gap' / 'gap.json').read_text())
    assert doc['schema'] == 'brake_bench.gap/1'
    for key in ('baseline', 'localisation', 'candidates', 'decision', 'model', 'heldout', 'campaign', 'timing'):
        assert key in doc
    assert doc['campaign']['n_runs'] == 12
    assert [c['name'] for c in doc['candidates']] != []
    assert (tmp_path / 'gap' / 'gap_report.md').read_text().startswith('# Sim-to-real gap diagnosis')
    assert (tmp_path / 'gap' / 'gap_ranking.png').stat().st_size > 1000


@pytest.mark.parametrize(
    ('flag', 'value', 'field'),
    [
        ('--tolerance', '0.9', 'tolerance_rel'),
        ('--grid-size', '1', 'grid_size'),
        ('--band-hz', '16000:1250', 'band_hz'),
    ],
)
def test_gap_diagnose_refuses_bad_settings_naming_them(tmp_path, capsys, flag, value, field):
    """Bad settings exit 2 with the setting's name and value."""
    assert _sim(tmp_path) == 0
    rc = main(
        [
            'gap',
            'diagnose',
            '--measured',
            str(tmp_path / 'camp'),
            '--out',
            str(tmp_path / 'gap'),
            flag,
            value,
            '--quiet',
        ]
    )
    assert rc == 2
    assert field in capsys.readouterr().err


def test_gap_diagnose_takes_the_detector_band_from_the_command_line(tmp_path):
    """--band-hz overrides the data's band; gap.json says which band was used and where it came from."""
    assert _sim(tmp_path, '--repeats', '1') == 0
    rc = main(
        [
            'gap',
            'diagnose',
            '--measured',
            str(tmp_path / 'camp'),
            '--out',
            str(tmp_path / 'gap'),
            '--candidates',
            'material_damping',
            '--grid-size',
            '3',
            '--bootstrap',
            '20',
            '--no-forward',
            '--band-hz',
            '2000:9000',
            '--quiet',
        ]
    )
    assert rc == 0
    config = json.loads((tmp_path / 'gap' / 'gap.json').read_text())['config']
    assert (config['band_hz'], config['band_source']) == ([2000.0, 9000.0], 'config')


def test_gap_diagnose_refuses_a_band_that_is_not_low_high(tmp_path, capsys):
    """'--band-hz 1250' is refused by the parser, naming the option and the value."""
    with pytest.raises(SystemExit) as exc:
        main(['gap', 'diagnose', '--measured', str(tmp_path), '--out', str(tmp_path / 'gap'), '--band-hz', '1250'])
    assert exc.value.code == 2
    assert "--band-hz must be LOW:HIGH in Hz (for example 1250:16000), got '1250'" in capsys.readouterr().err
