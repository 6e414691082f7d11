"""Settings dataclasses from a mapping (a node's ROS parameters, a YAML section), each value checked by its field.

A node's settings are a frozen dataclass in its package's pure core; `settings_from_mapping` builds one from the
declared parameter values, converting each to its field's type (an int for a float, a list for a tuple) and
refusing a value that is not of that type with the package's error naming the parameter and the value. Range
checks stay in the dataclass's `__post_init__` (`require_positive` for the common one).
"""

from __future__ import annotations

import dataclasses
import math
import typing
from collections.abc import Mapping
from typing import Any, ClassVar, Self, TypeVar

from bench_config.errors import BenchError

T = TypeVar('T')


def _refuse(error: type[BenchError], name: str, value: object, wanted: str) -> BenchError:
    return error(f'parameter {name} = {value!r} must be {wanted}')


def _scalar(kind: type, name: str, value: object, error: type[BenchError]) -> Any:
    if kind is bool:
        if not isinstance(value, bool):
            raise _refuse(error, name, value, 'true or false')
        return value
    if kind is float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise _refuse(error, name, value, 'a number')
        return float(value)
    if kind is int:
        if isinstance(value, float) and value.is_integer():
            return int(value)
        if isinstance(value, bool) or not isinstance(value, int):
            raise _refuse(error, name, value, 'an integer')
        return value
    if kind is str:
        if isinstance(value, list | tuple | dict):
            raise _refuse(error, name, value, 'a string')
        return str(value)
    return value


def convert_field(annotation: Any, name: str, value: object, error: type[BenchError] = BenchError) -> Any:
    """The value as the field's type (bool, int, float, str or a tuple of one of them); else `error`, named."""
    if typing.get_origin(annotation) is tuple:
        (item, *_rest) = typing.get_args(annotation)
        if not isinstance(value, list | tuple):
            raise _refuse(error, name, value, 'a list')
        return tuple(_scalar(item, f'{name}[{i}]', v, error) for i, v in enumerate(value))
    return _scalar(annotation, name, value, error)


def settings_from_mapping(cls: type[T], values: Mapping[str, Any], error: type[BenchError] = BenchError) -> T:
    """`cls` built from `values`: unknown keys refused by name, each value converted to its field's type."""
    hints = typing.get_type_hints(cls)
    names = [f.name for f in dataclasses.fields(cls)]  # type: ignore[arg-type]  # cls is a dataclass by contract
    unknown = sorted(set(values) - set(names))
    if unknown:
        msg = f'unknown parameter(s) {", ".join(unknown)}; known: {", ".join(names)}'
        raise error(msg)
    kwargs = {k: convert_field(hints[k], k, v, error) for k, v in values.items()}
    return cls(**kwargs)


def require_positive(settings: object, names: tuple[str, ...], error: type[BenchError] = BenchError) -> None:
    """Each named field of `settings` finite and > 0; else `error` naming the parameter and its value."""
    for name in names:
        value = getattr(settings, name)
        if not (math.isfinite(value) and value > 0.0):
            msg = f'parameter {name} = {value!r} must be a positive, finite number'
            raise error(msg)


def require_non_negative(settings: object, names: tuple[str, ...], error: type[BenchError] = BenchError) -> None:
    """Each named field of `settings` finite and >= 0; else `error` naming the parameter and its value."""
    for name in names:
        value = getattr(settings, name)
        if not (math.isfinite(value) and value >= 0.0):
            msg = f'parameter {name} = {value!r} must be a finite number >= 0'
            raise error(msg)


class NodeSettings:
    """Base of a node's settings dataclass: `from_mapping` builds it from parameter values, refusing with `error`."""

    error: ClassVar[type[BenchError]] = BenchError
    """The package's error class, raised for a bad value."""

    @classmethod
    def from_mapping(cls, values: Mapping[str, Any]) -> Self:
        """Settings from the node's parameters (or a YAML section); a value of the wrong type is named."""
        return settings_from_mapping(cls, values, cls.error)
