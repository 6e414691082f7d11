"""`brake-bench demo --model FILE` on the second brake: its truth is that brake's CEA, its events the model's modes."""

from __future__ import annotations

import csv
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from brake_bench.commands.demo import THESIS_GAP_KEYS, model_truth
from brake_bench_drivers.plant.truth import CeaTruth, default_truth_path, truth_from_mapping
from cea_predictor.conditions import OperatingConditions
from cea_predictor.engine import solve
from cea_predictor.model import BrakeModel, default_model_path

SECOND_BRAKE = Path(__file__).resolve().parents[3] / 'cea_predictor' / 'test' / 'data' / 'second_brake.yaml'
SCATTER_HZ = 120.0  # 3 sigma of the plant's per-application frequency scatter (SquealConfig: 40 Hz)


def _predicted_hz(pressure_bar: float) -> list[float]:
    """The second brake's unstable modes in the detector's band at a contact pressure, 45 rpm, mu 0.4."""
    result = solve(OperatingConditions(pressure_bar, 45.0, 0.4), model=BrakeModel.load(SECOND_BRAKE))
    return [m.frequency_hz for m in result.unstable if m.frequency_hz >= 1250.0]


def test_model_truth_keeps_the_bench_terms_and_drops_the_thesis_gap() -> None:
    """The thesis bench's gap (effects, frequency shifts, occasional pads) is not carried to another brake."""
    base = yaml.safe_load(default_truth_path().read_text())
    truth = model_truth(base, SECOND_BRAKE)
    engine = truth['cea_engine']
    assert truth['model'] == 'cea_engine' and engine['brake_model'] == str(SECOND_BRAKE)
    assert not set(THESIS_GAP_KEYS) & set(engine)
    for key in ('growth_scale', 'growth_offset_per_s', 'pressure_loss_bar', 'speed_windows_rpm'):
        assert engine[key] == base['cea_engine'][key]
    assert 'effects' in base['cea_engine']  # the default truth itself is untouched


def test_model_truth_on_the_thesis_brakes_own_file_keeps_its_gap() -> None:
    """--model config/brakes/thesis_lcv.yaml is the default demo's brake: the bench's measured gap stays."""
    base = yaml.safe_load(default_truth_path().read_text())
    engine = model_truth(base, default_model_path())['cea_engine']
    for key in THESIS_GAP_KEYS:
        assert engine[key] == base['cea_engine'][key]


def test_model_truth_grows_the_modes_the_second_brake_predicts() -> None:
    """At 4 bar / 45 rpm every mode the model predicts unstable in the band grows in the truth (none is damped)."""
    truth = truth_from_mapping(model_truth(yaml.safe_load(default_truth_path().read_text()), SECOND_BRAKE))
    assert isinstance(truth, CeaTruth)
    contact = 4.0 - truth.pressure_loss_bar
    growing = [m.frequency_hz for m in truth.modes(4.0, 45.0, 35.0) if m.growth_per_s > 0.0]
    predicted = _predicted_hz(contact)
    assert len(predicted) == 5
    for f in predicted:
        assert min(abs(g - f) for g in growing) < 1.0, (f, growing)


@pytest.mark.dds
def test_demo_on_the_second_brake_has_events_at_its_predicted_modes(tmp_path: Path) -> None:
    """The whole demo graph on the second brake: its events lie at the model's unstable frequencies.

    The second brake's unstable modes are clip modes (disc participation < 1 %): the accelerometer on the back
    plate records them, the microphone hears no squeal, as the model predicts.
    """
    out = tmp_path / 'demo'
    done = subprocess.run(  # its own process: the demo's session shuts its rclpy context down at the end
        [sys.executable, '-m', 'brake_bench.cli', 'demo', '--model', str(SECOND_BRAKE), '--out', str(out)],  # 2x
        capture_output=True,
        text=True,
        timeout=900,
        check=False,
    )
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    with (out / 'analysis' / 'vibration_events.csv').open() as handle:
        events = [r for r in csv.DictReader(handle) if r['harmonic_order'] == '1']
    by_step = {int(r['step_index']) for r in events}
    assert by_step == {1, 2, 3}  # 80 rpm 4 bar, 45 rpm 3.8 bar, 45 rpm 4 bar; none at 2 bar (step 0)
    predicted = _predicted_hz(3.8)
    for r in events:
        f = float(r['frequency_hz'])
        assert min(abs(f - p) for p in predicted) < SCATTER_HZ, (f, predicted)
    strongest = max(events, key=lambda r: float(r['peak_spl_db']))
    assert min(abs(float(strongest['frequency_hz']) - p) for p in predicted) < SCATTER_HZ
    summary = (out / 'analysis' / 'report.md').read_text()
    assert 'No squeal found.' in summary
