"""Settings dataclasses declared as node parameters: defaults, overrides from the params file, checks."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import Any

import pytest
import rclpy
from rclpy.node import Node

from brake_bench_ros.parameters import declare_settings


@dataclasses.dataclass(frozen=True)
class Demo:
    """Settings of a demo node."""

    rate_hz: float = 10.0
    name: str = 'bench'
    limits: tuple[float, ...] = (1.0, 2.0)
    topics: tuple[str, ...] = ()
    threshold: float = math.nan


@dataclasses.dataclass(frozen=True)
class Checked:
    """Settings that check themselves."""

    rate_hz: float = 10.0

    @classmethod
    def from_mapping(cls, values: Mapping[str, Any]) -> Checked:
        """Checked settings; a rate at or below 0 is refused by name."""
        if float(values['rate_hz']) <= 0:
            msg = f'rate_hz = {values["rate_hz"]!r} must be > 0 Hz'
            raise ValueError(msg)
        return cls(rate_hz=float(values['rate_hz']))


@pytest.fixture
def context():
    ctx = rclpy.context.Context()
    rclpy.init(context=ctx, args=[])
    yield ctx
    rclpy.shutdown(context=ctx)


def test_defaults_are_declared_and_read_back(context) -> None:
    node = Node('settings_defaults', context=context)
    s = declare_settings(node, Demo)
    assert s.rate_hz == 10.0
    assert s.name == 'bench'
    assert s.limits == (1.0, 2.0)
    assert s.topics == []
    assert math.isnan(s.threshold)
    assert node.get_parameter('rate_hz').value == 10.0
    node.destroy_node()


def test_overrides_come_through_with_loose_types(context) -> None:
    node = Node(
        'settings_overrides',
        context=context,
        parameter_overrides=[
            rclpy.parameter.Parameter('rate_hz', value=20),
            rclpy.parameter.Parameter('topics', value=['/bench/audio']),
            rclpy.parameter.Parameter('limits', value=[3.0]),
        ],
    )
    s = declare_settings(node, Demo)
    assert s.rate_hz == 20
    assert s.topics == ['/bench/audio']
    assert s.limits == (3.0,)
    node.destroy_node()


def test_a_bad_value_is_refused_by_the_settings_check(context) -> None:
    node = Node('settings_bad', context=context, parameter_overrides=[rclpy.parameter.Parameter('rate_hz', value=-1.0)])
    with pytest.raises(ValueError, match=r'rate_hz = -1\.0'):
        declare_settings(node, Checked)
    node.destroy_node()
