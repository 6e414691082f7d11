"""A bench view built from real bench messages, shared by the view, channel and screen tests."""

from __future__ import annotations

import pytest

from bench_live import convert
from bench_live.view import BenchState, BenchView


def _status():
    from brake_bench_msgs.msg import BenchStatus

    return BenchStatus(
        state=BenchStatus.STATE_HOLDING,
        state_name='HOLDING',
        matrix_name='demo',
        run_id='live_demo',
        step_index=2,
        step_count=4,
        progress=0.625,
        pressure_setpoint_bar=3.8,
        speed_setpoint_rpm=45.0,
        message='',
    )


def _operating_point():
    from brake_bench_msgs.msg import OperatingPoint

    return OperatingPoint(pressure_bar=3.79, speed_rpm=45.2, disc_temperature_c=41.5, stale=False)


def _peaks():
    from brake_bench_msgs.msg import SpectrumPeaks

    return SpectrumPeaks(
        channel='audio',
        level_reference='20 uPa',
        frequencies_hz=[881.0, 3521.4, 7042.8],
        levels_db=[55.0, 84.2, 61.0],
        levels_dba=[51.2, 85.1, 61.9],
        prominences_db=[12.0, 38.5, 20.1],
        overall_db=86.3,
        overall_dba=86.9,
    )


def _prediction():
    from brake_bench_msgs.msg import CeaPrediction, UnstableMode

    modes = [
        UnstableMode(frequency_hz=3528.0, real_part_per_s=21.6, label='disc 5ND', disc_participation=0.98),
        UnstableMode(frequency_hz=4325.0, real_part_per_s=3.1, label='pad bending', disc_participation=0.2),
    ]
    return CeaPrediction(
        pressure_bar=3.8, speed_rpm=45.0, disc_temperature_c=41.5, mu=0.4, table_id='baseline', unstable_modes=modes
    )


def _diagnostics():
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus

    return DiagnosticArray(
        status=[
            DiagnosticStatus(level=DiagnosticStatus.OK, name='can_driver: inputs', message='fresh'),
            DiagnosticStatus(level=DiagnosticStatus.ERROR, name='daq_driver: audio', message='clipped 3 chunks'),
            DiagnosticStatus(level=DiagnosticStatus.WARN, name='can_driver: setpoints', message='late ack'),
        ]
    )


def _event(event_id: int, state: int, frequency_hz: float):
    from brake_bench_msgs.msg import SquealEvent

    msg = SquealEvent(
        event_id=event_id,
        channel='audio',
        state=state,
        duration_s=1.25,
        frequency_hz=frequency_hz,
        peak_spl_dba=85.1,
        peak_spl_db=84.2,
        harmonic_order=1,
        confirmed=True,
    )
    msg.start.sec = 12
    msg.operating_point.pressure_bar = 3.8
    msg.operating_point.speed_rpm = 45.0
    return msg


@pytest.fixture
def state() -> BenchState:
    s = BenchState(max_events=3)
    s.set_controller(convert.controller_view(_status()))
    s.set_operating_point(convert.operating_point_view(_operating_point()))
    s.set_levels(convert.levels_view(_peaks()))
    s.set_prediction(convert.prediction_view(_prediction()))
    s.set_diagnostics(convert.diagnostic_views(_diagnostics()))
    s.add_event(convert.event_view(_event(1, 2, 3519.0)))
    s.add_event(convert.event_view(_event(2, 0, 3521.0)))
    return s


@pytest.fixture
def view(state: BenchState) -> BenchView:
    return state.snapshot()


@pytest.fixture
def event():
    return _event
