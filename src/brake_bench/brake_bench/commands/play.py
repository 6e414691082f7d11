"""`brake-bench play`: republish a recording into the running graph with /clock, at real time or a chosen rate."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

HELP = 'Play a recording (bag or folder of split bags) into the running graph with /clock; run nodes with sim time.'


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of `play`."""
    from brake_bench.bringup import default_config_path

    parser.add_argument('bag', type=Path, help='recording folder (from brake-bench record/demo) or one bag')
    parser.add_argument('--rate', type=float, default=1.0, help='playback speed, 1.0 = real time (default: 1.0)')
    parser.add_argument('--topics', default='', help='comma-separated topics to play (default: all but outputs)')
    parser.add_argument('--no-clock', action='store_true', help='do not publish /clock')
    parser.add_argument(
        '--wait-for',
        default=None,
        help='comma-separated topics that must have a subscriber before playing (default: from the config)',
    )
    parser.add_argument(
        '--config',
        type=Path,
        default=default_config_path(),
        help='ROS parameter file with a bench_player section (default: %(default)s)',
    )


def player_ros_args(args: argparse.Namespace) -> list[str]:
    """The --ros-args of the player node for these options."""
    from brake_bench.bringup import node_ros_args
    from brake_bench.cli import comma_list

    ros = node_ros_args('bench_player', args.config)
    ros += ['-p', f'bag:={Path(args.bag).expanduser().resolve()}', '-p', f'rate:={float(args.rate)}']
    topics = comma_list(args.topics)
    if topics:
        ros += ['-p', f'topics:=[{",".join(topics)}]']
    if args.no_clock:
        ros += ['-p', 'publish_clock:=false']
    if args.wait_for is not None:
        waits = comma_list(args.wait_for) or ['']
        ros += ['-p', 'wait_for_subscribers:=[' + ','.join(f'"{w}"' for w in waits) + ']']
    return ros


def run(args: argparse.Namespace) -> int:
    """Run the player node in this process until the recording has been played."""
    from brake_bench.bag import list_splits
    from brake_bench.bringup import read_params_file
    from brake_bench.errors import BenchError

    if not (0 < args.rate < math.inf):
        msg = f'--rate must be a finite number > 0 (1.0 = real time), got {args.rate}'
        raise BenchError(msg)
    if args.config.is_file():
        read_params_file(args.config)  # a file rcl cannot parse is refused here, in one line
    list_splits(Path(args.bag).expanduser())  # refuse a path that is no recording before any ROS set-up
    from brake_bench.nodes.player import main

    main(['brake-bench-play', *player_ros_args(args)])
    return 0
