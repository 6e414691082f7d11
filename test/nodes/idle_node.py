"""Test node for bring-up: spins until interrupted, or exits with code 3 after `die_after_s` seconds if set."""

from __future__ import annotations

import os
import sys

from rclpy.node import Node

from brake_bench_ros import run_node


class IdleNode(Node):
    """Does nothing; with die_after_s > 0 the process exits with code 3 then, as a crashing node would."""

    def __init__(self) -> None:
        super().__init__('idle_node')
        die_after_s = self.declare_parameter('die_after_s', 0.0).value
        if die_after_s > 0:
            self.create_timer(die_after_s, lambda: os._exit(3))


if __name__ == '__main__':
    sys.exit(run_node(IdleNode))
