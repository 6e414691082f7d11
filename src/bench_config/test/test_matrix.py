"""Tests of test-matrix loading and validation."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
import yaml

from bench_config.errors import BenchError
from bench_config.matrix import MatrixBounds, PressureRamp, find_matrix, load_matrix, parse_matrix, read_matrix_file

CONFIG = Path(__file__).resolve().parents[3] / 'config'
MATRICES = [CONFIG / 'matrices']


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


def test_names_resolve_only_inside_the_allowed_folders(tmp_path: Path) -> None:
    """A name is looked up in each allowed folder in turn; paths, ~, .. and symlinks out of the folder are refused."""
    first, second, outside = tmp_path / 'first', tmp_path / 'second', tmp_path / 'outside'
    for folder in (first, second, outside):
        folder.mkdir()
    step = {'name': 'a', 'steps': [{'speed_rpm': 1, 'pressure_bar': 1}]}
    (second / 'a.yaml').write_text(yaml.safe_dump(step))
    (outside / 'secret.yaml').write_text(yaml.safe_dump(step))
    (first / 'escape.yaml').symlink_to(outside / 'secret.yaml')
    assert find_matrix('a', [first, second]) == (second / 'a.yaml').resolve()
    assert find_matrix('a.yaml', [first, second]) == (second / 'a.yaml').resolve()
    for bad in (str(outside / 'secret.yaml'), '../outside/secret', '~/secret', '..', 'a/b', '', ' ', 'x' * 5000):
        with pytest.raises(BenchError, match='is not a matrix name') as info:
            find_matrix(bad, [first, second])
        assert len(str(info.value)) < 400
    with pytest.raises(BenchError, match=r"matrix 'escape' not found"):
        find_matrix('escape', [first])
    with pytest.raises(BenchError, match=r"matrix 'b' not found .* \(known: a\)"):
        find_matrix('b', [second])


def test_invalid_yaml_names_the_file_not_its_content(tmp_path: Path) -> None:
    """A file that is not YAML is refused with its path and the line, never a line of its text."""
    bad = tmp_path / 'bad.yaml'
    bad.write_text('api_token: s3cr3t\nname: [unclosed\n')
    with pytest.raises(BenchError, match=r'bad\.yaml: not valid YAML at line 3') as info:
        load_matrix('bad', [tmp_path])
    assert 's3cr3t' not in str(info.value) and 'unclosed' not in str(info.value)


def test_binary_and_oversized_files_are_refused_unread(tmp_path: Path) -> None:
    """A non-UTF-8 file and one larger than the bound are refused naming the file, not echoing bytes."""
    (tmp_path / 'binary.yaml').write_bytes(b'name: x\n\xff\xfe\x00secret')
    with pytest.raises(BenchError, match=r'binary\.yaml: not UTF-8 text \(invalid byte at offset 8\)') as info:
        load_matrix('binary', [tmp_path])
    assert 'secret' not in str(info.value)
    (tmp_path / 'big.yaml').write_text('# ' + 'x' * 2000 + '\nname: big\n')
    with pytest.raises(BenchError, match=r'big\.yaml: larger than the bound 1000 bytes'):
        load_matrix('big', [tmp_path], MatrixBounds(max_file_bytes=1000))
    deep = tmp_path / 'deep.yaml'
    deep.write_text('[' * 20000 + ']' * 20000)
    with pytest.raises(BenchError, match=r'deep\.yaml: not valid YAML'):
        read_matrix_file(deep, MatrixBounds(max_file_bytes=10**6))


def test_bounds_are_checked_before_the_grid_is_expanded() -> None:
    """A 1000 x 1000 grid is refused from its list lengths (no million steps built); bench time is bounded too."""
    huge = {'name': 'h', 'grid': {'pressures_bar': [1.0] * 1000, 'speeds_rpm': list(range(1000))}}
    with pytest.raises(BenchError, match=r'1000 pressures x 1000 speeds x 1 temperatures x 1 repeats = 1000000'):
        parse_matrix(huge)
    repeated = {
        'name': 'r',
        'repeats': 3000,
        'steps': [{'speed_rpm': 40, 'pressure_bar': 1}, {'speed_rpm': 40, 'pressure_bar': 1}],
    }
    with pytest.raises(BenchError, match='6000 brake applications'):
        parse_matrix(repeated)
    long_hold = {'name': 'l', 'defaults': {'hold_s': 3600.0}, 'grid': {'pressures_bar': [4.0], 'speeds_rpm': [40] * 80}}
    with pytest.raises(BenchError, match=r'at least 80\.1 h of bench time .* bound 72 h'):
        parse_matrix(long_hold)


def test_bounds_fit_the_thesis_campaign_and_a_full_sae_j2521_matrix() -> None:
    """The default bounds take the thesis campaign (63 applications) and a J2521-sized 2,000-application matrix."""
    assert len(load_matrix('thesis_campaign', MATRICES).steps) == 63
    j2521 = {
        'name': 'j2521_sized',
        'defaults': {'hold_s': 7.0, 'settle_time_s': 2.0},
        'grid': {
            'pressures_bar': [0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0],
            'speeds_rpm': list(range(10, 110, 10)),
            'repeats': 20,
        },
    }
    assert len(parse_matrix(j2521).steps) == 2000


def test_repeats_matrix_wide_per_step_and_per_grid() -> None:
    """`repeats` at the top applies to steps and grid; a step's or the grid's own repeats win; each repeat is a step."""
    matrix = parse_matrix(
        {
            'name': 'r',
            'repeats': 2,
            'grid': {'pressures_bar': [3.0], 'speeds_rpm': [40, 80], 'temperatures_c': [30, 60]},
            'steps': [{'speed_rpm': 45, 'pressure_bar': 4, 'repeats': 3}],
        }
    )
    got = [(s.disc_temperature_c, s.pressure_bar, s.speed_rpm, s.repeat) for s in matrix.steps]
    assert got[:4] == [(30.0, 3.0, 80.0, 0), (30.0, 3.0, 80.0, 1), (30.0, 3.0, 40.0, 0), (30.0, 3.0, 40.0, 1)]
    assert got[4][0] == 60.0 and len(got) == 8 + 3
    assert got[8:] == [(None, 4.0, 45.0, 0), (None, 4.0, 45.0, 1), (None, 4.0, 45.0, 2)]
    assert [s.index for s in matrix.steps] == list(range(11))


def test_gap_validation_matrix_parses() -> None:
    """config/gap/validation_matrix.yaml (matrix-wide repeats, three disc temperatures) gives its 90 applications."""
    matrix = read_matrix_file(CONFIG / 'gap' / 'validation_matrix.yaml')
    assert len(matrix.steps) == 90
    assert {s.disc_temperature_c for s in matrix.steps} == {30.0, 60.0, 90.0}


def test_errors_name_the_step_as_written_in_the_file_not_as_expanded() -> None:
    """A grid and repeats before a step do not shift its number; a grid row is named by its grid point."""
    data = {
        'name': 'm',
        'grid': {'pressures_bar': [3.0, 4.0], 'speeds_rpm': [40, 80], 'repeats': 2},
        'steps': [{'speed_rpm': 45, 'pressure_bar': 4, 'repeats': 3}, {'speed_rpm': 45, 'pressure_bar': -2}],
    }
    with pytest.raises(BenchError) as info:
        parse_matrix(data, source='m.yaml')
    assert str(info.value) == 'm.yaml: steps[1].pressure_bar must be > 0, got -2'
    data['steps'][1]['pressure_bar'] = 'x'
    with pytest.raises(BenchError, match=r"^m\.yaml: steps\[1\]\.pressure_bar must be a number, got 'x'$"):
        parse_matrix(data, source='m.yaml')
    data['steps'][1]['pressure_bar'] = 9.0
    matrix = parse_matrix(data, source='m.yaml')
    assert len(matrix.steps) == 8 + 3 + 1
    assert [s.field('pressure_bar') for s in matrix.steps[8:]] == ['steps[0].pressure_bar'] * 3 + [
        'steps[1].pressure_bar'
    ]
    assert matrix.steps[2].field('pressure_bar') == 'grid.pressures_bar[0] (grid point 3 bar, 40 rpm)'
    assert matrix.steps[4].field('speed_rpm') == 'grid.speeds_rpm[1] (grid point 4 bar, 80 rpm)'
    assert matrix.steps[4].field('hold_s') == 'defaults.hold_s (grid point 4 bar, 80 rpm)'


@pytest.mark.parametrize(
    ('grid', 'message'),
    [
        ({'pressures_bar': [3.0, 0.0], 'speeds_rpm': [40]}, 'g.yaml: grid.pressures_bar[1] must be > 0, got 0'),
        ({'pressures_bar': [3.0], 'speeds_rpm': [90, -5]}, 'g.yaml: grid.speeds_rpm[1] must be >= 0, got -5'),
        ({'pressures_bar': [3.0, 'x'], 'speeds_rpm': [40]}, "g.yaml: grid.pressures_bar[1] must be a number, got 'x'"),
    ],
)
def test_a_bad_grid_value_is_named_by_its_place_in_the_grid(grid: dict[str, object], message: str) -> None:
    """A grid value at fault is named grid.<list>[k], never as one of the steps it expands into."""
    with pytest.raises(BenchError) as info:
        parse_matrix({'name': 'g', 'grid': grid}, source='g.yaml')
    assert str(info.value) == message


def test_grid_points_remember_where_they_come_from() -> None:
    """Temperature is named too when the grid has temperatures; the order stays temperature, pressure, speed down."""
    grid = {'pressures_bar': [3.0], 'speeds_rpm': [40, 80, 60], 'temperatures_c': [30, 90]}
    matrix = parse_matrix({'name': 'g', 'grid': grid})
    assert [s.grid_point for s in matrix.steps] == [
        (0, 1, 0),
        (0, 2, 0),
        (0, 0, 0),
        (0, 1, 1),
        (0, 2, 1),
        (0, 0, 1),
    ]
    assert matrix.steps[3].field('disc_temperature_c') == 'grid.temperatures_c[1] (grid point 3 bar, 80 rpm, 90 degC)'
