"""`brake-bench export`: a bench recording written in another format (MDF4 for asammdf, Vector and Dewesoft tools)."""

from __future__ import annotations

import argparse
from pathlib import Path

HELP = 'Export a bench recording (rosbag2): --mdf4 FILE.mf4 (ASAM MDF 4.10, every channel in its unit)'


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of `export`."""
    parser.add_argument('recording', type=Path, help='rosbag2 recording (bag folder or MCAP file)')
    parser.add_argument('--mdf4', type=Path, metavar='FILE', help='write the recording as ASAM MDF4 to FILE (.mf4)')


def export_mdf4(args: argparse.Namespace) -> int:
    """--mdf4: every channel, operating point, pressure, stop number and controller steps into one MDF4 file."""
    from brake_bench.recording.mdf4_export import export_mdf4 as write

    path = write(args.recording, args.mdf4)
    print(f'wrote {path} (MDF4)')
    return 0


def run(args: argparse.Namespace) -> int:
    """Run the exports asked for; exit 2 when none was."""
    if args.mdf4 is None:
        print('brake-bench export: say what to write (--mdf4 FILE)')
        return 2
    return export_mdf4(args)
