"""The `brake-bench` command line: one subcommand module per job under brake_bench.commands."""

from __future__ import annotations

import argparse
import importlib
import importlib.util
import os
import sys
from collections.abc import Mapping, Sequence

# Subcommand name -> module. Each module defines HELP (one line), add_arguments(parser) and run(args) -> int,
# and imports heavy dependencies inside run() so that `--help` stays fast.
COMMANDS: dict[str, str] = {
    'up': 'brake_bench.commands.up',
    'run': 'brake_bench.commands.run',
    'stop': 'brake_bench.commands.stop',
    'status': 'brake_bench.commands.status',
    'monitor': 'brake_bench.commands.monitor',
    'demo': 'brake_bench.commands.demo',
    'analyze': 'brake_bench.commands.analyze',
    'export': 'brake_bench.commands.export',
    'record': 'brake_bench.commands.record',
    'play': 'brake_bench.commands.play',
    'cea': 'brake_bench.commands.cea',
    'sim': 'brake_bench.commands.sim',
    'gap': 'brake_bench.commands.gap',
    'calibrate-mic': 'brake_bench.commands.calibrate_mic',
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


def main(argv: Sequence[str] | None = None) -> int:
    """Parse the command line and run the chosen subcommand; returns the process exit code.

    The one place where errors become exit codes: a BenchError (bad input) is one line on stderr and 2, a
    BenchFailedError (the bench failed) one line and 1, an OSError (a path that cannot be read or written) one line
    naming the path and 2. Anything else is a defect of the program: one line saying so and 1; the traceback
    only with BRAKE_BENCH_TRACEBACK=1.
    """
    from bench_config.errors import BenchError

    parser = build_parser()
    args = parser.parse_args(argv)
    prefix = f'brake-bench {args.command}'
    try:
        return int(args._run(args) or 0)
    except KeyboardInterrupt:
        return 130
    except SystemExit as exc:  # a node's main ends with SystemExit(code)
        return exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 2)
    except BenchError as exc:
        print(f'{prefix}: {exc}', file=sys.stderr)
        return exc.exit_code
    except OSError as exc:
        print(f'{prefix}: {os_error_line(exc)}', file=sys.stderr)
        return 2
    except Exception as exc:
        if os.environ.get('BRAKE_BENCH_TRACEBACK'):
            raise
        print(
            f'{prefix}: internal error ({type(exc).__name__}: {exc}); please report it, '
            'BRAKE_BENCH_TRACEBACK=1 shows where',
            file=sys.stderr,
        )
        return 1


def os_error_line(exc: OSError) -> str:
    """'path: reason' of an OSError ('out.txt: Is a directory'), the path first as every other message."""
    reason = exc.strerror or str(exc)
    paths = [str(p) for p in (exc.filename, exc.filename2) if p is not None]
    return f'{" -> ".join(paths)}: {reason}' if paths else reason


if __name__ == '__main__':
    sys.exit(main())
