"""The engine held to the thesis's CEA (chapters 5-6), point by point. Numbers from config/cea/thesis.yaml."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from cea_predictor.calibration import squeal_mode
from cea_predictor.conditions import OperatingConditions
from cea_predictor.engine import CeaResult, solve

THESIS = yaml.safe_load((Path(__file__).resolve().parents[3] / 'config' / 'cea' / 'thesis.yaml').read_text())
TOL = THESIS['baseline']['frequency_tolerance_pct'] / 100.0
DISC_HZ = float(THESIS['baseline']['disc_mode_hz'])


def at(p: float, mu: float = 0.4, rpm: float = 45.0, **kw: str) -> CeaResult:
    """Solve at pressure p [bar], mu, speed [rpm] and pad design."""
    return solve(OperatingConditions(p, rpm, mu, **kw))


def squeal_real(result: CeaResult) -> float:
    """Real part [1/s] of the disc-dominated mode in the 3.3-3.8 kHz window (the thesis's selected mode)."""
    mode = squeal_mode(result)
    assert mode is not None, 'no disc-dominated mode between 3.3 and 3.8 kHz'
    return mode.real_part_per_s


@pytest.fixture(scope='module')
def baseline() -> CeaResult:
    """The baseline CEA: 4 bar, 45 rpm, mu 0.4, set A, no slot."""
    return at(4.0)


def test_baseline_disc_mode_unstable_near_3514(baseline: CeaResult) -> None:
    """An unstable disc-dominated (5ND) mode lies within 3 % of 3,514 Hz."""
    disc = [m for m in baseline.unstable if m.label.startswith('disc') and abs(m.frequency_hz / DISC_HZ - 1) <= TOL]
    assert disc, [(round(m.frequency_hz), m.label) for m in baseline.unstable]
    assert disc[0].label == 'disc 5ND'
    assert disc[0].disc_participation > 0.5


def test_squeal_mode_is_the_unstable_partner_of_the_merged_pair(baseline: CeaResult) -> None:
    """At the baseline the 5ND doublet has merged (one frequency, opposite real parts): the growing one is picked."""
    pair = [m for m in baseline.modes if m.label == 'disc 5ND']
    assert len(pair) == 2
    assert abs(pair[0].frequency_hz - pair[1].frequency_hz) < 0.01
    assert min(m.real_part_per_s for m in pair) < -1.0 < 1.0 < max(m.real_part_per_s for m in pair)
    mode = baseline.squeal_mode(near_hz=3514.0)
    assert mode is not None
    assert mode.unstable
    assert mode.real_part_per_s == max(m.real_part_per_s for m in pair)
    assert squeal_mode(baseline) == mode


def test_baseline_clip_modes_unstable_beside_it(baseline: CeaResult) -> None:
    """The six clip modes of Fig. 5.8 are unstable and labelled 'clip'; seven unstable modes in all."""
    assert len(baseline.unstable) == len(THESIS['baseline']['unstable_modes_hz'])
    clips = [m for m in baseline.unstable if m.label == 'clip']
    assert len(clips) == 6


@pytest.mark.parametrize('f_thesis', THESIS['baseline']['unstable_modes_hz'])
def test_each_thesis_unstable_mode_is_reproduced(baseline: CeaResult, f_thesis: float) -> None:
    """Every unstable frequency of Fig. 5.8 has an unstable mode of the engine within 3 %."""
    nearest = min(baseline.unstable, key=lambda m: abs(m.frequency_hz - f_thesis))
    assert abs(nearest.frequency_hz / f_thesis - 1.0) <= TOL, (f_thesis, nearest)


def test_unstable_count_does_not_fall_with_mu() -> None:
    """Fig. 5.9: over mu 0.2-0.6 the number of unstable modes never falls as mu rises (7 at 0.4)."""
    counts = [len(at(4.0, mu).unstable) for mu in THESIS['friction_sweep']['mu']]
    assert counts == sorted(counts), counts
    assert counts[2] == 7
    assert counts[-1] > counts[0]


@pytest.mark.parametrize('p', THESIS['pressure_sweep']['disc_mode_unstable_bar'])
def test_disc_mode_unstable_in_the_pressure_window(p: float) -> None:
    """Fig. 6.1: the ~3.5 kHz disc mode is unstable at 3 and 4 bar."""
    assert squeal_real(at(p)) > 0.1


@pytest.mark.parametrize('p', THESIS['pressure_sweep']['disc_mode_stable_bar'])
def test_disc_mode_stable_outside_the_window(p: float) -> None:
    """Fig. 6.1: outside 3-4 bar (2, 5, 6 bar) the disc mode is stable."""
    assert squeal_real(at(p)) <= 0.1


def test_disc_mode_frequency_rises_with_pressure() -> None:
    """Fig. 6.1: the selected mode's frequency at 4 bar is above that at 3 bar (thesis: +10 Hz)."""
    f3, f4 = squeal_mode(at(3.0)).frequency_hz, squeal_mode(at(4.0)).frequency_hz
    assert f4 > f3


@pytest.mark.parametrize('pad_set', THESIS['material_sets']['suppress'])
def test_sets_b_and_c_suppress_the_disc_mode(pad_set: str) -> None:
    """Fig. 6.2: with friction-material sets B and C the 3,514 Hz instability is gone."""
    assert squeal_real(at(4.0, pad_set=pad_set)) <= 0.1


@pytest.mark.xfail(
    strict=True,
    reason='not reproduced (docs/cea.md): in this model a stiffer friction layer moves '
    'the instability window to lower pressure, so set D loses the 4-bar instability',
)
def test_set_d_raises_the_real_part() -> None:
    """Fig. 6.2: set D (Ez +11 %) raises the disc mode's real part over set A."""
    assert squeal_real(at(4.0, pad_set='D')) > squeal_real(at(4.0))


@pytest.mark.parametrize('slot', ['center', 'double'])
def test_slots_lower_the_real_part(slot: str) -> None:
    """Fig. 6.4 (4 bar, 80 rpm, mu 0.6): both slot designs lower the disc mode's real part."""
    base = squeal_real(at(4.0, 0.6, 80.0))
    assert base > 0.1
    assert squeal_real(at(4.0, 0.6, 80.0, slot=slot)) < base
