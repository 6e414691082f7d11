"""DDS tests of the simulated bench process: CAN driver + DAQ driver + plant, checked from another process."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from scipy import signal

from brake_bench_ros.testing import write_params_file

pytestmark = pytest.mark.dds

MODULE = 'brake_bench_drivers.nodes.bench_drivers'


def _params(tmp_path: Path, sim: dict[str, Any] | None = None, daq: dict[str, Any] | None = None) -> Path:
    return write_params_file(
        tmp_path / 'bench_drivers.yaml',
        {
            'bench_drivers': {
                'seed': 1,
                'real_time_factor': 3.0,
                'publish_clock': True,  # the default truth (engine)
                **(sim or {}),
            },
            'can_driver': {'backend': 'sim', 'publish_rate_hz': 20.0, 'pressure_max_bar': 10.0},
            'daq_driver': {'backend': 'sim', 'sample_rate_hz': 20000.0, 'chunk_duration_s': 0.05, **(daq or {})},
        },
    )


def _stamp(msg: Any) -> float:
    return msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9


def _status(diag_msgs: list[Any], name: str) -> Any | None:
    for array in reversed(diag_msgs):
        for status in array.status:
            if status.name == name:
                return status
    return None


def _value(status: Any, key: str) -> str:
    return next(kv.value for kv in status.values if kv.key == key)


def test_setpoints_over_can_drive_plant_and_signals_are_calibrated(ros, nodes, tmp_path: Path) -> None:
    """Setpoints go out as CAN frames the plant obeys; decoded values, units, continuity and squeal arrive."""
    from diagnostic_msgs.msg import DiagnosticArray
    from sensor_msgs.msg import FluidPressure, Temperature

    from brake_bench_msgs.msg import OperatingPoint, SignalChunk
    from brake_bench_msgs.srv import SetSetpoints

    diag = ros.subscribe('/diagnostics', DiagnosticArray)
    nodes.start(MODULE, 'bench_drivers', params_file=_params(tmp_path))
    ros.wait_for_service('/bench/set_setpoints', SetSetpoints, timeout=30.0)
    refused = ros.call(
        '/bench/set_setpoints', SetSetpoints, SetSetpoints.Request(pressure_bar=float('nan'), speed_rpm=50.0)
    )
    assert not refused.accepted
    assert 'pressure_bar = nan' in refused.reason
    refused = ros.call('/bench/set_setpoints', SetSetpoints, SetSetpoints.Request(pressure_bar=4.0, speed_rpm=900.0))
    assert not refused.accepted
    assert 'speed_rpm = 900 rpm' in refused.reason

    ops = ros.subscribe('/bench/operating_point', OperatingPoint)
    pressures = ros.subscribe('/bench/pressure', FluidPressure)
    temperatures = ros.subscribe('/bench/disc_temperature', Temperature)
    audio = ros.subscribe('/bench/audio', SignalChunk)
    vibration = ros.subscribe('/bench/vibration', SignalChunk)
    ok = ros.call('/bench/set_setpoints', SetSetpoints, SetSetpoints.Request(pressure_bar=0.0, speed_rpm=50.0))
    assert ok.accepted
    ops.wait_for(lambda m: any(abs(o.speed_rpm - 50.0) < 1.5 for o in m), timeout=30.0)
    ok = ros.call('/bench/set_setpoints', SetSetpoints, SetSetpoints.Request(pressure_bar=3.9, speed_rpm=50.0))
    assert ok.accepted
    # hold 4 simulated seconds at the setpoint: the operating point shows it, decoded from CAN frames
    start = _stamp(ops.wait_for(1, timeout=10.0)[-1])
    held = ops.wait_for(lambda m: _stamp(m[-1]) > start + 4.0, timeout=40.0)
    late = [o for o in held if _stamp(o) > start + 2.5]
    assert np.median([o.pressure_bar for o in late]) == pytest.approx(3.9, abs=0.1)
    assert np.median([o.speed_rpm for o in late]) == pytest.approx(50.0, abs=1.0)
    assert all(20.0 < o.disc_temperature_c < 60.0 for o in late)
    assert not late[-1].stale
    fluid = pressures.wait_for(1)[-1]
    assert fluid.fluid_pressure == pytest.approx(3.9e5, abs=0.2e5)  # Pa
    assert 20.0 < temperatures.wait_for(1)[-1].temperature < 60.0  # degC

    chunks = audio.wait_for(60, timeout=30.0)
    assert {(c.unit, c.channel, c.sample_rate_hz, len(c.data)) for c in chunks} == {('Pa', 'audio', 20000.0, 1000)}
    assert chunks[0].full_scale == pytest.approx(200.0)  # 10 V / 50 mV/Pa
    index = [c.first_sample_index for c in chunks]
    assert np.all(np.diff(index) == 1000)  # no chunk lost
    np.testing.assert_allclose(np.diff([_stamp(c) for c in chunks]), 0.05, atol=1e-6)
    vib = vibration.wait_for(5)[-1]
    assert vib.unit == 'm/s^2'
    assert vib.full_scale == pytest.approx(980.665, rel=1e-6)  # 10 V / (100 mV/g)

    # squeal at 3.9 bar / 50 rpm: a loud tone near 3.4 kHz in the calibrated microphone signal
    squeal = [c for c in audio.wait_for(lambda m: _stamp(m[-1]) > start + 4.0, timeout=30.0) if _stamp(c) > start + 2.5]
    pa = np.concatenate([np.asarray(c.data, dtype=np.float64) for c in squeal])
    f, pxx = signal.welch(pa, fs=20000.0, nperseg=4096)
    band = (f > 1000) & (f < 9000)
    assert 3250.0 < f[band][np.argmax(pxx[band])] < 3550.0
    assert 20 * np.log10(np.sqrt(np.mean(pa**2)) / 20e-6) > 85.0  # dB SPL
    # the plant's ground truth agrees: a squeal of its 5ND disc mode, during the hold
    name = 'bench_drivers: plant (ground truth)'

    def held_truth(arrays: list[Any]) -> list[Any]:
        return [st for a in arrays if _stamp(a) > start + 2.5 for st in a.status if st.name == name]

    truth = held_truth(
        diag.wait_for(lambda m: any(st.message.startswith('squeal') for st in held_truth(m)), timeout=20.0)
    )[-1]
    assert 'disc 5ND' in _value(truth, 'tones')
    # rates, on simulated time: 20 chunks/s, CAN frames at their DBC cycle times, operating point at 20 Hz
    can = (('pressure', 100.0), ('speed', 50.0), ('temperature', 10.0))

    def can_ok(m: list[Any]) -> bool:
        # one report may catch a scheduling stall of the paced plant longer than the 10-cycle staleness limit
        # (33 ms of wall time at 3x real time for pressure); a broken stream never reports OK
        return all((st := _status(m, f'can_driver: {n}')) is not None and st.level == b'\x00' for n, _ in can)

    msgs = diag.wait_for(lambda m: _status(m, 'daq_driver: audio') is not None and can_ok(m), timeout=10.0)
    assert float(_value(_status(msgs, 'daq_driver: audio'), 'rate_chunks_per_s')) == pytest.approx(20.0, abs=1.0)
    for name, rate in can:
        status = _status(msgs, f'can_driver: {name}')
        assert float(_value(status, 'rate_frames_per_s')) == pytest.approx(rate, rel=0.05)
        # no frame ever lost (rolling counters), malformed or out of range
        assert [_value(status, f'{k}_total') for k in ('dropped', 'malformed', 'out_of_range')] == ['0', '0', '0']
    window = [o for o in ops.messages if start + 1.0 < _stamp(o) <= start + 4.0]
    assert len(window) / 3.0 == pytest.approx(20.0, abs=2.0)
    assert float(_value(truth, 'pressure_bar')) == pytest.approx(3.9, abs=0.05)


def test_injected_faults_are_reported_once_and_counted(ros, nodes, tmp_path: Path) -> None:
    """Unknown/short/out-of-range CAN frames, lost frames, NaN, clipping, lost chunks and a dead sensor."""
    from diagnostic_msgs.msg import DiagnosticArray

    from brake_bench_msgs.msg import OperatingPoint

    faults = [
        'unknown_frame@1.0',
        'unknown_frame@1.1',
        'malformed_frame@1.2',
        'pressure_out_of_range@1.4',
        'drop_can_frame@1.5',
        'nan_audio@1.6',
        'clip_audio@1.8',
        'drop_chunk@2.0',
        'mute_temperature@2.5',
    ]
    proc = nodes.start(MODULE, 'bench_drivers', params_file=_params(tmp_path, sim={'inject_faults': faults}))
    diag = ros.subscribe('/diagnostics', DiagnosticArray)
    ops = ros.subscribe('/bench/operating_point', OperatingPoint)

    def settled(msgs: list[Any]) -> bool:
        temp = _status(msgs, 'can_driver: temperature')
        audio = _status(msgs, 'daq_driver: audio')
        return (
            temp is not None
            and temp.level == b'\x02'
            and audio is not None
            and int(_value(audio, 'dropped_total')) >= 1
            and int(_value(audio, 'clipped_total')) > 0
        )

    msgs = diag.wait_for(settled, timeout=60.0)
    bus = _status(msgs, 'can_driver: bus')
    assert int(_value(bus, 'unknown_frames_total')) == 2
    assert int(_value(bus, 'malformed_frames_total')) == 1
    assert int(_value(_status(msgs, 'can_driver: pressure'), 'out_of_range_total')) == 1
    assert int(_value(_status(msgs, 'can_driver: speed'), 'dropped_total')) == 1
    audio = _status(msgs, 'daq_driver: audio')
    assert int(_value(audio, 'nan_total')) == 10
    assert int(_value(audio, 'dropped_total')) == 1
    assert int(_value(_status(msgs, 'daq_driver: vibration'), 'nan_total')) == 0
    assert 'stale' in _status(msgs, 'can_driver: temperature').message
    assert ops.wait_for(lambda m: m[-1].stale, timeout=10.0)[-1].stale
    # the out-of-range 20 bar reading never entered the data
    assert all(o.pressure_bar < 16.0 for o in ops.messages)
    assert proc.popen.poll() is None  # never crashed
    log = proc.log_text()
    assert log.count('unknown_frame on 0x7F0') == 1  # reported once, then counted
    assert 'LINE_PRESSURE' in log
    assert '20 bar outside the sensor range' in log


def test_without_clock_the_bench_runs_on_wall_time(ros, nodes, tmp_path: Path) -> None:
    """publish_clock false: real time, stamps on the wall clock, inputs fresh (not stale)."""
    import time

    from brake_bench_msgs.msg import OperatingPoint, SignalChunk

    ops = ros.subscribe('/bench/operating_point', OperatingPoint)
    audio = ros.subscribe('/bench/audio', SignalChunk)
    nodes.start(MODULE, 'bench_drivers', params_file=_params(tmp_path, sim={'publish_clock': False}))
    msgs = ops.wait_for(25, timeout=30.0)
    now = time.time()
    assert abs(_stamp(msgs[-1]) - now) < 1.0
    assert not any(o.stale for o in msgs[5:])
    chunk = audio.wait_for(1, timeout=10.0)[-1]
    assert abs(_stamp(chunk) - time.time()) < 1.5
