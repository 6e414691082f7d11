"""ROS glue shared by every bench node: topic names, QoS profiles, the node runner, filling messages from records."""

from brake_bench_ros.messages import copy_fields
from brake_bench_ros.runner import run_node
from brake_bench_ros.services import ServiceCallError, call_service
from brake_bench_ros.topics import QOS_EVENTS, QOS_SIGNAL, QOS_STATE, Topics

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
