"""Telling the controller's own commands from foreign ones in the drivers' command reports."""

from __future__ import annotations

from brake_bench.controller.commands import CommandWatch
from brake_bench.controller.sequencer import Setpoints
from brake_bench_ros.commands import CommandReport

ME = '/bench_controller'
DRIVER = 'can_driver: setpoints'


def _report(p: float, v: float, caller: str, accepted: int, refused: int = 0, refusal: str = '') -> CommandReport:
    return CommandReport(p, v, caller, accepted, refused, refusal)


def test_own_commands_pass_and_foreign_ones_are_named() -> None:
    """Own values with own name pass; another caller, or own name with values never sent, is foreign."""
    watch = CommandWatch(ME)
    assert watch.check(DRIVER, _report(0.0, 0.0, 'none (released at start)', 0)) is None  # baseline
    watch.note_sent(Setpoints(2.0, 80.0))
    assert watch.check(DRIVER, _report(2.0, 80.0, ME, 1)) is None
    assert watch.check(DRIVER, _report(2.0, 80.0, ME, 1)) is None  # the periodic repeat of the same report
    foreign = watch.check(DRIVER, _report(0.0, 45.0, 'intruder', 2))
    assert foreign is not None and not foreign.refused
    assert foreign.describe() == (
        'can_driver: setpoints accepted setpoints not commanded by the controller: 0 bar, 45 rpm from intruder'
    )
    spoofed = watch.check(DRIVER, _report(3.0, 50.0, ME, 3))
    assert spoofed is not None and 'accepted setpoints not commanded' in spoofed.describe()


def test_refused_foreign_commands_are_reported_refused() -> None:
    """A refusal of someone else's command is foreign but refused; a refusal of the controller's own is not."""
    watch = CommandWatch(ME)
    watch.check(DRIVER, _report(0.0, 0.0, 'x', 0))
    refused = watch.check(DRIVER, _report(0.0, 0.0, 'x', 0, 1, 'pressure_bar = 9.5 bar is outside (from intruder)'))
    assert refused is not None and refused.refused
    assert watch.check(DRIVER, _report(0.0, 0.0, 'x', 0, 2, f'speed_rpm = 500 rpm is outside (from {ME})')) is None


def test_a_foreign_last_command_seen_at_start_is_reported() -> None:
    """The first report shows a command of someone else: foreign at once; of a previous controller: baseline."""
    assert CommandWatch(ME).check(DRIVER, _report(3.0, 50.0, 'dds_peer', 4)) is not None
    assert CommandWatch(ME).check(DRIVER, _report(0.0, 0.0, ME, 9)) is None
