"""The `brake-bench` command line: one subcommand module per job under brake_bench.commands."""

from __future__ import annotations

import argparse
import importlib
import importlib.util
import sys
from collections.abc import Callable, Mapping, Sequence

# Subcommand name -> module. Each module defines HELP (one line), add_arguments(parser) and run(args) -> int,
# and imports heavy dependencies inside run() so that `--help` stays fast.
COMMANDS: dict[str, str] = {
    'up': 'brake_bench.commands.up',
    'run': 'brake_bench.commands.run',
    'stop': 'brake_bench.commands.stop',
    'status': 'brake_bench.commands.status',
    'demo': 'brake_bench.commands.demo',
    'analyze': 'brake_bench.commands.analyze',
    'record': 'brake_bench.commands.record',
    'play': 'brake_bench.commands.play',
    'cea': 'brake_bench.commands.cea',
    'sim': 'brake_bench.commands.sim',
    'gap': 'brake_bench.commands.gap',
    'ema': 'brake_bench.commands.ema',
    'model': 'brake_bench.commands.model',
}


def build_parser() -> argparse.ArgumentParser:
    """Build the parser with every subcommand whose module is installed."""
    parser = argparse.ArgumentParser(
        prog='brake-bench',
        description='Brake squeal test bench: run the bench (ROS 2), analyse recordings, '
        'predict squeal by complex eigenvalue analysis and diagnose the sim-to-real gap.',
    )
    sub = parser.add_subparsers(dest='command', metavar='COMMAND', required=True)
    add_command_modules(sub, COMMANDS, '_run')
    return parser


def add_command_modules(sub: argparse._SubParsersAction, modules: Mapping[str, str], run_key: str) -> None:
    """Add a subparser per installed module (HELP, add_arguments, run); its run() goes to args.<run_key>."""
    for name, module_name in modules.items():
        if importlib.util.find_spec(module_name) is None:
            continue
        module = importlib.import_module(module_name)
        cmd = sub.add_parser(name, help=module.HELP, description=module.HELP)
        module.add_arguments(cmd)
        cmd.set_defaults(**{run_key: module.run})


def comma_list(text: str) -> list[str]:
    """The non-empty, stripped items of a comma-separated option ('a, b,' -> ['a', 'b'])."""
    return [item.strip() for item in text.split(',') if item.strip()]


def exit_code(command: str, action: Callable[[], object]) -> int:
    """Run a command's action: BenchError -> `brake-bench COMMAND: message` on stderr and 2, SystemExit -> its code."""
    from brake_bench.errors import BenchError

    try:
        action()
    except BenchError as exc:
        print(f'brake-bench {command}: {exc}', file=sys.stderr)
        return 2
    except SystemExit as exc:
        return int(exc.code or 0)
    return 0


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
