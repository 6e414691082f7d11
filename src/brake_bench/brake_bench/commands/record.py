"""`brake-bench record`: record the bench's topics to split rosbag2 (MCAP) bags until Ctrl-C."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

HELP = 'Record every bench topic (config/bench.yaml bench_recorder section) to split MCAP bags until Ctrl-C.'


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of `record`."""
    from brake_bench.bringup import default_config_path

    parser.add_argument(
        '--out', type=Path, default=None, help='recording folder to create (default: recordings/bench_<date>_<time>)'
    )
    parser.add_argument(
        '--config',
        type=Path,
        default=default_config_path(),
        help='ROS parameter file with a bench_recorder section (default: %(default)s)',
    )
    parser.add_argument(
        '--split-s',
        type=float,
        default=None,
        help='start a new bag every this many seconds: the most a hard kill can lose [s]',
    )
    parser.add_argument(
        '--topics',
        default='',
        help='comma-separated topics to record instead of the configured ones (types discovered)',
    )
    parser.add_argument('--sim-time', action='store_true', help='stamp messages with /clock time (use_sim_time)')


def recorder_ros_args(args: argparse.Namespace) -> list[str]:
    """The --ros-args of the recorder node for these options."""
    from brake_bench.bringup import node_ros_args
    from brake_bench.cli import comma_list

    ros = node_ros_args('bench_recorder', args.config)
    if args.out is not None:
        ros += ['-p', f'output:={Path(args.out).expanduser().resolve()}']
    if args.split_s is not None:
        ros += ['-p', f'split_s:={float(args.split_s)}']
    topics = comma_list(args.topics)
    if topics:
        ros += ['-p', f'topics:=[{",".join(topics)}]', '-p', 'topic_prefixes:=[""]']
    if args.sim_time:
        ros += ['-p', 'use_sim_time:=true']
    return ros


def run(args: argparse.Namespace) -> int:
    """Run the recorder node in this process; Ctrl-C or SIGTERM closes the recording complete."""
    from brake_bench.bringup import read_params_file
    from brake_bench.errors import BenchError
    from brake_bench.nodes.recorder import main

    if args.split_s is not None and not (0 < args.split_s < math.inf):
        msg = f'--split-s must be a finite number of seconds > 0, got {args.split_s}'
        raise BenchError(msg)
    if args.config.is_file():
        read_params_file(args.config)  # a file rcl cannot parse is refused here, in one line
    main(['brake-bench-record', *recorder_ros_args(args)])
    return 0
