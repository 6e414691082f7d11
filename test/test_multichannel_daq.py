"""A 4-microphone + 2-accelerometer simulated DAQ: recorded over DDS, analysed and reported per channel."""

from __future__ import annotations

import csv
import json
import signal
from pathlib import Path
from typing import Any

import pytest

from brake_bench.bag import read_messages
from brake_bench.cli import main
from brake_bench_ros.testing import write_params_file

pytestmark = pytest.mark.dds

MICS = ['mic_front', 'mic_rear', 'mic_left', 'mic_right']
ACCELS = ['accel_caliper', 'accel_knuckle']
CHANNELS = {
    'channel_names': [*MICS, *ACCELS],
    'channel_kinds': ['microphone'] * 4 + ['accelerometer'] * 2,
    'channel_sensitivities': [0.050, 0.0316, 0.050, 0.0125, 0.100, 0.0102],  # V/Pa and V/g
    'channel_units': ['Pa'] * 4 + ['g', 'g'],
    'channel_sim_gains_db': [0.0, -3.0, -6.0, -9.0, 0.0, -1.0],
}


def _stamp(msg: Any) -> float:
    return msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9


def _rows(path: Path) -> list[dict[str, str]]:
    with path.open(newline='') as f:
        return list(csv.DictReader(f))


def test_six_channel_daq_recorded_analysed_reported(ros, nodes, tmp_path: Path) -> None:
    """Every channel is published, recorded and analysed: the squeal heard on each microphone and accelerometer."""
    from brake_bench_msgs.msg import OperatingPoint
    from brake_bench_msgs.srv import SetSetpoints

    params = write_params_file(
        tmp_path / 'params.yaml',
        {
            'bench_drivers': {'seed': 1, 'real_time_factor': 2.0, 'publish_clock': True},
            'can_driver': {'backend': 'sim', 'stale_cycles': 100.0},
            'daq_driver': {'backend': 'sim', 'sample_rate_hz': 20000.0, **CHANNELS},
            'bench_recorder': {
                'output': str(tmp_path / 'rec'),
                'split_s': 2.0,
                'use_sim_time': True,
                'topics': [
                    '/bench/audio=brake_bench_msgs/msg/SignalChunk',
                    '/bench/vibration=brake_bench_msgs/msg/SignalChunk',
                    '/bench/operating_point=brake_bench_msgs/msg/OperatingPoint',
                    '/bench/pressure=sensor_msgs/msg/FluidPressure',
                ],
                'topic_prefixes': [''],
            },
        },
    )
    recorder = nodes.start('brake_bench.nodes.recorder', 'bench_recorder', params_file=params)
    ros.wait_for_node('bench_recorder', timeout=30.0)
    ops = ros.subscribe('/bench/operating_point', OperatingPoint)
    drivers = nodes.start('brake_bench_drivers.nodes.bench_drivers', 'bench_drivers', params_file=params)
    ros.wait_for_service('/bench/set_setpoints', SetSetpoints, timeout=30.0)
    assert ros.call(
        '/bench/set_setpoints', SetSetpoints, SetSetpoints.Request(pressure_bar=0.0, speed_rpm=50.0)
    ).accepted
    ops.wait_for(lambda m: bool(m) and abs(m[-1].speed_rpm - 50.0) < 1.5, timeout=60.0)
    assert ros.call(
        '/bench/set_setpoints', SetSetpoints, SetSetpoints.Request(pressure_bar=3.9, speed_rpm=50.0)
    ).accepted
    start = _stamp(ops.wait_for(lambda m: bool(m) and m[-1].pressure_bar > 3.0, timeout=30.0)[-1])
    ops.wait_for(lambda m: _stamp(m[-1]) > start + 4.0, timeout=60.0)
    assert ros.call(
        '/bench/set_setpoints', SetSetpoints, SetSetpoints.Request(pressure_bar=0.0, speed_rpm=50.0)
    ).accepted
    ops.wait_for(lambda m: _stamp(m[-1]) > start + 6.0, timeout=60.0)
    recorder.signal(signal.SIGINT)
    assert recorder.popen.wait(timeout=30) == 0
    drivers.signal(signal.SIGINT)
    drivers.popen.wait(timeout=30)

    rec = tmp_path / 'rec'
    channels = {(m.topic, m.msg.channel, m.msg.unit) for m in read_messages(rec, ['/bench/audio', '/bench/vibration'])}
    assert channels == {('/bench/audio', c, 'Pa') for c in MICS} | {('/bench/vibration', c, 'm/s^2') for c in ACCELS}

    out = tmp_path / 'analysis'
    assert main(['analyze', str(rec), '--out', str(out), '--quiet']) == 0
    sound = [e for e in _rows(out / 'events.csv') if e['harmonic_order'] == '1']
    squeals = {e['channel']: e for e in sound if 3250.0 < float(e['frequency_hz']) < 3550.0}
    assert set(squeals) == set(MICS)  # heard on every microphone, each its own event
    levels = [float(squeals[c]['peak_spl_db']) for c in MICS]
    # the simulated sensors sit 0, 3, 6, 9 dB below the reference: the calibration of each channel holds
    assert [levels[0] - x for x in levels] == pytest.approx([0.0, 3.0, 6.0, 9.0], abs=1.0)
    assert all(squeals[c]['confirmed'] == '1' for c in MICS)  # confirmed by the accelerometers
    vibration = {e['channel'] for e in _rows(out / 'vibration_events.csv') if 3250 < float(e['frequency_hz']) < 3550}
    assert vibration == set(ACCELS)
    runs = _rows(out / 'runs.csv')
    # one application (cut from the pressure trace), one squeal: the four microphones' events are one squeal
    assert [(r['run_id'], r['squeal'], r['n_events']) for r in runs] == [('pressure', '1', '1')]
    summary = json.loads((out / 'summary.json').read_text())
    assert set(summary['recordings'][0]['channels']) == set(MICS + ACCELS)
    for c in MICS + ACCELS:
        assert (out / f'spectrogram_rec_{c}.png').stat().st_size > 1000
    report = (out / 'report.md').read_text()
    assert all(c in report for c in MICS + ACCELS)
