"""Conversion of the drivers' health reports to diagnostic_msgs, shared by the driver nodes."""

from __future__ import annotations

from collections.abc import Iterable

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.time import Time

from brake_bench_drivers.diagnostics import Report


def diagnostic_array(reports: Iterable[Report], prefix: str, hardware_id: str, stamp: Time) -> DiagnosticArray:
    """A DiagnosticArray with one status per report, named '<prefix>: <stream>'."""
    array = DiagnosticArray()
    array.header.stamp = stamp.to_msg()
    for report in reports:
        status = DiagnosticStatus()
        status.level = bytes([int(report.level)])
        status.name = f'{prefix}: {report.name}'
        status.message = report.message
        status.hardware_id = hardware_id
        status.values = [KeyValue(key=k, value=v) for k, v in report.values.items()]
        array.status.append(status)
    return array
