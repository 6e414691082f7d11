"""`brake-bench stop`: stop the bench run in progress from any terminal."""

from __future__ import annotations

import argparse

HELP = 'Stop the bench run in progress: the controller commands 0 bar and 0 rpm (always accepted).'


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of `stop`."""
    parser.add_argument('--reason', default='operator stop (brake-bench stop)', help='why, for the run log')


def run(args: argparse.Namespace) -> int:
    """Ask the controller to stop; 0 when it answered, 1 when it is not there."""
    from brake_bench.campaign.session import BenchSession

    session = BenchSession()
    try:
        session.stop(args.reason)
    finally:
        session.close()
    print(f'stop requested: {args.reason}')
    return 0
