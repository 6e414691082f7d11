"""The bench's one set of interlock limits (config/limits.yaml)."""

from __future__ import annotations

from pathlib import Path

import pytest

from bench_config.errors import BenchError
from bench_config.limits import BenchLimits, load_limits, parse_limits

CONFIG = Path(__file__).resolve().parents[3] / 'config'


def test_shipped_limits_are_the_benchs() -> None:
    """8 bar, 400 rpm, 150 degC, released below 0.3 bar."""
    assert load_limits(CONFIG / 'limits.yaml') == BenchLimits(8.0, 400.0, 150.0, 0.3)


@pytest.mark.parametrize(
    ('data', 'needle'),
    [
        ({'max_pressure_bar': 8.0}, "missing key(s) ['max_speed_rpm', 'max_temperature_c', 'released_below_bar']"),
        (
            {
                'max_pressure_bar': 8.0,
                'max_speed_rpm': 400,
                'max_temperature_c': 150,
                'released_below_bar': 0.3,
                'x': 1,
            },
            "unknown key(s) ['x']",
        ),
        (
            {'max_pressure_bar': 'high', 'max_speed_rpm': 400, 'max_temperature_c': 150, 'released_below_bar': 0.3},
            "max_pressure_bar must be a finite number > 0, got 'high'",
        ),
        (
            {'max_pressure_bar': 8.0, 'max_speed_rpm': 400, 'max_temperature_c': 150, 'released_below_bar': 9.0},
            'released_below_bar 9 bar must be below max_pressure_bar 8 bar',
        ),
        ([1, 2], 'expected a mapping of limits, got list'),
    ],
)
def test_bad_limits_are_refused_naming_file_and_field(data: object, needle: str) -> None:
    """A missing, unknown or invalid limit is refused with the file and field; none is ever defaulted."""
    with pytest.raises(BenchError) as info:
        parse_limits(data, 'limits.yaml')
    assert str(info.value).startswith('limits.yaml: ')
    assert needle in str(info.value)


def test_unreadable_limits_name_the_file(tmp_path: Path) -> None:
    """A binary limits file is refused naming it."""
    bad = tmp_path / 'limits.yaml'
    bad.write_bytes(b'\xff\xfe')
    with pytest.raises(BenchError, match=r'limits\.yaml: cannot read the interlock limits \(UnicodeDecodeError\)'):
        load_limits(bad)
