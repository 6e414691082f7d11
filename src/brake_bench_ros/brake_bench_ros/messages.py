"""Filling ROS messages from the packages' own records (dataclasses) whose fields have the same names."""

from __future__ import annotations

from collections.abc import Iterable
from typing import TypeVar

Msg = TypeVar('Msg')


def copy_fields(msg: Msg, source: object, names: Iterable[str]) -> Msg:
    """Set each named field of msg to source's attribute of that name, as `msg.x = source.x` would; returns msg."""
    for name in names:
        setattr(msg, name, getattr(source, name))
    return msg
