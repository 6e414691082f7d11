"""The view model's values of the bench's messages (read by field name; no rclpy needed)."""

from __future__ import annotations

from typing import Any

from bench_live.view import (
    ControllerView,
    DiagnosticView,
    EventView,
    LevelsView,
    Mode,
    OperatingPointView,
    PredictionView,
    Tone,
)

EVENT_STATES = ('ONSET', 'ONGOING', 'ENDED')
"""SquealEvent.STATE_* by value."""


def seconds(stamp: Any) -> float:
    """Seconds of a builtin_interfaces/Time."""
    return float(stamp.sec) + float(stamp.nanosec) * 1e-9


def controller_view(msg: Any) -> ControllerView:
    """ControllerView of a brake_bench_msgs/BenchStatus."""
    return ControllerView(
        state_name=str(msg.state_name),
        matrix_name=str(msg.matrix_name),
        run_id=str(msg.run_id),
        step_index=int(msg.step_index),
        step_count=int(msg.step_count),
        progress=float(msg.progress),
        pressure_setpoint_bar=float(msg.pressure_setpoint_bar),
        speed_setpoint_rpm=float(msg.speed_setpoint_rpm),
        message=str(msg.message),
    )


def operating_point_view(msg: Any) -> OperatingPointView:
    """OperatingPointView of a brake_bench_msgs/OperatingPoint."""
    return OperatingPointView(
        float(msg.pressure_bar), float(msg.speed_rpm), float(msg.disc_temperature_c), bool(msg.stale)
    )


def levels_view(msg: Any) -> LevelsView:
    """LevelsView of a brake_bench_msgs/SpectrumPeaks (tones loudest first)."""
    dba = list(msg.levels_dba)
    tones = [
        Tone(float(f), float(db), float(dba[i]) if i < len(dba) else float('nan'), float(p))
        for i, (f, db, p) in enumerate(zip(msg.frequencies_hz, msg.levels_db, msg.prominences_db, strict=False))
    ]
    tones.sort(key=lambda t: -t.level_db)
    return LevelsView(
        channel=str(msg.channel),
        time_s=seconds(msg.header.stamp),
        overall_db=float(msg.overall_db),
        overall_dba=float(msg.overall_dba),
        reference=str(msg.level_reference),
        tones=tuple(tones),
    )


def prediction_view(msg: Any) -> PredictionView:
    """PredictionView of a brake_bench_msgs/CeaPrediction."""
    modes = tuple(
        Mode(float(m.frequency_hz), float(m.real_part_per_s), str(m.label), float(m.disc_participation))
        for m in msg.unstable_modes
    )
    return PredictionView(
        pressure_bar=float(msg.pressure_bar),
        speed_rpm=float(msg.speed_rpm),
        disc_temperature_c=float(msg.disc_temperature_c),
        mu=float(msg.mu),
        outside_grid=bool(msg.outside_grid),
        table_id=str(msg.table_id),
        modes=modes,
    )


def event_view(msg: Any) -> EventView:
    """EventView of a brake_bench_msgs/SquealEvent."""
    state = int(msg.state)
    return EventView(
        event_id=int(msg.event_id),
        channel=str(msg.channel),
        state=EVENT_STATES[state] if 0 <= state < len(EVENT_STATES) else str(state),
        start_s=seconds(msg.start),
        duration_s=float(msg.duration_s),
        frequency_hz=float(msg.frequency_hz),
        peak_spl_dba=float(msg.peak_spl_dba),
        peak_spl_db=float(msg.peak_spl_db),
        harmonic_order=int(msg.harmonic_order),
        confirmed=bool(msg.confirmed),
        pressure_bar=float(msg.operating_point.pressure_bar),
        speed_rpm=float(msg.operating_point.speed_rpm),
    )


def diagnostic_views(msg: Any) -> list[DiagnosticView]:
    """DiagnosticViews of a diagnostic_msgs/DiagnosticArray."""
    out = []
    for status in msg.status:
        level = status.level
        level = int.from_bytes(level, 'little') if isinstance(level, bytes) else int(level)
        out.append(DiagnosticView(str(status.name), level, str(status.message)))
    return out
