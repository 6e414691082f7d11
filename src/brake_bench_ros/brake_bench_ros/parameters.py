"""One way to declare a node's parameters: every field of a settings dataclass, by name, with its default.

The settings dataclass lives in the package's pure core (it checks its own values and names the bad one), so
the offline tools, the tests and the node build the same settings; the node only declares and reads them.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from rcl_interfaces.msg import ParameterDescriptor
from rclpy.exceptions import InvalidParameterTypeException, InvalidParameterValueException
from rclpy.node import Node
from rclpy.parameter import Parameter

from bench_config.errors import BenchError

if TYPE_CHECKING:
    from _typeshed import DataclassInstance

T = TypeVar('T')

_LOOSE = ParameterDescriptor(dynamic_typing=True)  # a YAML 70 for a float 70.0, a list for a tuple


def _default_of(field: dataclasses.Field[Any]) -> Any:
    if field.default is not dataclasses.MISSING:
        return field.default
    if field.default_factory is not dataclasses.MISSING:
        return field.default_factory()
    msg = f'settings field {field.name!r} has no default: a node parameter needs one'
    raise TypeError(msg)


def declare_values(node: Node, settings_type: type[Any]) -> dict[str, Any]:
    """Declare each field of `settings_type` as a parameter of the same name; return the values, typed as declared.

    A value rclpy refuses (a number for a list parameter) is a BenchError naming the parameter and the value.
    """
    values: dict[str, Any] = {}
    for field in dataclasses.fields(settings_type):
        try:
            _declare_one(node, field, values)
        except (InvalidParameterTypeException, InvalidParameterValueException) as exc:
            msg = f'parameter {field.name}: {exc}'  # rclpy's message names the value and the type expected
            raise BenchError(msg) from exc
    return values


def _declare_one(node: Node, field: dataclasses.Field[Any], values: dict[str, Any]) -> None:
    default = _default_of(field)
    if field.name == 'use_sim_time':  # declared by rclpy itself
        values[field.name] = node.get_parameter('use_sim_time').value
        return
    if isinstance(default, tuple | list) and not default:
        value = node.declare_parameter(field.name, Parameter.Type.STRING_ARRAY).value
        values[field.name] = [] if value is None else list(value)
        return
    ros_default = list(default) if isinstance(default, tuple) else default
    value = node.declare_parameter(field.name, ros_default, _LOOSE).value
    values[field.name] = tuple(value) if isinstance(default, tuple) else value


def declare_settings(node: Node, settings_type: type[T]) -> T:
    """Declare the settings' fields as parameters and build the settings from them.

    A `from_mapping(values)` classmethod, when the settings have one, checks and converts the values (and raises
    the package's error naming the field and the value: `run_node` turns it into one line and exit 2).
    """
    values = declare_values(node, settings_type)
    from_mapping = getattr(settings_type, 'from_mapping', None)
    if callable(from_mapping):
        return from_mapping(values)
    return settings_type(**values)


def as_mapping(settings: DataclassInstance) -> Mapping[str, Any]:
    """The settings as a plain mapping (for logs and summaries)."""
    return dataclasses.asdict(settings)
