"""Every custom message and service of brake_bench_msgs crosses DDS between two processes with its values intact."""

from __future__ import annotations

import array
import os
from pathlib import Path

import numpy as np
import pytest

from brake_bench_msgs import msg as bm
from brake_bench_msgs import srv as bs
from brake_bench_ros.testing import NodeLauncher, RosProbe

NODES_DIR = Path(__file__).parent / 'nodes'


@pytest.fixture
def echo(nodes: NodeLauncher, ros: RosProbe) -> None:
    nodes.env['PYTHONPATH'] = f'{NODES_DIR}{os.pathsep}{os.environ.get("PYTHONPATH", "")}'
    nodes.start('interface_echo', 'interface_echo')
    ros.wait_for_node('interface_echo')


def _roundtrip(ros: RosProbe, msg: object) -> object:
    name = type(msg).__name__
    received = ros.subscribe(f'/echo_out/{name}', type(msg))
    ros.wait_for_subscriber(f'/echo_in/{name}')
    ros.wait_for_topic(f'/echo_out/{name}')
    ros.publish(f'/echo_in/{name}', msg)
    # Discovery of our own subscription by the echo's publisher can lag: re-send until one arrives.
    try:
        return received.wait_for(1, timeout=2.0)[0]
    except TimeoutError:
        ros.publish(f'/echo_in/{name}', msg)
        return received.wait_for(1, timeout=10.0)[0]


def test_every_message_type_arrives_intact(echo: None, ros: RosProbe) -> None:
    samples = np.sin(np.arange(4096) * 0.3).astype(np.float32)
    chunk = bm.SignalChunk(
        channel='audio', unit='Pa', sample_rate_hz=51200.0, first_sample_index=2**40 + 5, full_scale=316.0
    )
    chunk.header.stamp.sec, chunk.header.frame_id = 17, 'mic'
    chunk.data = array.array('f', samples.tobytes())
    got = _roundtrip(ros, chunk)
    assert (got.channel, got.unit, got.sample_rate_hz, got.first_sample_index) == ('audio', 'Pa', 51200.0, 2**40 + 5)
    assert got.header.stamp.sec == 17
    np.testing.assert_array_equal(np.asarray(got.data, dtype=np.float32), samples)

    op = bm.OperatingPoint(pressure_bar=3.8, speed_rpm=45.0, disc_temperature_c=35.5, stale=True)
    got = _roundtrip(ros, op)
    assert (got.pressure_bar, got.speed_rpm, got.disc_temperature_c, got.stale) == (3.8, 45.0, 35.5, True)

    peaks = bm.SpectrumPeaks(
        channel='audio',
        level_reference='20 uPa',
        frequency_resolution_hz=9.77,
        frequencies_hz=[3400.5, 6801.0],
        levels_db=[92.0, 75.5],
        levels_dba=[92.6, 76.6],
        prominences_db=[30.0, 12.0],
        overall_db=95.0,
        overall_dba=94.1,
        quality=bm.SpectrumPeaks.QUALITY_CLIPPED,
    )
    got = _roundtrip(ros, peaks)
    assert list(got.frequencies_hz) == [3400.5, 6801.0]
    assert list(got.levels_dba) == [92.6, 76.6]
    assert got.quality == bm.SpectrumPeaks.QUALITY_CLIPPED

    event = bm.SquealEvent(
        event_id=42,
        channel='audio',
        state=bm.SquealEvent.STATE_ENDED,
        duration_s=2.5,
        frequency_hz=3412.0,
        frequency_min_hz=3398.0,
        frequency_max_hz=3605.0,
        peak_spl_dba=96.2,
        peak_spl_db=95.5,
        prominence_db=31.0,
        harmonic_order=2,
        fundamental_hz=3406.0,
        confirmed=True,
        operating_point=op,
    )
    got = _roundtrip(ros, event)
    assert (got.event_id, got.state, got.harmonic_order, got.confirmed) == (42, 2, 2, True)
    assert (got.frequency_hz, got.frequency_max_hz, got.peak_spl_dba) == (3412.0, 3605.0, 96.2)
    assert got.operating_point.pressure_bar == 3.8

    mode = bm.UnstableMode(
        frequency_hz=3514.0, real_part_per_s=12.5, damping_ratio=-5.7e-4, label='disc 5ND', disc_participation=0.62
    )
    got = _roundtrip(ros, mode)
    assert (got.frequency_hz, got.real_part_per_s) == (3514.0, 12.5)
    assert (got.label, got.disc_participation) == ('disc 5ND', 0.62)

    prediction = bm.CeaPrediction(
        pressure_bar=4.0,
        speed_rpm=45.0,
        disc_temperature_c=30.0,
        mu=0.4,
        table_id='t1',
        grid_distance=0.25,
        outside_grid=False,
        unstable_modes=[mode, mode],
    )
    got = _roundtrip(ros, prediction)
    assert (got.mu, got.table_id, got.grid_distance, len(got.unstable_modes)) == (0.4, 't1', 0.25, 2)
    assert got.unstable_modes[1].label == 'disc 5ND'

    status = bm.BenchStatus(
        state=bm.BenchStatus.STATE_FAULT,
        state_name='fault',
        matrix_name='short',
        run_id='r7',
        step_index=4,
        step_count=9,
        progress=0.44,
        pressure_setpoint_bar=0.0,
        speed_setpoint_rpm=0.0,
        message='interlock: over-pressure 16.4 bar > 15.0 bar',
    )
    got = _roundtrip(ros, status)
    assert (got.state, got.run_id, got.step_index, got.step_count) == (9, 'r7', 4, 9)
    assert got.message.startswith('interlock: over-pressure')


def test_every_service_answers_across_processes(echo: None, ros: RosProbe) -> None:
    res = ros.call('/echo/start_run', bs.StartRun, bs.StartRun.Request(matrix='short', run_id='r1'))
    assert (res.accepted, res.reason, res.run_id) == (True, 'matrix=short', 'r1-echo')
    res = ros.call('/echo/stop_run', bs.StopRun, bs.StopRun.Request(reason='operator'))
    assert (res.accepted, res.reason) == (True, 'operator')
    res = ros.call('/echo/get_status', bs.GetBenchStatus, bs.GetBenchStatus.Request())
    assert (res.status.state, res.status.step_index, res.status.progress) == (bm.BenchStatus.STATE_HOLDING, 3, 0.25)
    res = ros.call('/echo/set_setpoints', bs.SetSetpoints, bs.SetSetpoints.Request(pressure_bar=4.5, speed_rpm=60.0))
    assert (res.accepted, res.reason) == (False, 'pressure_bar=4.5 speed_rpm=60.0')
    res = ros.call(
        '/echo/query_cea',
        bs.QueryCea,
        bs.QueryCea.Request(pressure_bar=4.0, speed_rpm=45.0, disc_temperature_c=30.0, mu=0.4),
    )
    assert res.accepted
    assert (res.prediction.pressure_bar, res.prediction.mu) == (4.0, 0.4)
    assert res.prediction.unstable_modes[0].frequency_hz == 3514.0
