"""ROS glue shared by every bench node: topic names, QoS profiles, and the node runner (clean SIGINT/SIGTERM)."""

from brake_bench_ros.runner import run_node
from brake_bench_ros.services import ServiceCallError, call_service
from brake_bench_ros.topics import QOS_EVENTS, QOS_SIGNAL, QOS_STATE, Topics

__all__ = ['QOS_EVENTS', 'QOS_SIGNAL', 'QOS_STATE', 'ServiceCallError', 'Topics', 'call_service', 'run_node']
