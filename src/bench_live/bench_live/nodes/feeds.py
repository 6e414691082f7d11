"""Which bench topic updates which part of the view model: one table for the bridge node and the monitor."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from bench_live import convert
from bench_live.view import BenchState
from brake_bench_ros import Topics

VIEW_TYPES: dict[str, str] = {
    Topics.STATUS: 'brake_bench_msgs/msg/BenchStatus',
    Topics.OPERATING_POINT: 'brake_bench_msgs/msg/OperatingPoint',
    Topics.PEAKS: 'brake_bench_msgs/msg/SpectrumPeaks',
    Topics.CEA_PREDICTION: 'brake_bench_msgs/msg/CeaPrediction',
    Topics.EVENTS: 'brake_bench_msgs/msg/SquealEvent',
    Topics.DIAGNOSTICS: 'diagnostic_msgs/msg/DiagnosticArray',
}
"""The topics the view model is built from, with their message types."""


def state_updaters(state: BenchState) -> dict[str, Callable[[Any], None]]:
    """For each view topic, the callback that puts one of its messages into the state."""
    return {
        Topics.STATUS: lambda m: state.set_controller(convert.controller_view(m)),
        Topics.OPERATING_POINT: lambda m: state.set_operating_point(convert.operating_point_view(m)),
        Topics.PEAKS: lambda m: state.set_levels(convert.levels_view(m)),
        Topics.CEA_PREDICTION: lambda m: state.set_prediction(convert.prediction_view(m)),
        Topics.EVENTS: lambda m: state.add_event(convert.event_view(m)),
        Topics.DIAGNOSTICS: lambda m: state.set_diagnostics(convert.diagnostic_views(m)),
    }
