"""Tests of test-matrix loading and validation."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
import yaml

from brake_bench.controller.matrix import PressureRamp, load_matrix, parse_matrix, resolve_matrix_path
from brake_bench.errors import BenchError

MATRICES = Path(__file__).resolve().parents[4] / 'config' / 'matrices'


def _minimal(**step: object) -> dict[str, object]:
    return {'name': 'm', 'steps': [{'speed_rpm': 45.0, 'pressure_bar': 4.0, **step}]}


@pytest.mark.parametrize('name', ['demo', 'thesis_campaign', 'ramp_0_5_bar'])
def test_shipped_matrices_load(name: str) -> None:
    """Every matrix under config/matrices/ loads and validates."""
    matrix = load_matrix(name, MATRICES)
    assert matrix.name == name
    assert matrix.steps
    assert [s.index for s in matrix.steps] == list(range(len(matrix.steps)))


def test_thesis_campaign_runs_speed_down_for_each_pressure() -> None:
    """The campaign follows Fig. 5.1: per pressure level, speed from the highest down, covering 3.3-4.3 bar."""
    matrix = load_matrix('thesis_campaign', MATRICES)
    pressures = sorted({s.pressure_bar for s in matrix.steps})
    assert pressures[0] <= 3.3 and pressures[-1] >= 4.3
    for p in pressures:
        speeds = [s.speed_rpm for s in matrix.steps if s.pressure_bar == p]
        assert speeds == sorted(speeds, reverse=True)
        assert speeds[-1] <= 40.0 and speeds[0] >= 90.0
    # pressure levels come one after another, each a contiguous block
    order = [s.pressure_bar for s in matrix.steps]
    assert order == sorted(order)


def test_ramp_matrix_is_fig_5_4() -> None:
    """The 0-5 bar ramp: 338 rpm, 50 s, 5 bar at most, 0.3 bar at the start, drained at the end."""
    (step,) = load_matrix('ramp_0_5_bar', MATRICES).steps
    assert step.speed_rpm == 338.0
    assert step.ramp is not None
    assert step.ramp.duration_s == 50.0
    assert step.pressure_bar == 5.0
    assert step.ramp.pressure_at(1.0) == pytest.approx(0.3)
    assert step.ramp.pressure_at(10.0) == pytest.approx(3.0 + (10.0 - 6.3) / (14.1 - 6.3))
    assert step.ramp.pressure_at(47.0) == 0.0


def test_ramp_interpolates_and_steps() -> None:
    """A repeated time is a step; between points the pressure is linear; outside it holds the end values."""
    ramp = PressureRamp((0.0, 1.0, 1.0, 3.0), (0.5, 0.5, 2.0, 4.0))
    assert ramp.pressure_at(-1.0) == 0.5
    assert ramp.pressure_at(0.99) == 0.5
    assert ramp.pressure_at(1.0) == 2.0
    assert ramp.pressure_at(2.0) == pytest.approx(3.0)
    assert ramp.pressure_at(9.0) == 4.0


def test_defaults_and_step_overrides() -> None:
    """Step keys override the matrix defaults, which override the built-in timing."""
    matrix = parse_matrix(
        {
            'name': 'm',
            'defaults': {'hold_s': 3.0, 'cool_below_c': 50.0},
            'steps': [{'speed_rpm': 45, 'pressure_bar': 4, 'hold_s': 7.5}, {'speed_rpm': 40, 'pressure_bar': 3}],
        }
    )
    assert matrix.steps[0].timing.hold_s == 7.5
    assert matrix.steps[1].timing.hold_s == 3.0
    assert matrix.steps[1].timing.cool_below_c == 50.0
    assert matrix.max_pressure_bar == 4.0
    assert matrix.max_speed_rpm == 45.0


@pytest.mark.parametrize(
    ('data', 'needle'),
    [
        ({'steps': [{'speed_rpm': 45, 'pressure_bar': 4}]}, 'name'),
        (_minimal(pressure_bar=-1.0), 'steps[0].pressure_bar must be > 0, got -1'),
        (_minimal(pressure_bar=math.nan), 'steps[0].pressure_bar must be finite'),
        (_minimal(pressure_bar='4 bar'), "steps[0].pressure_bar must be a number, got '4 bar'"),
        (_minimal(speed_rpm=-5.0), 'steps[0].speed_rpm must be >= 0, got -5'),
        (_minimal(hold_sec=3.0), "unknown key(s) 'hold_sec'"),
        (_minimal(hold_s=-3.0), 'steps[0].hold_s must be >= 0, got -3'),
        (_minimal(apply_rate_bar_per_s=0.0), 'steps[0].apply_rate_bar_per_s must be > 0'),
        (_minimal(ramp=[[0, 1], [2, 3]]), 'gives both pressure_bar and ramp'),
        (
            {'name': 'm', 'steps': [{'speed_rpm': 45, 'ramp': [[0, 1], [2, 3], [1, 2]]}]},
            'steps[0].ramp[2].time_s must not decrease, got 1 after 2',
        ),
        ({'name': 'm', 'steps': [{'speed_rpm': 45, 'ramp': [[0.5, 1], [2, 3]]}]}, 'ramp[0].time_s must be 0'),
        ({'name': 'm', 'steps': [{'speed_rpm': 45, 'ramp': [[0, -1], [2, 3]]}]}, 'ramp[0].pressure_bar must be >= 0'),
        ({'name': 'm', 'steps': [{'pressure_bar': 4}]}, 'steps[0].speed_rpm is missing'),
        ({'name': 'm'}, 'no steps'),
        ({'name': 'm', 'grid': {'pressures_bar': [], 'speeds_rpm': [40]}}, 'grid.pressures_bar must be a non-empty'),
        ({'name': 'm', 'grid': {'pressures_bar': [4], 'speeds_rpm': [40], 'repeats': 0}}, 'grid.repeats'),
        ({'name': 'm', 'defaults': {'holdtime': 1}, 'steps': [{'speed_rpm': 4, 'pressure_bar': 1}]}, "'holdtime'"),
        ([1, 2], 'must be a mapping'),
    ],
)
def test_bad_matrices_are_refused_naming_field_and_value(data: object, needle: str) -> None:
    """Each malformed matrix raises BenchError whose message names the field and the value."""
    with pytest.raises(BenchError) as info:
        parse_matrix(data)
    assert needle in str(info.value)


def test_grid_expands_with_repeats() -> None:
    """A grid with repeats gives pressures x speeds x repeats steps."""
    matrix = parse_matrix({'name': 'g', 'grid': {'pressures_bar': [3.8, 4.0], 'speeds_rpm': [40, 80], 'repeats': 2}})
    assert [(s.pressure_bar, s.speed_rpm) for s in matrix.steps] == [
        (3.8, 80),
        (3.8, 80),
        (3.8, 40),
        (3.8, 40),
        (4.0, 80),
        (4.0, 80),
        (4.0, 40),
        (4.0, 40),
    ]


def test_resolve_by_name_and_path(tmp_path: Path) -> None:
    """A bare name is looked up in the matrices folder, a path is used as is; unknown names list the known ones."""
    (tmp_path / 'a.yaml').write_text(yaml.safe_dump({'name': 'a', 'steps': [{'speed_rpm': 1, 'pressure_bar': 1}]}))
    assert resolve_matrix_path('a', tmp_path) == tmp_path / 'a.yaml'
    assert resolve_matrix_path(str(tmp_path / 'a.yaml'), Path('/nonexistent')) == tmp_path / 'a.yaml'
    with pytest.raises(BenchError, match=r"matrix 'b' not found .* \(known: a\)"):
        resolve_matrix_path('b', tmp_path)
    with pytest.raises(BenchError, match='does not exist'):
        resolve_matrix_path(str(tmp_path / 'missing.yaml'), tmp_path)
    with pytest.raises(BenchError, match='empty'):
        resolve_matrix_path('  ', tmp_path)


def test_invalid_yaml_names_the_file(tmp_path: Path) -> None:
    """A file that is not YAML is refused with its path in the message."""
    bad = tmp_path / 'bad.yaml'
    bad.write_text('name: [unclosed\n')
    with pytest.raises(BenchError, match=r'bad\.yaml: not valid YAML'):
        load_matrix(str(bad), tmp_path)
