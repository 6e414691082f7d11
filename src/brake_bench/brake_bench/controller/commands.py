"""Telling the controller's own actuator commands from anyone else's, from the drivers' command reports."""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

from brake_bench.controller.sequencer import Setpoints
from brake_bench_ros.commands import CommandReport

RECENT_COMMANDS = 16


@dataclass(frozen=True)
class ForeignCommand:
    """A command the drivers accepted (or refused) that the controller did not send."""

    driver: str  # the diagnostic status name of the driver's report
    report: CommandReport
    refused: bool  # True: the drivers refused it (nothing changed); False: the actuators follow it

    def describe(self) -> str:
        """One line naming the command, its caller and the driver."""
        if self.refused:
            return f'{self.driver} refused a command not sent by the controller: {self.report.last_refusal}'
        return f'{self.driver} accepted setpoints not commanded by the controller: {self.report.describe()}'


class CommandWatch:
    """Remembers what the controller sent and checks each driver report against it.

    A report is the controller's own when its caller is the controller and its values are among the last
    commands sent. The first report of each driver is the baseline (commands from before this controller started
    are not judged, unless their caller is someone else).
    """

    def __init__(self, caller: str) -> None:
        self.caller = caller
        self._sent: deque[Setpoints] = deque(maxlen=RECENT_COMMANDS)
        self._seen: dict[str, tuple[int, int]] = {}  # driver -> (accepted_total, refused_total) last judged
        self.last_foreign: ForeignCommand | None = None

    def note_sent(self, setpoints: Setpoints) -> None:
        """Record a command the controller is about to send."""
        self._sent.append(setpoints)

    def _ours(self, report: CommandReport) -> bool:
        if report.caller != self.caller:
            return False
        return any(s.pressure_bar == report.pressure_bar and s.speed_rpm == report.speed_rpm for s in self._sent)

    def check(self, driver: str, report: CommandReport) -> ForeignCommand | None:
        """The foreign command this report shows for the first time, or None."""
        totals = (report.accepted_total, report.refused_total)
        before = self._seen.get(driver)
        self._seen[driver] = totals
        if before is None:  # baseline: judge only a command of someone else
            if report.accepted_total and report.caller != self.caller:
                self.last_foreign = ForeignCommand(driver, report, refused=False)
                return self.last_foreign
            return None
        if report.accepted_total > before[0] and not self._ours(report):
            self.last_foreign = ForeignCommand(driver, report, refused=False)
            return self.last_foreign
        if report.refused_total > before[1] and f'(from {self.caller})' not in report.last_refusal:
            self.last_foreign = ForeignCommand(driver, report, refused=True)
            return self.last_foreign
        return None
