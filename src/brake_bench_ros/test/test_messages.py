"""copy_fields: a message filled from a record's same-named fields; a name the message lacks is refused."""

from __future__ import annotations

from dataclasses import dataclass
from types import SimpleNamespace

import pytest

from brake_bench_msgs.msg import OperatingPoint
from brake_bench_ros import copy_fields


@dataclass(frozen=True)
class _Point:
    pressure_bar: float = 4.0
    speed_rpm: float = 45.0
    disc_temperature_c: float = 80.0
    stale: bool = True


def test_copies_the_named_fields_only() -> None:
    msg = copy_fields(OperatingPoint(), _Point(), ('pressure_bar', 'speed_rpm'))
    assert (msg.pressure_bar, msg.speed_rpm, msg.disc_temperature_c, msg.stale) == (4.0, 45.0, 0.0, False)


def test_a_field_the_message_lacks_is_refused() -> None:
    with pytest.raises(AttributeError, match='pressure_psi'):
        copy_fields(OperatingPoint(), SimpleNamespace(pressure_psi=58.0), ('pressure_psi',))
