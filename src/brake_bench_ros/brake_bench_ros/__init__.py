"""ROS glue shared by every bench node: topic names, QoS profiles, the node runner, filling messages from records.

The names load on first use (PEP 562), so that importing a light submodule (`brake_bench_ros.processes`, which
starts node processes) does not import rclpy: the offline commands that need it fork batch workers from a process
holding no ROS library.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from brake_bench_ros.messages import copy_fields
    from brake_bench_ros.runner import run_node
    from brake_bench_ros.services import ServiceCallError, call_service
    from brake_bench_ros.topics import QOS_EVENTS, QOS_SIGNAL, QOS_STATE, Topics

_WHERE = {
    'copy_fields': 'messages',
    'run_node': 'runner',
    'ServiceCallError': 'services',
    'call_service': 'services',
    'QOS_EVENTS': 'topics',
    'QOS_SIGNAL': 'topics',
    'QOS_STATE': 'topics',
    'Topics': 'topics',
}


def __getattr__(name: str) -> Any:
    if name not in _WHERE:
        msg = f'module {__name__!r} has no attribute {name!r}'
        raise AttributeError(msg)
    return getattr(importlib.import_module(f'{__name__}.{_WHERE[name]}'), name)


__all__ = [
    'QOS_EVENTS',
    'QOS_SIGNAL',
    'QOS_STATE',
    'ServiceCallError',
    'Topics',
    'call_service',
    'copy_fields',
    'run_node',
]
