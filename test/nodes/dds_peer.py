"""Test peer: a plain rclpy process (no bench settings) that tries to discover and command the bench.

Prints one JSON line: the node names it saw, whether /bench/set_setpoints was found and whether a
3 bar / 50 rpm command was accepted. Run inside a network namespace by the isolation test.
"""

from __future__ import annotations

import json
import sys
import time

import rclpy
from rclpy.node import Node

from brake_bench_msgs.srv import SetSetpoints


def main() -> int:
    """Look for the bench for argv[1] seconds; command it if found."""
    wait_s = float(sys.argv[1])
    rclpy.init()
    node = Node('dds_peer')
    client = node.create_client(SetSetpoints, '/bench/set_setpoints')
    found = client.wait_for_service(timeout_sec=wait_s)
    accepted = None
    if found:
        future = client.call_async(SetSetpoints.Request(pressure_bar=3.0, speed_rpm=50.0, caller='dds_peer'))
        rclpy.spin_until_future_complete(node, future, timeout_sec=10.0)
        accepted = bool(future.result().accepted) if future.done() else None
    deadline = time.monotonic() + 0.5
    while time.monotonic() < deadline:
        rclpy.spin_once(node, timeout_sec=0.1)
    names = sorted(set(node.get_node_names()) - {'dds_peer'})
    print(json.dumps({'nodes': names, 'service_found': found, 'accepted': accepted}), flush=True)
    node.destroy_node()
    rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
