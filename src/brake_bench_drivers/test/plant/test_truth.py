"""Tests of the truth models behind the plant."""

from __future__ import annotations

import pytest

from brake_bench_drivers.errors import DriverError
from brake_bench_drivers.plant.truth import InstabilityMap, load_truth, truth_from_mapping


def test_default_map_truth_dominant_mode_window() -> None:
    """The default map: the 5ND disc mode is unstable at 3.9 bar / 50 rpm, stable at 2.5 and 5.5 bar."""
    truth = load_truth(model='instability_map')
    def growth(p: float, v: float) -> float:
        return next(m.growth_per_s for m in truth.modes(p, v, 35.0) if m.label == 'disc 5ND')
    assert growth(3.9, 50.0) > 20.0
    assert growth(2.5, 50.0) < 0.0
    assert growth(5.5, 50.0) < 0.0
    assert growth(3.9, 120.0) < 0.0
    assert growth(3.9, 85.0) > 0.0


def test_map_frequency_drifts_with_pressure_and_temperature() -> None:
    """+20 Hz/bar and -0.4 Hz/degC around 3400 Hz at 4 bar, 35 degC."""
    truth = load_truth(model='instability_map')
    def freq(p: float, t: float) -> float:
        return next(m.frequency_hz for m in truth.modes(p, 50.0, t) if m.label == 'disc 5ND')
    assert freq(4.0, 35.0) == pytest.approx(3400.0)
    assert freq(3.5, 35.0) == pytest.approx(3390.0)
    assert freq(4.0, 60.0) == pytest.approx(3390.0)


def test_clip_modes_mostly_stable() -> None:
    """Of the six clip modes, at most one is unstable at the thesis CEA point (4 bar, 45 rpm)."""
    modes = load_truth(model='instability_map').modes(4.0, 45.0, 35.0)
    clips = [m for m in modes if m.label.startswith('clip')]
    assert len(clips) == 6
    assert sum(m.growth_per_s > 0 for m in clips) <= 1
    assert all(m.disc_participation <= 0.1 for m in clips)


def test_bad_map_entry_names_entry_and_key() -> None:
    """A window that is not ascending names the entry and the key."""
    with pytest.raises(DriverError, match=r'instability_map\[0\]\.pressure_bar'):
        InstabilityMap.from_list([{'label': 'x', 'frequency_hz': 1000, 'disc_participation': 0.5,
                                   'growth_max_per_s': 10, 'pressure_bar': [4, 3, 5], 'speed_rpm': [0, 1, 2]}])


def test_unknown_model_is_refused() -> None:
    """An unknown model name is refused naming it."""
    with pytest.raises(DriverError, match="'fem'"):
        truth_from_mapping({'model': 'fem'})


def test_cea_truth_maps_engine_modes_to_growth_rates() -> None:
    """The engine-backed truth keeps a fixed mode list and turns real parts into growth = scale * re - offset."""
    pytest.importorskip('cea_predictor.engine')
    from brake_bench_drivers.plant.truth import CeaTruth
    from cea_predictor.conditions import OperatingConditions
    from cea_predictor.engine import solve

    truth = CeaTruth({}, growth_scale=2.0, growth_offset_per_s=1.0, frequency_limit_hz=10000.0)
    modes = truth.modes(4.0, 45.0, 35.0)
    assert len(modes) == len(truth.modes(3.0, 80.0, 50.0))
    engine = [m for m in solve(OperatingConditions(4.0, 45.0, 0.4)).modes if 0.0 < m.frequency_hz <= 10000.0]
    assert len(modes) == len(engine)
    for ours, theirs in zip(modes, engine, strict=True):
        assert ours.frequency_hz == pytest.approx(theirs.frequency_hz)
        assert ours.growth_per_s == pytest.approx(2.0 * theirs.real_part_per_s - 1.0)
        assert ours.label == theirs.label


def test_truth_file_engine_effects_are_valid_for_the_engine() -> None:
    """The cea_engine section names known effects with values inside their documented ranges."""
    effects_mod = pytest.importorskip('cea_predictor.effects')
    import yaml

    from brake_bench_drivers.plant.truth import default_truth_path

    section = yaml.safe_load(default_truth_path().read_text())['cea_engine']
    active = effects_mod.check_effects(section['effects'])
    assert active   # the truth differs from the baseline
    assert all(effects_mod.EFFECTS[name].candidate for name in active)


def test_cea_truth_bench_terms() -> None:
    """Pressure loss, speed bands and frequency shift act as documented on the engine's modes."""
    pytest.importorskip('cea_predictor.engine')
    from brake_bench_drivers.plant.truth import CeaTruth

    plain = CeaTruth({})
    bench = CeaTruth({}, pressure_loss_bar=0.5, speed_windows_rpm=[[30, 50, 90]], speed_damping_per_s=10.0,
                     frequency_shift_hz={'disc': -100.0})
    ref = plain.modes(3.5, 50.0, 35.0)          # what the bench sees at 4.0 bar line pressure and 50 rpm (peak)
    got = bench.modes(4.0, 50.0, 35.0)
    for r, g in zip(ref, got, strict=True):
        assert g.growth_per_s == pytest.approx(r.growth_per_s)
        assert g.frequency_hz == pytest.approx(r.frequency_hz - (100.0 if r.label.startswith('disc') else 0.0))
    outside = bench.modes(4.0, 150.0, 35.0)
    assert all(m.growth_per_s <= 0.0 for m in outside)
    edge = bench.modes(4.0, 70.0, 35.0)          # margin 1 - (20/40)^2 = 0.75 of the unstable growth
    unstable = [(r, g) for r, g in zip(plain.modes(3.5, 70.0, 35.0), edge, strict=True) if r.growth_per_s > 0]
    assert unstable
    for r, g in unstable:
        assert g.growth_per_s == pytest.approx(0.75 * r.growth_per_s)
