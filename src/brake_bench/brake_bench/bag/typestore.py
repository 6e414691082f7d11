"""The rosbags typestore of ROS 2 Jazzy with the bench's own messages registered from their .msg files."""

from __future__ import annotations

from functools import cache
from pathlib import Path

from rosbags.typesys import Stores, get_types_from_msg, get_typestore
from rosbags.typesys.store import Typestore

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
