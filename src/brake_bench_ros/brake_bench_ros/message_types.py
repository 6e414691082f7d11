"""The bench's message types: the rclpy class of a type name, and the rosbags typestore with brake_bench_msgs."""

from __future__ import annotations

import importlib
from functools import cache
from pathlib import Path
from typing import Any

from rosbags.typesys import Stores, get_types_from_msg, get_typestore
from rosbags.typesys.store import Typestore

from bench_config.errors import BenchError

MSG_PACKAGE = 'brake_bench_msgs'


def msg_dir() -> Path:
    """Where the installed brake_bench_msgs keeps its .msg files (found through the ament index)."""
    from ament_index_python.packages import get_package_share_directory

    return Path(get_package_share_directory(MSG_PACKAGE)) / 'msg'


@cache
def bench_typestore() -> Typestore:
    """Jazzy's standard types plus every brake_bench_msgs message (built once per process)."""
    store = get_typestore(Stores.ROS2_JAZZY)
    types: dict = {}
    for path in sorted(msg_dir().glob('*.msg')):
        types.update(get_types_from_msg(path.read_text(), f'{MSG_PACKAGE}/msg/{path.stem}'))
    store.register(types)
    return store


def message_class(msgtype: str) -> Any:
    """The rclpy message class of 'pkg/msg/Type'."""
    pkg, _, name = msgtype.partition('/msg/')
    try:
        return getattr(importlib.import_module(f'{pkg}.msg'), name)
    except (ImportError, AttributeError) as exc:
        msg = f'message type {msgtype!r} is not installed: {exc}'
        raise BenchError(msg) from exc
