"""Tests of how bench_drivers hands its ROS arguments to the composed nodes."""

from __future__ import annotations

from brake_bench_drivers.nodes.bench_drivers import node_ros_args


def test_node_remaps_are_dropped_other_arguments_kept() -> None:
    """`-r __node:=x` would rename every node of the process: it is dropped; params files and -p stay."""
    argv = [
        'prog',
        '--ros-args',
        '-r',
        '__node:=bench_drivers',
        '--params-file',
        'b.yaml',
        '-p',
        'seed:=3',
        '-r',
        '/bench/audio:=/mic',
    ]
    assert node_ros_args(argv) == ['--ros-args', '--params-file', 'b.yaml', '-p', 'seed:=3', '-r', '/bench/audio:=/mic']


def test_no_ros_args_gives_an_empty_ros_section() -> None:
    """Without --ros-args the nodes get an empty argument section."""
    assert node_ros_args(['prog']) == ['--ros-args']
