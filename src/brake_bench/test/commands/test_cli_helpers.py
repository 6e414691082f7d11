"""The command-line helpers shared by the subcommands: module registration, comma lists, exit codes."""

from __future__ import annotations

import argparse

import pytest

from brake_bench.cli import add_command_modules, comma_list, main
from brake_bench.errors import BenchError, BenchFailedError


def test_comma_list_strips_and_drops_empty_items() -> None:
    assert comma_list(' /bench/audio, ,/diagnostics,') == ['/bench/audio', '/diagnostics']
    assert comma_list('') == []


@pytest.mark.parametrize(
    ('error', 'code', 'line'),
    [
        (BenchError('rate = -1 must be > 0'), 2, 'brake-bench stop: rate = -1 must be > 0'),
        (
            BenchFailedError('service /bench/stop_run not available'),
            1,
            'brake-bench stop: service /bench/stop_run not available',
        ),
        (IsADirectoryError(21, 'Is a directory', 'out.csv'), 2, 'brake-bench stop: out.csv: Is a directory'),
        (
            ZeroDivisionError('float division by zero'),
            1,
            'brake-bench stop: internal error (ZeroDivisionError: float division by zero); '
            'please report it, BRAKE_BENCH_TRACEBACK=1 shows where',
        ),
        (SystemExit(3), 3, ''),
    ],
)
def test_main_is_the_one_place_errors_become_exit_codes(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], error: BaseException, code: int, line: str
) -> None:
    """BenchError: one line and 2; BenchFailedError: one line and 1; OSError: path and reason, 2; a defect: 1."""
    from brake_bench.commands import stop

    def fail(_args: argparse.Namespace) -> int:
        raise error

    monkeypatch.delenv('BRAKE_BENCH_TRACEBACK', raising=False)
    monkeypatch.setattr(stop, 'run', fail)
    assert main(['stop']) == code
    err = capsys.readouterr().err
    assert err == (f'{line}\n' if line else '')
    assert 'Traceback' not in err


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
