"""Operating conditions: defaults, and refusals that name the field and the value."""

from __future__ import annotations

import math

import pytest

from cea_predictor.conditions import OperatingConditions
from cea_predictor.errors import CeaError


def test_defaults_are_the_thesis_baseline_pad() -> None:
    """Defaults: mu 0.4, 35 degC, set A, no slot unless told otherwise."""
    c = OperatingConditions(4.0, 45.0)
    assert (c.mu, c.disc_temperature_c, c.pad_set, c.slot) == (0.4, 35.0, 'A', 'none')
    assert c.as_dict()['pressure_bar'] == 4.0


@pytest.mark.parametrize(
    ('kwargs', 'field'),
    [
        ({'pressure_bar': math.nan, 'speed_rpm': 45.0}, 'pressure_bar'),
        ({'pressure_bar': 4.0, 'speed_rpm': -1.0}, 'speed_rpm'),
        ({'pressure_bar': 4.0, 'speed_rpm': 45.0, 'mu': 2.0}, 'mu'),
        ({'pressure_bar': 4.0, 'speed_rpm': 45.0, 'disc_temperature_c': math.inf}, 'disc_temperature_c'),
        ({'pressure_bar': 4.0, 'speed_rpm': 45.0, 'pad_set': 'E'}, 'pad_set'),
        ({'pressure_bar': 4.0, 'speed_rpm': 45.0, 'slot': 'triple'}, 'slot'),
        ({'pressure_bar': '4', 'speed_rpm': 45.0}, 'pressure_bar'),
    ],
)
def test_bad_input_names_the_field(kwargs: dict, field: str) -> None:
    """Each bad value is refused with the field's name in the message."""
    with pytest.raises(CeaError, match=field):
        OperatingConditions(**kwargs)


def test_conditions_are_hashable_and_frozen() -> None:
    """Frozen: usable as dict keys (caches), not modifiable."""
    c = OperatingConditions(4.0, 45.0)
    assert {c: 1}[OperatingConditions(4.0, 45.0)] == 1
    with pytest.raises(AttributeError):
        c.mu = 0.5  # type: ignore[misc]
