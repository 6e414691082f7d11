"""Tests of the truth models behind the plant."""

from __future__ import annotations

import itertools

import pytest

from brake_bench_drivers.errors import DriverError
from brake_bench_drivers.plant.truth import InstabilityMap, TruthMode, load_truth, truth_from_mapping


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
        InstabilityMap.from_list(
            [
                {
                    'label': 'x',
                    'frequency_hz': 1000,
                    'disc_participation': 0.5,
                    'growth_max_per_s': 10,
                    'pressure_bar': [4, 3, 5],
                    'speed_rpm': [0, 1, 2],
                }
            ]
        )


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

    def key(f: float, g: float, label: str) -> tuple[float, float, str]:
        return (round(f, 6), round(g, 6), label)

    assert sorted(key(m.frequency_hz, m.growth_per_s, m.label) for m in modes) == sorted(
        key(m.frequency_hz, 2.0 * m.real_part_per_s - 1.0, m.label) for m in engine
    )
    # frequency order, except that the two members of a near-degenerate doublet come most unstable first
    doublets = 0
    for a, b in itertools.pairwise(modes):
        if abs(a.frequency_hz - b.frequency_hz) < 15.0 and a.label == b.label:
            doublets += 1
            assert a.growth_per_s >= b.growth_per_s
    assert doublets > 0
    disc = max((m for m in modes if m.label == 'disc 5ND'), key=lambda m: m.growth_per_s)
    assert disc.growth_per_s == pytest.approx(2.0 * 21.6 - 1.0, abs=1.0)


def test_cea_truth_grid_interpolates_between_engine_points() -> None:
    """On the grid the truth equals the engine at grid points and interpolates linearly between them."""
    pytest.importorskip('cea_predictor.engine')
    from brake_bench_drivers.plant.truth import CeaTruth

    effects = {'material_damping': 0.0008}
    exact = CeaTruth(effects, method='exact')
    grid = CeaTruth(effects, method='modal', pressure_step_bar=0.1, temperature_step_c=10.0)
    for ours, theirs in zip(grid.modes(3.7, 50.0, 40.0), exact.modes(3.7, 50.0, 40.0), strict=True):
        assert ours.frequency_hz == pytest.approx(theirs.frequency_hz, abs=0.5)
        assert ours.growth_per_s == pytest.approx(theirs.growth_per_s, abs=0.5)
    lo, hi, mid = grid.modes(3.7, 50.0, 40.0), grid.modes(3.8, 50.0, 40.0), grid.modes(3.725, 50.0, 40.0)
    for a, b, m in zip(lo, hi, mid, strict=True):
        assert m.growth_per_s == pytest.approx(0.75 * a.growth_per_s + 0.25 * b.growth_per_s)
        assert m.frequency_hz == pytest.approx(0.75 * a.frequency_hz + 0.25 * b.frequency_hz)


def test_cea_truth_occasional_mode_comes_from_the_other_pads() -> None:
    """The occasional mode is the most unstable mode of its label and band solved with the other pads' effects."""
    pytest.importorskip('cea_predictor.engine')
    from brake_bench_drivers.plant.truth import CeaTruth

    other = {'material_damping': 0.0008, 'pad_compressibility': 0.1}
    truth = CeaTruth(
        {'material_damping': 0.0008},
        occasional={'label': 'disc 4ND', 'band_hz': [2500, 2900], 'effects': other, 'occurrence_probability': 0.35},
    )
    modes = truth.modes(3.9, 50.0, 35.0)
    assert [m.occurrence_probability for m in modes[:-1]] == [1.0] * (len(modes) - 1)
    extra = modes[-1]
    assert extra.label == 'disc 4ND' and extra.occurrence_probability == 0.35
    expected = max(
        (m for m in CeaTruth(other).modes(3.9, 50.0, 35.0) if m.label == 'disc 4ND' and 2500 <= m.frequency_hz <= 2900),
        key=lambda m: m.growth_per_s,
    )
    assert extra.frequency_hz == pytest.approx(expected.frequency_hz)
    assert extra.growth_per_s == pytest.approx(expected.growth_per_s)
    with pytest.raises(DriverError, match='occurrence_probability'):
        CeaTruth(
            {}, occasional={'label': 'disc 4ND', 'band_hz': [2500, 2900], 'effects': {}, 'occurrence_probability': 1.5}
        )


def test_truth_file_engine_effects_are_valid_for_the_engine() -> None:
    """The cea_engine section names known effects with values inside their documented ranges."""
    effects_mod = pytest.importorskip('cea_predictor.effects')
    import yaml

    from brake_bench_drivers.plant.truth import default_truth_path

    section = yaml.safe_load(default_truth_path().read_text())['cea_engine']
    active = effects_mod.check_effects(section['effects'])
    assert active  # the truth differs from the baseline
    assert all(effects_mod.EFFECTS[name].candidate for name in active)


def test_cea_truth_bench_terms() -> None:
    """Pressure loss, speed bands and frequency shift act as documented on the engine's modes."""
    pytest.importorskip('cea_predictor.engine')
    from brake_bench_drivers.plant.truth import CeaTruth

    plain = CeaTruth({})
    bench = CeaTruth(
        {},
        pressure_loss_bar=0.5,
        speed_windows_rpm=[[30, 50, 90]],
        speed_damping_per_s=10.0,
        frequency_shift_hz={'disc': -100.0},
    )
    ref = plain.modes(3.5, 50.0, 35.0)  # what the bench sees at 4.0 bar line pressure and 50 rpm (peak)
    got = bench.modes(4.0, 50.0, 35.0)
    for r, g in zip(ref, got, strict=True):
        assert g.growth_per_s == pytest.approx(r.growth_per_s)
        assert g.frequency_hz == pytest.approx(r.frequency_hz - (100.0 if r.label.startswith('disc') else 0.0))
    outside = bench.modes(4.0, 150.0, 35.0)
    assert all(m.growth_per_s <= 0.0 for m in outside)
    edge = bench.modes(4.0, 70.0, 35.0)  # margin 1 - (20/40)^2 = 0.75 of the unstable growth
    unstable = [(r, g) for r, g in zip(plain.modes(3.5, 70.0, 35.0), edge, strict=True) if r.growth_per_s > 0]
    assert unstable
    for r, g in unstable:
        assert g.growth_per_s == pytest.approx(0.75 * r.growth_per_s)


def test_cea_truth_slots_keep_their_labels_across_pressure() -> None:
    """A slot is the k-th mode of one label: the rising pad modes do not move the disc mode to another slot."""
    pytest.importorskip('cea_predictor.engine')
    from brake_bench_drivers.plant.truth import CeaTruth

    truth = CeaTruth({'material_damping': 0.0008}, pressure_step_bar=0.05, temperature_step_c=10.0)
    low, high = truth.modes(0.0, 50.0, 30.0), truth.modes(3.8, 50.0, 30.0)
    assert [m.label for m in low] == [m.label for m in high]
    disc = [i for i, m in enumerate(high) if m.label == 'disc 5ND']
    assert len(disc) == 2
    assert high[disc[0]].growth_per_s > 0.0 > high[disc[1]].growth_per_s  # unstable member in the first slot
    assert high[disc[0]].disc_participation > 0.9
    # the plant reads disc shares once (its first, 0 bar answer): the truth gives those of its reference point
    assert [m.disc_participation for m in low] == [m.disc_participation for m in high]


def test_cea_truth_speed_band_pressure_loss() -> None:
    """A band's 4th value lowers (negative) or raises the contact pressure the engine sees inside that band."""
    pytest.importorskip('cea_predictor.engine')
    from brake_bench_drivers.plant.truth import CeaTruth

    plain = CeaTruth({})
    bands = CeaTruth({}, pressure_loss_bar=0.2, speed_windows_rpm=[[30, 50, 90], [250, 338, 420, -0.4]])
    for ref, got in zip(plain.modes(4.2, 338.0, 35.0), bands.modes(4.0, 338.0, 35.0), strict=True):
        assert got.growth_per_s == pytest.approx(ref.growth_per_s)
    for ref, got in zip(plain.modes(3.8, 50.0, 35.0), bands.modes(4.0, 50.0, 35.0), strict=True):
        assert got.growth_per_s == pytest.approx(ref.growth_per_s)
    with pytest.raises(DriverError, match='speed_windows_rpm'):
        CeaTruth({}, speed_windows_rpm=[[30, 50, 90, 0.1, 2.0]])


def test_cea_truth_speed_growth_is_added_inside_the_bands() -> None:
    """speed_growth_per_s adds its interpolated growth to the friction-driven modes, 0 outside its speed range."""
    pytest.importorskip('cea_predictor.engine')
    from brake_bench_drivers.plant.truth import CeaTruth

    band = [[30, 50, 200], [250, 338, 420]]
    plain = CeaTruth({}, speed_windows_rpm=band)
    added = CeaTruth({}, speed_windows_rpm=band, speed_growth_per_s=[[50, 0.0], [60, -4.0], [100, -20.0]])
    for speed, extra in ((45.0, 0.0), (50.0, 0.0), (55.0, -2.0), (60.0, -4.0), (80.0, -12.0), (338.0, 0.0)):
        ref, got = plain.modes(4.0, speed, 35.0), added.modes(4.0, speed, 35.0)
        unstable = [(r, g) for r, g in zip(ref, got, strict=True) if r.growth_per_s > 0.0]
        assert unstable, speed
        for r, g in unstable:
            assert g.growth_per_s == pytest.approx(r.growth_per_s + extra)
        for r, g in zip(ref, got, strict=True):
            if r.growth_per_s <= 0.0:  # stable modes stay as they are
                assert g.growth_per_s == r.growth_per_s
    for bad in ([[60, -1.0], [50, 0.0]], [[50]], [[50, 'fast']], [[50, float('nan')]]):
        with pytest.raises(DriverError, match='speed_growth_per_s'):
            CeaTruth({}, speed_growth_per_s=bad)


def test_default_truth_narrows_the_pressure_window_above_50_rpm() -> None:
    """The thesis's squeal thins out with speed: 3.3-4.3 bar at 40-50 rpm, only 3.5-4.0 bar at 60-85, none at 100."""
    pytest.importorskip('cea_predictor.engine')
    truth = load_truth()

    def growth(p: float, v: float) -> float:
        return max(m.growth_per_s for m in truth.modes(p, v, 35.0) if m.label == 'disc 5ND')

    for v in (40.0, 45.0, 50.0):
        assert all(growth(p, v) > 2.0 for p in (3.3, 3.5, 3.8, 4.0, 4.3))
    for v in (60.0, 70.0, 80.0):
        assert all(growth(p, v) > 5.0 for p in (3.5, 3.8, 4.0))  # the demo's 4.0 bar / 80 rpm squeals
        assert all(growth(p, v) < 1.0 for p in (3.3, 4.3))
    assert max(growth(p, 100.0) for p in (3.3, 3.5, 3.7, 3.8, 4.0, 4.3)) < 0.0


def test_default_truth_is_the_engine_and_makes_the_thesis_gap() -> None:
    """Default truth = engine + effects: 5ND near 3400 Hz unstable at 3.9 bar / 50 rpm, 7 -> 2 unstable modes.

    The baseline CEA at the thesis point (4 bar, 45 rpm, mu 0.4) has 7 unstable modes (disc 5ND at ~3528 Hz and
    six clip modes); the truth keeps the disc mode (shifted to ~3400 Hz) and one clip mode (881 Hz, below the
    SAE J2521 band, no disc participation: inaudible), and is stable at 2.5, 5.5 bar and at 150 rpm.
    """
    engine = pytest.importorskip('cea_predictor.engine')
    from cea_predictor.conditions import OperatingConditions

    truth = load_truth()
    assert truth.name == 'cea_engine'
    assert len(engine.solve(OperatingConditions(4.0, 45.0, 0.4)).unstable) == 7
    unstable = [m for m in truth.modes(4.0, 45.0, 35.0) if m.growth_per_s > 0.0 and m.occurrence_probability == 1.0]
    assert sorted(m.label for m in unstable) == ['clip', 'disc 5ND']
    clip = next(m for m in unstable if m.label == 'clip')
    assert clip.frequency_hz < 1250.0 and clip.disc_participation < 0.01

    def disc(p: float, v: float) -> TruthMode:
        return max((m for m in truth.modes(p, v, 35.0) if m.label == 'disc 5ND'), key=lambda m: m.growth_per_s)

    assert disc(3.9, 50.0).growth_per_s > 10.0
    assert 3350.0 < disc(3.9, 50.0).frequency_hz < 3450.0
    assert disc(2.5, 50.0).growth_per_s < 0.0
    assert disc(5.5, 50.0).growth_per_s < 0.0
    assert disc(3.9, 150.0).growth_per_s < 0.0
    assert disc(3.5, 338.0).growth_per_s > 0.0
    rare = [m for m in truth.modes(3.9, 50.0, 35.0) if m.occurrence_probability < 1.0]
    assert len(rare) == 1 and rare[0].growth_per_s > 0.0 and 2300.0 < rare[0].frequency_hz < 2500.0
    assert all(m.growth_per_s < 0.0 for m in truth.modes(3.3, 50.0, 35.0) if m.occurrence_probability < 1.0)
