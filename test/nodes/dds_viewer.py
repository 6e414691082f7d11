"""Test viewer: a plain rclpy process on the viewer domain that watches /diagnostics and looks for a way to command.

Prints one JSON line: the diagnostic status names received, the nodes and services it saw. Run in a namespace.
"""

from __future__ import annotations

import json
import sys
import time

import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.node import Node


def main() -> int:
    """Watch for argv[1] seconds (or until a driver's command report arrives)."""
    wait_s = float(sys.argv[1])
    rclpy.init()
    node = Node('dds_viewer')
    names: set[str] = set()
    node.create_subscription(DiagnosticArray, '/diagnostics', lambda m: names.update(s.name for s in m.status), 100)
    deadline = time.monotonic() + wait_s
    while time.monotonic() < deadline and not any(n.endswith(': setpoints') for n in names):
        rclpy.spin_once(node, timeout_sec=0.1)
    for _ in range(10):  # discovery data of the publisher's participant, for the node and service lists
        rclpy.spin_once(node, timeout_sec=0.1)
    services = sorted(name for name, _types in node.get_service_names_and_types() if not name.startswith('/dds_viewer'))
    nodes = sorted(set(node.get_node_names()) - {'dds_viewer'})
    print(json.dumps({'statuses': sorted(names), 'nodes': nodes, 'services': services}), flush=True)
    node.destroy_node()
    rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
