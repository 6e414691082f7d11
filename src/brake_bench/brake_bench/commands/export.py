"""`brake-bench export`: a bench recording written in another format (MDF4 for asammdf, Vector and Dewesoft tools)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

HELP = 'Export a bench recording (rosbag2): --mdf4 FILE.mf4 (ASAM MDF 4.10, every channel in its unit)'


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of `export`."""
    parser.add_argument('recording', type=Path, help='rosbag2 recording (bag folder or MCAP file)')
    parser.add_argument('--mdf4', type=Path, metavar='FILE', help='write the recording as ASAM MDF4 to FILE (.mf4)')


def export_mdf4(args: argparse.Namespace) -> int:
    """--mdf4: every channel, operating point, pressure, stop number and controller steps into one MDF4 file."""
    from brake_bench.errors import BenchError
    from brake_bench.recording.mdf4_export import export_mdf4 as write

    out: Path = args.mdf4
    for parent in out.parents:
        if parent.exists():
            if not parent.is_dir():
                msg = f'--mdf4 {out}: {parent} is a file, not a folder'
                raise BenchError(msg)
            break
    if out.is_dir():
        msg = f'--mdf4 {out}: is a folder; give a file name (.mf4)'
        raise BenchError(msg)
    if not args.recording.exists():
        msg = f'{args.recording}: no such recording'
        raise BenchError(msg)
    path = write(args.recording, out)
    print(f'wrote {path} (MDF4)')
    return 0


def run(args: argparse.Namespace) -> int:
    """Run the exports asked for; exit 2 when none was."""
    if args.mdf4 is None:
        print('brake-bench export: say what to write (--mdf4 FILE)', file=sys.stderr)
        return 2
    return export_mdf4(args)
