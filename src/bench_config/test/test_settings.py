"""Settings dataclasses built from parameter values: each value converted to its field's type or named."""

from __future__ import annotations

import math
from dataclasses import dataclass

import pytest

from bench_config.errors import BenchError
from bench_config.settings import convert_field, require_positive, settings_from_mapping


class ExampleError(BenchError):
    """The package error the settings raise."""


@dataclass(frozen=True)
class Example:
    """Settings of a made-up node."""

    rate_hz: float = 20.0
    steps: int = 5
    enabled: bool = False
    name: str = 'a'
    names: tuple[str, ...] = ('',)
    columns: tuple[int, ...] = (-1,)

    def __post_init__(self) -> None:
        require_positive(self, ('rate_hz',), ExampleError)


def test_values_are_converted_to_their_field_types() -> None:
    s = settings_from_mapping(
        Example, {'rate_hz': 20, 'steps': 7.0, 'enabled': True, 'name': 3, 'names': ['x', 'y'], 'columns': [2, 0]}
    )
    assert s == Example(rate_hz=20.0, steps=7, enabled=True, name='3', names=('x', 'y'), columns=(2, 0))
    assert isinstance(s.rate_hz, float)
    assert isinstance(s.steps, int)


@pytest.mark.parametrize(
    ('values', 'message'),
    [
        ({'rate_hz': 'fast'}, "parameter rate_hz = 'fast' must be a number"),
        ({'rate_hz': True}, 'parameter rate_hz = True must be a number'),
        ({'steps': 2.5}, 'parameter steps = 2.5 must be an integer'),
        ({'enabled': 1}, 'parameter enabled = 1 must be true or false'),
        ({'name': ['a']}, "parameter name = ['a'] must be a string"),
        ({'names': 'x'}, "parameter names = 'x' must be a list"),
        ({'columns': [0, 'b']}, "parameter columns[1] = 'b' must be an integer"),
        ({'rate_hz': -1.0}, 'parameter rate_hz = -1.0 must be a positive, finite number'),
        ({'rate_hz': math.inf}, 'parameter rate_hz = inf must be a positive, finite number'),
        ({'bogus': 1}, 'unknown parameter(s) bogus; known: rate_hz, steps, enabled, name, names, columns'),
    ],
)
def test_a_bad_value_is_named_with_the_package_error(values: dict[str, object], message: str) -> None:
    with pytest.raises(ExampleError) as caught:
        settings_from_mapping(Example, values, ExampleError)
    assert str(caught.value) == message


def test_convert_field_without_an_error_class_raises_the_base() -> None:
    with pytest.raises(BenchError, match=r'parameter x = None must be a number'):
        convert_field(float, 'x', None)
