"""DDS tests of the CAN and DAQ drivers run alone, as on the hardware bench, from replay files."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import can
import numpy as np
import pytest
import soundfile

from brake_bench_drivers.codec import BenchCodec, Quantity

pytestmark = pytest.mark.dds


def _level(status) -> int:
    return status.level[0] if isinstance(status.level, bytes) else int(status.level)


@pytest.mark.parametrize(
    ('module', 'ros_args', 'expected'),
    [
        ('daq_driver', ['-p', 'sample_rate_hz:=100.0'], 'daq_driver: sample_rate_hz = 100 is outside [1000, 51200] Hz'),
        (
            'can_driver',
            ['-p', 'publish_rate_hz:=-1.0'],
            'can_driver: parameter publish_rate_hz = -1.0 must be a positive',
        ),
        (
            'bench_drivers',
            ['-p', 'clock_period_s:=0.0'],
            'bench_drivers: parameter clock_period_s = 0.0 must be a positive',
        ),
        ('daq_driver', ['-p', 'qos_depth:=deep'], "daq_driver: parameter qos_depth = 'deep' must be an integer"),
        ('can_driver', ['-p', 'bitrate:=-500'], 'can_driver: parameter bitrate = -500 must be >= 0'),
    ],
)
def test_bad_parameter_exits_2_naming_it(module: str, ros_args: list[str], expected: str) -> None:
    """Each driver entry point refuses a bad parameter with exit code 2 and one line naming it, no traceback."""
    proc = subprocess.run(
        [sys.executable, '-m', f'brake_bench_drivers.nodes.{module}', '--ros-args', *ros_args],
        capture_output=True,
        text=True,
        timeout=120,
        env=dict(os.environ),
        check=False,
    )
    assert proc.returncode == 2, proc.stderr
    assert expected in proc.stderr
    assert 'Traceback' not in proc.stderr


def test_daq_driver_replays_a_file_calibrated(ros, nodes, tmp_path: Path) -> None:
    """A 3-column volts file, audio in column 2 and vibration in 0, comes out as Pa and m/s^2, contiguous."""
    from brake_bench_msgs.msg import SignalChunk

    rate = 20000
    n = rate // 2
    audio_v = 0.05 * np.where(np.sin(np.arange(n)) >= 0.0, 1.0, -1.0)  # +-1 Pa
    volts = np.column_stack([np.full(n, -0.1), np.full(n, 3.0), audio_v])  # -1 g, an unused channel, audio
    soundfile.write(str(tmp_path / 'run.wav'), volts, rate, subtype='FLOAT')
    audio = ros.subscribe('/bench/audio', SignalChunk)
    vibration = ros.subscribe('/bench/vibration', SignalChunk)
    nodes.start(
        'brake_bench_drivers.nodes.daq_driver',
        'daq_driver',
        params={
            'backend': 'replay',
            'replay_path': str(tmp_path / 'run.wav'),
            'replay_realtime': False,
            'sample_rate_hz': float(rate),
            'chunk_duration_s': 0.05,
            'wait_for_subscribers_s': 20.0,
            'input_channels': [2, 0],
        },
    )
    chunks = audio.wait_for(10, timeout=30.0)
    assert [c.first_sample_index for c in chunks] == list(range(0, 10000, 1000))
    data = np.concatenate([np.asarray(c.data) for c in chunks])
    np.testing.assert_allclose(np.abs(data), 1.0, rtol=1e-5)
    vib = vibration.wait_for(10, timeout=10.0)
    np.testing.assert_allclose(np.concatenate([np.asarray(c.data) for c in vib]), -9.80665, rtol=1e-5)


def test_daq_driver_reports_wrong_rate_file_and_stays_up(ros, nodes, tmp_path: Path) -> None:
    """A 48 kHz file for a 20 kHz DAQ: ERROR on /diagnostics naming both rates, no data, no crash."""
    from diagnostic_msgs.msg import DiagnosticArray

    soundfile.write(str(tmp_path / 'r48.wav'), np.zeros((4800, 2)), 48000, subtype='FLOAT')
    diag = ros.subscribe('/diagnostics', DiagnosticArray)
    proc = nodes.start(
        'brake_bench_drivers.nodes.daq_driver',
        'daq_driver',
        params={'backend': 'replay', 'replay_path': str(tmp_path / 'r48.wav'), 'sample_rate_hz': 20000.0},
    )
    msgs = diag.wait_for(lambda m: any('daq_driver' in s.name for a in m for s in a.status), timeout=30.0)
    status = next(s for a in msgs for s in a.status if s.name == 'daq_driver: audio')
    assert _level(status) == 2
    assert 'sample rate 48000 Hz' in status.message
    assert 'sample_rate_hz = 20000' in status.message
    assert proc.popen.poll() is None


def test_can_driver_decodes_a_replayed_log(ros, nodes, tmp_path: Path, codec: BenchCodec) -> None:
    """Frames from a CAN log are decoded with the DBC into the operating point and standard messages."""
    from sensor_msgs.msg import FluidPressure

    from brake_bench_msgs.msg import OperatingPoint

    path = tmp_path / 'bench.log'
    with can.Logger(str(path)) as logger:
        for i in range(3000):  # 30 s at the pressure frame rate
            t = 1000.0 + 0.01 * i
            frames = [codec.encode(Quantity.PRESSURE, 3.75, i)]
            if i % 2 == 0:
                frames.append(codec.encode(Quantity.SPEED, 45.5, i // 2))
            if i % 10 == 0:
                frames.append(codec.encode(Quantity.TEMPERATURE, 33.4, i // 10))
            for frame_id, data in frames:
                logger.on_message_received(
                    can.Message(timestamp=t, arbitration_id=frame_id, data=data, is_extended_id=False)
                )
    ops = ros.subscribe('/bench/operating_point', OperatingPoint)
    pressure = ros.subscribe('/bench/pressure', FluidPressure)
    nodes.start(
        'brake_bench_drivers.nodes.can_driver',
        'can_driver',
        params={'backend': 'replay', 'replay_path': str(path), 'replay_realtime': True},
    )
    msgs = ops.wait_for(lambda m: any(not o.stale for o in m), timeout=30.0)
    fresh = next(o for o in msgs if not o.stale)
    assert fresh.pressure_bar == pytest.approx(3.75, abs=1e-3)
    assert fresh.speed_rpm == pytest.approx(45.5, abs=0.05)
    assert fresh.disc_temperature_c == pytest.approx(33.4, abs=0.05)
    assert pressure.wait_for(1, timeout=10.0)[0].fluid_pressure == pytest.approx(3.75e5, abs=100.0)
