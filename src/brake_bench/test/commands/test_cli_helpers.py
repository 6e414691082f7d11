"""The command-line helpers shared by the subcommands: module registration, comma lists, exit codes."""

from __future__ import annotations

import argparse
import sys

import pytest

from brake_bench.cli import add_command_modules, comma_list, exit_code
from brake_bench.errors import BenchError


def test_comma_list_strips_and_drops_empty_items() -> None:
    assert comma_list(' /bench/audio, ,/diagnostics,') == ['/bench/audio', '/diagnostics']
    assert comma_list('') == []


def test_exit_code_of_an_action(capsys: pytest.CaptureFixture[str]) -> None:
    """BenchError: one line naming the command and 2; SystemExit: its code; a normal return: 0."""

    def refuse() -> None:
        msg = 'rate = -1 must be > 0'
        raise BenchError(msg)

    assert exit_code('play', refuse) == 2
    assert capsys.readouterr().err == 'brake-bench play: rate = -1 must be > 0\n'
    assert exit_code('play', lambda: sys.exit(3)) == 3
    assert exit_code('play', sys.exit) == 0
    assert exit_code('play', lambda: None) == 0


def test_add_command_modules_registers_installed_modules_only() -> None:
    """An installed module becomes a subcommand running its run(); a module not installed is left out."""
    parser = argparse.ArgumentParser()
    sub = parser.add_subparsers(dest='command', required=True)
    modules = {'play': 'brake_bench.commands.play', 'nope': 'brake_bench.commands.no_such_command'}
    add_command_modules(sub, modules, '_go')
    args = parser.parse_args(['play', '/tmp/bag', '--rate', '2'])
    from brake_bench.commands import play

    assert args._go is play.run
    assert args.rate == 2.0
    with pytest.raises(SystemExit):
        parser.parse_args(['nope'])
