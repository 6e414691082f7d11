"""The validation's controls (config/sim/truth.yaml gap_controls) and the independent generator (issue 14)."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

from gap_diagnosis.chain import MEASUREMENT, OBSERVATION, PRESSURE_OFFSET, SPEED_GAIN, TEMPERATURE_OFFSET
from gap_diagnosis.errors import GapError
from gap_diagnosis.simulation.controls import load_controls


def test_the_truth_file_holds_a_control_of_every_kind_the_issue_names():
    """No effect, non-candidate physics, each measurement-chain error, other hearing, two causes at once."""
    from gap_diagnosis.validation.kinds import kind_specs

    c = load_controls()
    assert not c['none'].effects and c['none'].negative
    assert set(c['clip_preload'].effects) == {'clip_preload'} and c['clip_preload'].negative
    assert set(c['gyroscopic'].effects) == {'disc_gyroscopic'} and c['gyroscopic'].negative
    specs = {s.name: s for s in kind_specs(0, c, 1, 1, {})}
    assert set(specs['pressure_offset'].chain_truth) == {PRESSURE_OFFSET}
    assert set(specs['temperature_offset'].chain_truth) == {TEMPERATURE_OFFSET}
    assert set(specs['speed_gain'].chain_truth) == {SPEED_GAIN}
    assert c['radiation_steep'].radiation_exponent == 2.0 and OBSERVATION in c['radiation_steep'].expect
    two = c['two_causes']
    assert two.effects and two.recorded.pressure_offset_bar != 0.0 and not two.negative
    assert c['pressure_offset'].accepts(PRESSURE_OFFSET, MEASUREMENT)
    assert not c['pressure_offset'].accepts('observation_min_growth', OBSERVATION)
    assert c['radiation_steep'].accepts('observation_min_growth', OBSERVATION)  # the class is right
    assert not c['none'].accepts('material_damping', 'physics')


@pytest.mark.parametrize(
    ('text', 'needle'),
    [
        ('gap_controls: {x: {expect: [damping]}}', "gap_controls.x.expect = ['damping']"),
        ('gap_controls: {x: {expect: none, effects: {clip_preload: 2.0}}}', 'gap_controls.x.effects.clip_preload'),
        ('gap_controls: {x: {expect: none, recorded: {pressure_gain: 1.1}}}', "unknown field 'pressure_gain'"),
        ('gap_controls: {x: {expect: none, radiation_exponent: nope}}', "radiation_exponent = 'nope'"),
    ],
)
def test_a_bad_control_is_refused_naming_file_field_and_value(tmp_path, text, needle):
    path = tmp_path / 'truth.yaml'
    path.write_text(text + '\n')
    with pytest.raises(GapError, match=r'truth\.yaml') as exc:
        load_controls(path)
    assert needle in str(exc.value)


def test_the_independent_generator_imports_nothing_of_the_diagnosis():
    """Only the CEA engine, numpy and the standard library: it cannot share the diagnosis's assumptions."""
    import gap_diagnosis.validation.independent as gen

    tree = ast.parse(Path(gen.__file__).read_text())
    names = {a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names}
    names |= {n.module or '' for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)}
    roots = {n.split('.')[0] for n in names}
    assert roots <= {'__future__', 'csv', 'math', 'collections', 'dataclasses', 'pathlib', 'numpy', 'cea_predictor'}


def test_a_no_effect_campaign_of_the_independent_generator_names_no_physics_and_leaves_out_its_stopped_run():
    """Its tables by the measured path: one STOPPED application of 40 left out; no candidate effect named."""
    from gap_diagnosis.diagnosis import DiagnosisConfig
    from gap_diagnosis.prediction import engine_solver
    from gap_diagnosis.validation.kinds import independent_trial, kind_specs

    solve, effects = engine_solver()
    (spec,) = kind_specs(0, {'none': load_controls()['none']}, 1, 5, effects)
    r = independent_trial(spec, solve, effects, DiagnosisConfig(bootstrap=30), n_applications=40)
    assert r.n_runs == 39
    assert not r.false_attribution and r.answer_class != 'physics'
    assert r.correct


def _independent(physics: dict[str, float], pressure_offset_bar: float, seed: int, bootstrap: int = 100):
    """The blind diagnosis of an independent-generator campaign (60 applications, its default radiation)."""
    import tempfile

    from gap_diagnosis.diagnosis import DiagnosisConfig, diagnose
    from gap_diagnosis.inputs import read_campaign
    from gap_diagnosis.prediction import engine_solver
    from gap_diagnosis.validation.independent import Chain, generate

    solve, effects = engine_solver()
    with tempfile.TemporaryDirectory() as tmp:
        out = generate(Path(tmp), physics, seed=seed, n_applications=60, chain=Chain(pressure_offset_bar, 0.0, 1.0))
        campaign = read_campaign([out], 0.05)
    return diagnose(campaign, solve, effects, DiagnosisConfig(bootstrap=bootstrap))


def test_a_pressure_offset_the_unheard_modes_would_absorb_is_the_measurement_on_top_of_the_observation():
    """Independent generator, recorded pressure 0.5 bar high, the clip modes never heard (its radiation).

    As rivals the radiation threshold (60 % of the gap) absorbed the offset (12 % alone); fitted on top of it
    the offset explains half of what is left: the answer is the measurement, its value within 10 % of its
    range, the observation account beside it.
    """
    from gap_diagnosis.chain import MIN_RADIATION, chain_effects

    d = _independent({}, 0.5, seed=11)
    assert d.answer['class'] == MEASUREMENT
    assert d.decision.identified[0] == PRESSURE_OFFSET and MIN_RADIATION in d.decision.identified
    assert d.model is not None
    (fitted,) = [p for p in d.model.parameters if p.effect == PRESSURE_OFFSET]
    info = chain_effects()[PRESSURE_OFFSET]
    assert fitted.unit == 'bar' and abs(fitted.value - 0.5) <= 0.1 * (info.high - info.low)
    parts = d.answer['by_class']
    assert isinstance(parts, list)
    assert {(p['class'], p['status']) for p in parts[:2]} == {(MEASUREMENT, 'identified'), (OBSERVATION, 'identified')}


def test_the_gyroscopic_terms_are_not_given_to_the_best_proxy_whose_share_is_not_sure():
    """Independent generator, disc_gyroscopic 0.8 (not a candidate): pad_scatter +300 Hz would explain 10 %.

    Its interval reaches 7 % (5 % less the penalty): the share_low guard refuses it, the answer is no physics.
    """
    from gap_diagnosis.guards import SHARE_LOW

    d = _independent({'disc_gyroscopic': 0.8}, 0.0, seed=11)
    assert d.answer['class'] != 'physics'
    assert d.decision.refusal is not None and d.decision.refusal.guard == SHARE_LOW
