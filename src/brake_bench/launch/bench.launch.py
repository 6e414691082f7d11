"""The bench's node graph on a system ROS 2 Jazzy install: `ros2 launch brake_bench bench.launch.py`.

Arguments: config:=<parameter file> (default: the installed share/brake_bench/config/bench.yaml),
live:=true (also the Foxglove bridge, bench_live), use_sim_time:=true (the simulated bench publishes /clock).
The node list is the parameter file's brake_bench_up section, the same one `brake-bench up` starts.
"""

from __future__ import annotations

import os
from pathlib import Path

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

from brake_bench.launch_nodes import launch_nodes

TRUE = ('1', 'true', 'yes', 'on')


def _nodes(context: object) -> list[Node]:
    config = Path(LaunchConfiguration('config').perform(context))
    live = LaunchConfiguration('live').perform(context).lower() in TRUE
    sim_time = LaunchConfiguration('use_sim_time').perform(context).lower() in TRUE
    return [
        Node(
            package=node.package,
            executable=node.executable,
            name=node.name,
            parameters=[str(config), {'use_sim_time': sim_time}],
            output='screen',
        )
        for node in launch_nodes(config, live=live)
    ]


def generate_launch_description() -> LaunchDescription:
    """Declare the arguments; the nodes are read from the parameter file when the launch runs."""
    default_config = os.path.join(get_package_share_directory('brake_bench'), 'config', 'bench.yaml')
    return LaunchDescription(
        [
            DeclareLaunchArgument('config', default_value=default_config, description='ROS parameter file'),
            DeclareLaunchArgument('live', default_value='false', description='also start the Foxglove bridge'),
            DeclareLaunchArgument('use_sim_time', default_value='false', description='run on /clock'),
            OpaqueFunction(function=_nodes),
        ]
    )
