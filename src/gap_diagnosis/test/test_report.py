from __future__ import annotations

import json

from gap_diagnosis.diagnosis import DiagnosisConfig, diagnose
from gap_diagnosis.inputs import write_events_csv, write_runs_csv
from gap_diagnosis.prediction import engine_solver
from gap_diagnosis.report.diagnosis_report import to_json, write, write_section
from gap_diagnosis.simulation.campaign import grid_steps, simulate_campaign


def test_write_section_appends_the_gap_of_a_small_demo_campaign(tmp_path):
    """Four applications (the demo matrix's size): the section states the gap and why no hold-out."""
    solve, effects = engine_solver()
    camp = simulate_campaign(grid_steps([2.0, 4.0], [45.0, 80.0]), {}, solve, effects, seed=1)
    ana = tmp_path / 'analysis'
    ana.mkdir()
    write_events_csv(ana / 'events.csv', camp.events)
    write_runs_csv(ana / 'runs.csv', camp)
    report = tmp_path / 'report.md'
    report.write_text('# Demo report\n')
    d = write_section(report, [ana], tmp_path / 'gap')
    text = report.read_text()
    assert text.startswith('# Demo report\n')
    assert '## Sim-to-real gap diagnosis' in text
    assert 'too few to hold runs out' in text
    assert d.n_runs == 4 and d.ranked == []
    doc = json.loads((tmp_path / 'gap' / 'gap.json').read_text())
    assert doc['decision']['identified'] is None
    assert '](gap/gap_residual_maps.png)' in text


def test_gap_json_is_strict_json_and_carries_the_decision(tmp_path, toy, toy_mid, toy_steps):
    """No NaN in gap.json (null instead); decision, model and shrink as documented."""
    solve, effects = toy
    camp = simulate_campaign(toy_steps, {'material_damping': toy_mid['material_damping']}, solve, effects, seed=3)
    d = diagnose(
        camp, solve, effects, DiagnosisConfig(bootstrap=50, forward_selection=False, bench_chain=False)
    )  # toy physics alone (test_diagnose)
    files = write(d, tmp_path)
    doc = json.loads(files['gap.json'].read_text(), parse_constant=lambda c: (_ for _ in ()).throw(ValueError(c)))
    assert doc == json.loads(json.dumps(to_json(d))) | {'created_utc': doc['created_utc']}
    assert doc['decision']['identified'] == ['material_damping']
    assert doc['model']['parameters'][0]['unit'] == '-'
    assert doc['heldout']['shrink']['one_minus_f1']['value'] > 0
    assert '**Identified effect: material_damping**' in files['report'].read_text()
    parts = doc['answer']['by_class']
    assert parts[0]['account'] == 'material_damping' and parts[0]['status'] == 'identified'
    assert parts[-1]['account'] == 'unexplained'
    assert parts[-1]['penalised_share'] == max(0.0, 1.0 - doc['candidates'][0]['penalised_share'])
    assert '- physics: material_damping' in files['report'].read_text()


def test_runs_the_model_cannot_be_asked_at_are_left_out_and_named(tmp_path):
    """A released brake (0 bar) among the runs: left out with the engine's reason; the rest diagnosed."""
    solve, effects = engine_solver()
    camp = simulate_campaign(grid_steps([2.0, 3.0, 4.0], [45.0, 80.0]), {}, solve, effects, seed=2)
    ana = tmp_path / 'analysis'
    ana.mkdir()
    write_events_csv(ana / 'events.csv', camp.events)
    write_runs_csv(ana / 'runs.csv', camp)
    lines = (ana / 'runs.csv').read_text().splitlines()
    cells = lines[1].split(',')
    cells[2], cells[5] = '99', '0.000'
    (ana / 'runs.csv').write_text('\n'.join([*lines, ','.join(cells)]) + '\n')
    from gap_diagnosis.inputs import read_campaign

    d = diagnose(
        read_campaign([ana], 0.05),
        solve,
        effects,
        DiagnosisConfig(candidates=('material_damping',), bootstrap=20, forward_selection=False),
    )
    assert d.n_runs == 6
    assert len(d.excluded_runs) == 1 and d.excluded_runs[0]['step_index'] == 99
    assert 'pressure_bar' in d.excluded_runs[0]['reason']


def test_aborted_applications_are_left_out_and_counted(tmp_path):
    """Two applications STOPPED and CUT_SHORT in runs.csv: not read as runs, counted and named; the rest as without."""
    import csv

    from gap_diagnosis.inputs import read_campaign

    solve, effects = engine_solver()
    camp = simulate_campaign(grid_steps([2.0, 3.0, 4.0, 5.0], [45.0, 80.0]), {}, solve, effects, seed=2)
    ana, whole = tmp_path / 'analysis', tmp_path / 'whole'
    for d in (ana, whole):
        d.mkdir()
        write_events_csv(d / 'events.csv', camp.events)
    write_runs_csv(ana / 'runs.csv', camp)
    with (ana / 'runs.csv').open() as f:
        rows = list(csv.DictReader(f))
    squealing = [i for i, r in enumerate(rows) if r['squeal'] == '1']
    stopped, cut = squealing[0], squealing[1]
    rows[stopped]['outcome'] = 'STOPPED: operator stop'
    rows[cut]['outcome'] = 'CUT_SHORT: 1.20 s against a median application of 10.00 s'
    with (ana / 'runs.csv').open('w', newline='') as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    with (whole / 'runs.csv').open('w', newline='') as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(r for i, r in enumerate(rows) if i not in (stopped, cut))
    config = DiagnosisConfig(candidates=('material_damping',), bootstrap=20, forward_selection=False)
    d = diagnose(read_campaign([ana], 0.05), solve, effects, config)
    assert d.n_runs == len(rows) - 2
    assert [x['step_index'] for x in d.aborted_runs] == [int(rows[stopped]['step_index']), int(rows[cut]['step_index'])]
    assert d.aborted_runs[0]['outcome'].startswith('STOPPED')
    ref = diagnose(read_campaign([whole], 0.05), solve, effects, config)
    assert d.baseline.to_dict() == ref.baseline.to_dict()
    files = write(d, tmp_path / 'gap')
    assert json.loads(files['gap.json'].read_text())['campaign']['n_aborted_runs'] == 2
    assert '2 aborted application(s) left out' in files['report'].read_text()
