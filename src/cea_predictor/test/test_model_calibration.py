"""Model calibration on EMA: the thesis brake rebuilt from its EMA tables, a second brake from simulated tests.

The second brake goes the user's way: simulated hammer tests (UFF 58) -> EMA -> modes.csv -> calibration.
"""

from __future__ import annotations

import copy
import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml

from bench_config import config_path
from cea_predictor.brake_modes import component_modes
from cea_predictor.calibration import get_path, set_path
from cea_predictor.conditions import OperatingConditions
from cea_predictor.engine import solve
from cea_predictor.errors import CeaError
from cea_predictor.model import BrakeModel
from cea_predictor.model_calibration import EmaModes, calibrate

DATA = Path(__file__).parent / 'data'
THESIS = yaml.safe_load(config_path('cea', 'thesis.yaml').read_text())
BASELINE = OperatingConditions(4.0, 45.0, 0.4)


def unstable_hz(params: dict) -> np.ndarray:
    return np.array([m.frequency_hz for m in solve(BASELINE, model=BrakeModel(params)).unstable])


def table(freqs: list[float], source: str) -> EmaModes:
    f = np.array(sorted(float(v) for v in freqs))
    return EmaModes(f, np.full(f.size, np.nan), source)


def thesis_params() -> dict:
    return copy.deepcopy(dict(BrakeModel.load().params))


def test_thesis_ema_rebuilds_the_thesis_brake() -> None:
    today = unstable_hz(thesis_params())
    assert today.size == 7
    start = thesis_params()  # a wrong start: every component frequency +10 %, pad Ez +20 %, clip cells +8 %
    for c in ('disc', 'pad', 'caliper', 'carrier'):
        for m in component_modes(start, c):
            set_path(start, m.path, 1.1 * m.frequency_hz)
    set_path(start, 'pad.modulus_z_pa', 1.2 * get_path(start, 'pad.modulus_z_pa'))
    for cell in start['clips']['cells']:
        cell['frequency_hz'] *= 1.08
    ema = THESIS['ema_free_free_hz']
    cal = calibrate(
        start,
        {c: table(ema[c], f'thesis {c}') for c in ('disc', 'pad', 'caliper', 'carrier')},
        table(THESIS['assembly_2bar_hz'], 'thesis assembly'),
        2.0,
        THESIS['baseline']['unstable_modes_hz'],
    )
    for c in ('disc', 'pad', 'caliper', 'carrier'):
        assert [m.frequency_hz for m in component_modes(cal.params, c)] == sorted(float(f) for f in ema[c])
    rebuilt = unstable_hz(cal.params)
    assert rebuilt.size == 7
    np.testing.assert_allclose(rebuilt, today, rtol=0.005)
    asm = [r for r in cal.rows if r.stage == 'assembly']
    assert len(asm) == 3 and all(abs(r.error_pct) < 5.0 for r in asm)  # the thesis's own FE-vs-EMA criterion


def test_unidentifiable_joint_is_refused_with_the_reason() -> None:
    ema = THESIS['ema_free_free_hz']
    with pytest.raises(CeaError, match=r'carrier\.abutment_stiffness_n_per_m: a 10 % change moves .* cannot identify'):
        calibrate(
            thesis_params(),
            {'pad': table(ema['pad'], 'pad')},
            table(THESIS['assembly_2bar_hz'], 'thesis assembly'),
            fit=('carrier.abutment_stiffness_n_per_m',),
        )
    with pytest.raises(CeaError, match=r'2 caliper test modes for 8 model modes'):
        calibrate(thesis_params(), {'caliper': table([1836, 2812], 'caliper')})


def second_brake() -> dict:
    """The thesis brake changed as test/data/second_brake_changes.yaml says, with EMA damping ratios."""
    params = thesis_params()
    changes = yaml.safe_load((DATA / 'second_brake_changes.yaml').read_text())['factors']
    for path, factor in changes.items():
        if path == 'clips.cells.frequency_hz':
            for cell in params['clips']['cells']:
                cell['frequency_hz'] = float(cell['frequency_hz']) * factor
            continue
        value = get_path(params, path)
        if isinstance(value, list):
            set_path(params, path, 0.0)  # replaced below as a whole list
            params_node = get_path(params, path.rsplit('.', 1)[0])
            params_node[path.rsplit('.', 1)[1]] = [float(v) * factor for v in value]
        else:
            set_path(params, path, float(value) * factor)
    damping = {}
    for c, z in (('disc', 0.0012), ('pad', 0.02), ('caliper', 0.005), ('carrier', 0.003)):
        for k, m in enumerate(component_modes(params, c)):
            damping[m.path] = z * (1.0 + 0.1 * (k % 3))
    params['damping_ratios'] = damping
    return params


@pytest.fixture(scope='module')
def second_brake_run(tmp_path_factory: pytest.TempPathFactory) -> dict:
    from cea_predictor.ema_inputs import read_components, read_test_modes
    from cea_predictor.hammer_campaign import write_tests
    from modal_analysis.analysis import analyze
    from modal_analysis.outputs import write_all
    from modal_analysis.poles import StabilitySettings

    root = tmp_path_factory.mktemp('second_brake')
    truth = second_brake()
    tests = write_tests(truth, root / 'tests')
    bands = {'disc': (500.0, 9000.0), 'pad': (2500.0, 9000.0), 'caliper': (1000.0, 7000.0)}
    bands |= {'carrier': (700.0, 7000.0), 'assembly': (800.0, 5500.0)}
    for name, path in tests.items():
        lo, hi = bands[name]
        result = analyze([path], stability=StabilitySettings(lower_hz=lo, upper_hz=hi))
        out = root / ('components' if name != 'assembly' else '') / name
        write_all(result, out)
        if (path.parent / 'points.yaml').is_file():
            shutil.copy(path.parent / 'points.yaml', out / 'points.yaml')
    components = read_components(root / 'components')
    assembly = read_test_modes(root / 'assembly')
    baseline = unstable_hz(truth).tolist()
    cal = calibrate(thesis_params(), components, assembly, 2.0, baseline)
    return {'truth': truth, 'cal': cal, 'components': components, 'assembly': assembly, 'root': root}


def test_second_brake_component_frequencies_and_damping(second_brake_run: dict) -> None:
    truth, cal = second_brake_run['truth'], second_brake_run['cal']
    for c in ('disc', 'pad', 'caliper', 'carrier'):
        want = [m.frequency_hz for m in component_modes(truth, c)]
        got = [float(get_path(cal.params, m.path)) for m in component_modes(truth, c)]
        np.testing.assert_allclose(got, want, rtol=0.01, err_msg=c)
        for m in component_modes(truth, c):
            assert cal.params['damping_ratios'][m.path] == pytest.approx(truth['damping_ratios'][m.path], rel=0.2)


def test_second_brake_assembly_and_mac(second_brake_run: dict) -> None:
    cal = second_brake_run['cal']
    rows = [r for r in cal.rows if r.stage == 'assembly']
    assert len(rows) >= 6
    assert all(abs(r.error_pct) < 2.0 for r in rows)
    assert all(r.mac is not None and r.mac >= 0.9 for r in rows)
    truth = second_brake_run['truth']
    want = truth['pad']['modulus_z_pa']
    assert cal.params['pad']['modulus_z_pa'] == pytest.approx(want, rel=0.05)


def test_second_brake_baseline_unstable_modes(second_brake_run: dict) -> None:
    want = unstable_hz(second_brake_run['truth'])
    got = unstable_hz(second_brake_run['cal'].params)
    assert got.size == want.size
    np.testing.assert_allclose(got, want, rtol=0.01)
    # the second brake's disc 5ND mode is stable at the baseline: its frequency is checked as well
    truth = solve(BASELINE, model=BrakeModel(second_brake_run['truth'])).nearest(3600.0, 'disc 5ND')
    model = solve(BASELINE, model=BrakeModel(second_brake_run['cal'].params)).nearest(3600.0, 'disc 5ND')
    assert model.frequency_hz == pytest.approx(truth.frequency_hz, rel=0.01)
