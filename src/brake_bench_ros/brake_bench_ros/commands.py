"""The drivers' report of the last actuator command they accepted, on /diagnostics, read back by the controller.

The drivers publish it (status `<driver>: setpoints`) at once on every accepted or refused command and with
their periodic diagnostics; the controller compares it with what it commanded, so a command from anyone else is
noticed within one message (a FAULT during a run, a warning outside one).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from diagnostic_msgs.msg import DiagnosticStatus, KeyValue

REPORT_SUFFIX = ': setpoints'
"""The status name is the driver node's name followed by this."""

UNNAMED_CALLER = '(caller not named)'


@dataclass(frozen=True)
class CommandReport:
    """The last accepted setpoints, who sent them, and the totals of accepted and refused commands."""

    pressure_bar: float
    speed_rpm: float
    caller: str
    accepted_total: int
    refused_total: int
    last_refusal: str = ''

    def to_values(self) -> list[KeyValue]:
        """The key values of the diagnostic status (units in the keys)."""
        return [
            KeyValue(key='last_command_pressure_bar', value=repr(self.pressure_bar)),
            KeyValue(key='last_command_speed_rpm', value=repr(self.speed_rpm)),
            KeyValue(key='last_command_caller', value=self.caller),
            KeyValue(key='commands_accepted_total', value=str(self.accepted_total)),
            KeyValue(key='commands_refused_total', value=str(self.refused_total)),
            KeyValue(key='last_refusal', value=self.last_refusal),
        ]

    def describe(self) -> str:
        """One line with units."""
        return f'{self.pressure_bar:g} bar, {self.speed_rpm:g} rpm from {self.caller}'


def is_command_report(status: DiagnosticStatus) -> bool:
    """Whether a diagnostic status is a driver's command report."""
    return status.name.endswith(REPORT_SUFFIX)


def read_command_report(status: DiagnosticStatus) -> CommandReport | None:
    """The report a status carries, or None when it is not one or its values do not parse."""
    if not is_command_report(status):
        return None
    values = {kv.key: kv.value for kv in status.values}
    try:
        report = CommandReport(
            pressure_bar=float(values['last_command_pressure_bar']),
            speed_rpm=float(values['last_command_speed_rpm']),
            caller=values['last_command_caller'],
            accepted_total=int(values['commands_accepted_total']),
            refused_total=int(values['commands_refused_total']),
            last_refusal=values.get('last_refusal', ''),
        )
    except (KeyError, ValueError):
        return None
    if not (math.isfinite(report.pressure_bar) and math.isfinite(report.speed_rpm)):
        return None
    return report
