"""The `brake-bench` command line: one subcommand module per job under brake_bench.commands."""

from __future__ import annotations

import argparse
import importlib
import importlib.util
import sys
from collections.abc import Sequence

# Subcommand name -> module. Each module defines HELP (one line), add_arguments(parser) and run(args) -> int,
# and imports heavy dependencies inside run() so that `--help` stays fast.
COMMANDS: dict[str, str] = {
    'up': 'brake_bench.commands.up',
    'demo': 'brake_bench.commands.demo',
    'analyze': 'brake_bench.commands.analyze',
    'record': 'brake_bench.commands.record',
    'play': 'brake_bench.commands.play',
    'cea': 'brake_bench.commands.cea',
    'sim': 'brake_bench.commands.sim',
    'gap': 'brake_bench.commands.gap',
}


def build_parser() -> argparse.ArgumentParser:
    """Build the parser with every subcommand whose module is installed."""
    parser = argparse.ArgumentParser(
        prog='brake-bench',
        description='Brake squeal test bench: run the bench (ROS 2), analyse recordings, '
        'predict squeal by complex eigenvalue analysis and diagnose the sim-to-real gap.',
    )
    sub = parser.add_subparsers(dest='command', metavar='COMMAND', required=True)
    for name, module_name in COMMANDS.items():
        if importlib.util.find_spec(module_name) is None:
            continue
        module = importlib.import_module(module_name)
        cmd = sub.add_parser(name, help=module.HELP, description=module.HELP)
        module.add_arguments(cmd)
        cmd.set_defaults(_run=module.run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Parse the command line and run the chosen subcommand; returns the process exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args._run(args) or 0)
    except KeyboardInterrupt:
        return 130


if __name__ == '__main__':
    sys.exit(main())
