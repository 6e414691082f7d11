"""The controller node over real DDS, against a small simulated plant served from the test process."""

from __future__ import annotations

import re
import signal
import threading
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
import yaml
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from sensor_msgs.msg import FluidPressure, Temperature

from brake_bench_msgs.msg import BenchStatus, OperatingPoint
from brake_bench_msgs.srv import GetBenchStatus, SetSetpoints, StartRun, StopRun
from brake_bench_ros.testing import Collector, wait_until

pytestmark = pytest.mark.dds

SENSORS = {
    '/bench/pressure': FluidPressure,
    '/bench/operating_point': OperatingPoint,
    '/bench/disc_temperature': Temperature,
}


class MiniPlant:
    """Serves /bench/set_setpoints and publishes pressure, speed and temperature at 50 Hz from first-order lags."""

    def __init__(self, ros) -> None:
        self.ros = ros
        self.target = (0.0, 0.0)
        self.pressure_bar = 0.0
        self.speed_rpm = 0.0
        self.temperature_c = 30.0
        self.pressure_offset_bar = 0.0  # fault injection: a pressure that runs away
        self.publish_pressure = True  # fault injection: a frozen pressure sensor
        self.calls: list[tuple[float, float, float]] = []
        self._stop = threading.Event()
        self.srv = ros.node.create_service(SetSetpoints, '/bench/set_setpoints', self._on_setpoints)
        self._thread = threading.Thread(target=self._loop, daemon=True)
        self._thread.start()

    def _on_setpoints(self, req: SetSetpoints.Request, res: SetSetpoints.Response) -> SetSetpoints.Response:
        self.calls.append((time.monotonic(), req.pressure_bar, req.speed_rpm))
        self.target = (req.pressure_bar, req.speed_rpm)
        res.accepted = True
        return res

    def _loop(self) -> None:
        dt = 0.02
        while not self._stop.is_set():
            p, v = self.target
            self.pressure_bar += (p - self.pressure_bar) * 0.5
            self.speed_rpm += (v - self.speed_rpm) * 0.3
            if self.publish_pressure:
                self.ros.publish(
                    '/bench/pressure',
                    FluidPressure(fluid_pressure=(self.pressure_bar + self.pressure_offset_bar) * 1e5),
                )
            self.ros.publish(
                '/bench/operating_point',
                OperatingPoint(
                    pressure_bar=self.pressure_bar, speed_rpm=self.speed_rpm, disc_temperature_c=self.temperature_c
                ),
            )
            self.ros.publish('/bench/disc_temperature', Temperature(temperature=self.temperature_c))
            time.sleep(dt)  # the plant's 50 Hz sensor rate

    def close(self) -> None:
        """Stop publishing and serving."""
        self._stop.set()
        self._thread.join()
        self.ros.node.destroy_service(self.srv)


@pytest.fixture
def plant(ros) -> Iterator[MiniPlant]:
    p = MiniPlant(ros)
    yield p
    p.close()


def _matrix(tmp_path: Path, **defaults: float) -> str:
    """Write quick.yaml into the controller's matrix folder (tmp_path); returns its name."""
    path = tmp_path / 'quick.yaml'
    path.write_text(
        yaml.safe_dump(
            {
                'name': 'quick',
                'defaults': {
                    'settle_time_s': 0.2,
                    'hold_s': 0.6,
                    'apply_rate_bar_per_s': 20.0,
                    'release_rate_bar_per_s': 20.0,
                    'cool_below_c': 60.0,
                    **defaults,
                },
                'steps': [{'speed_rpm': 80, 'pressure_bar': 2.0}, {'speed_rpm': 45, 'pressure_bar': 4.0}],
            }
        )
    )
    return 'quick'


@pytest.fixture
def controller(nodes, ros, plant, tmp_path: Path):
    params = {'stale_pressure_s': 0.3, 'matrix_dirs': [str(tmp_path)]}
    proc = nodes.start('brake_bench.nodes.controller', 'bench_controller', params=params)
    ros.wait_for_service('/bench/start_run', StartRun, timeout=30)
    for topic, msg_type in SENSORS.items():
        ros.wait_publisher_matched(topic, msg_type, timeout=30)
    # Sensor data flows to the controller now; two status messages later (4 Hz) its ticks have taken some in.
    ros.subscribe('/bench/status', BenchStatus).wait_for(2, timeout=30)
    return proc


def _start(ros, matrix: str, run_id: str = '') -> StartRun.Response:
    return ros.call('/bench/start_run', StartRun, StartRun.Request(matrix=matrix, run_id=run_id))


def _final(status: Collector, states: set[int], timeout: float = 30.0) -> BenchStatus:
    msgs = status.wait_for(lambda ms: any(m.state in states for m in ms), timeout=timeout)
    return next(m for m in msgs if m.state in states)


def test_matrix_runs_to_done_and_reports_progress(ros, controller, plant, tmp_path: Path) -> None:
    """A two-step matrix goes through every phase of both steps to DONE; setpoints end safe."""
    status = ros.subscribe('/bench/status', BenchStatus)
    reply = _start(ros, _matrix(tmp_path), run_id='t1')
    assert reply.accepted, reply.reason
    assert reply.run_id == 't1'
    done = _final(status, {BenchStatus.STATE_DONE, BenchStatus.STATE_FAULT})
    assert done.state == BenchStatus.STATE_DONE, done.message
    assert done.progress == 1.0
    seen = [(m.step_index, m.state_name) for m in status.messages if m.run_id == 't1']
    for step in (0, 1):
        names = [n for s, n in seen if s == step]
        for phase in ('SETTLING_SPEED', 'APPLYING', 'HOLDING', 'RELEASING'):
            assert phase in names, (step, names)
    progress = [m.progress for m in status.messages if m.run_id == 't1']
    assert progress == sorted(progress)
    wait_until(lambda: plant.target == (0.0, 0.0), 10.0, 'the safe setpoints at the plant')
    assert max(p for _, p, _ in plant.calls) == pytest.approx(4.0)
    reply = ros.call('/bench/get_status', GetBenchStatus, GetBenchStatus.Request())
    assert reply.status.state == BenchStatus.STATE_DONE


def test_second_start_refused_stop_always_accepted(ros, controller, plant, tmp_path: Path) -> None:
    """While a run is active a second start is refused naming the run; stop releases and stops the motor."""
    name = _matrix(tmp_path, hold_s=30.0)
    assert _start(ros, name, run_id='a').accepted
    second = _start(ros, name, run_id='b')
    assert not second.accepted
    assert "run 'a'" in second.reason and 'active' in second.reason
    reply = ros.call('/bench/stop_run', StopRun, StopRun.Request(reason='operator'))
    assert reply.accepted
    wait_until(lambda: plant.target == (0.0, 0.0), 10.0, 'the safe setpoints at the plant')
    got = ros.call('/bench/get_status', GetBenchStatus, GetBenchStatus.Request()).status
    assert got.state == BenchStatus.STATE_STOPPED
    assert got.message == 'stopped: operator'
    again = ros.call('/bench/stop_run', StopRun, StopRun.Request(reason='again'))
    assert again.accepted


@pytest.mark.parametrize(
    ('content', 'needle'),
    [
        (
            {'name': 'x', 'steps': [{'speed_rpm': 45, 'pressure_bar': 9.0}]},
            'steps[0].pressure_bar 9 bar exceeds the over-pressure limit 8 bar',
        ),
        (
            {'name': 'x', 'steps': [{'speed_rpm': 45, 'pressure_bar': -1.0}]},
            'steps[0].pressure_bar must be > 0, got -1',
        ),
        ({'name': 'x', 'steps': [{'speed_rpm': 500, 'pressure_bar': 4.0}]}, 'exceeds the over-speed limit 400 rpm'),
        (  # named as written in the file: the repeats and the grid before it do not shift the step's number
            {
                'name': 'x',
                'grid': {'pressures_bar': [4.0], 'speeds_rpm': [45, 60]},
                'steps': [{'speed_rpm': 45, 'pressure_bar': 4.0, 'repeats': 3}, {'speed_rpm': 45, 'pressure_bar': 9.0}],
            },
            'steps[1].pressure_bar 9 bar exceeds the over-pressure limit 8 bar',
        ),
        (
            {'name': 'x', 'repeats': 2, 'grid': {'pressures_bar': [4.0, 9.0], 'speeds_rpm': [45, 60]}},
            'grid.pressures_bar[1] (grid point 9 bar, 60 rpm) 9 bar exceeds the over-pressure limit 8 bar',
        ),
    ],
)
def test_bad_matrix_refused_and_nothing_changes(
    ros, controller, plant, tmp_path: Path, content: dict, needle: str
) -> None:
    """A matrix that is invalid or beyond the limits is refused with the field and value; the state stays."""
    before = ros.call('/bench/get_status', GetBenchStatus, GetBenchStatus.Request()).status
    path = tmp_path / 'bad.yaml'
    path.write_text(yaml.safe_dump(content))
    reply = _start(ros, 'bad')
    assert not reply.accepted
    assert needle in reply.reason
    after = ros.call('/bench/get_status', GetBenchStatus, GetBenchStatus.Request()).status
    assert (after.state, after.run_id) == (before.state, before.run_id)
    unknown = _start(ros, 'no_such_matrix')
    assert not unknown.accepted and "matrix 'no_such_matrix' not found" in unknown.reason


def _fault_after(ros, plant, tmp_path: Path, inject) -> BenchStatus:
    status = ros.subscribe('/bench/status', BenchStatus)
    assert _start(ros, _matrix(tmp_path, hold_s=30.0), run_id='f').accepted
    status.wait_for(lambda ms: any(m.state == BenchStatus.STATE_HOLDING for m in ms), timeout=30)
    inject()
    fault = _final(status, {BenchStatus.STATE_FAULT, BenchStatus.STATE_DONE, BenchStatus.STATE_STOPPED})
    assert fault.state == BenchStatus.STATE_FAULT
    assert fault.pressure_setpoint_bar == 0.0 and fault.speed_setpoint_rpm == 0.0
    wait_until(lambda: plant.target == (0.0, 0.0), 10.0, 'the safe setpoints at the plant')
    return fault


def test_frozen_pressure_sensor_trips_stale_interlock(ros, controller, plant, tmp_path: Path) -> None:
    """No pressure message for longer than the limit faults the run safely, saying which input and how old."""

    def freeze() -> None:
        plant.publish_pressure = False

    fault = _fault_after(ros, plant, tmp_path, freeze)
    match = re.search(r'stale pressure: no message for ([0-9.]+) s \(limit 0.3 s', fault.message)
    assert match, fault.message
    assert float(match.group(1)) < 1.0


def test_over_pressure_trips(ros, controller, plant, tmp_path: Path) -> None:
    """A measured pressure above the limit faults the run and names the value and limit."""

    def runaway() -> None:
        plant.pressure_offset_bar = 7.0

    fault = _fault_after(ros, plant, tmp_path, runaway)
    assert re.search(r'interlock: over-pressure: [0-9.]+ bar > limit 8 bar', fault.message), fault.message


def test_driver_error_diagnostic_trips(ros, controller, plant, tmp_path: Path) -> None:
    """An ERROR diagnostic from a driver faults the run with the status name and message."""

    def error() -> None:
        ros.publish(
            '/diagnostics',
            DiagnosticArray(
                status=[DiagnosticStatus(level=DiagnosticStatus.ERROR, name='bench_drivers: can', message='bus off')]
            ),
        )

    fault = _fault_after(ros, plant, tmp_path, error)
    assert 'driver error: bench_drivers: can: bus off' in fault.message


def test_sigint_during_a_run_leaves_the_bench_safe(ros, controller, plant, tmp_path: Path) -> None:
    """A controller stopped by SIGINT mid-run sends pressure 0 and speed 0 before it exits."""
    status = ros.subscribe('/bench/status', BenchStatus)
    assert _start(ros, _matrix(tmp_path, hold_s=30.0), run_id='s').accepted
    status.wait_for(lambda ms: any(m.state == BenchStatus.STATE_HOLDING for m in ms), timeout=30)
    assert plant.target[0] > 0.0
    controller.signal(signal.SIGINT)
    assert controller.popen.wait(timeout=20) == 0
    assert plant.target == (0.0, 0.0)


def test_hostile_matrix_requests_are_refused_and_the_controller_lives(ros, controller, plant, tmp_path: Path) -> None:
    """Huge names, paths, ~, .., binary files, leaky YAML and a 10^6-step grid: each refused, nothing echoed."""
    secret = 'api_token_value_4f9a'
    outside = tmp_path.parent / f'{tmp_path.name}_outside.yaml'
    outside.write_text(f'api_token: {secret}\nname: x\nsteps: [{{speed_rpm: 45, pressure_bar: 2}}]\n')
    (tmp_path / 'binary.yaml').write_bytes(b'name: x\n\xff\xfe' + secret.encode())
    (tmp_path / 'leaky.yaml').write_text(f'api_token: {secret}\nname: x\nsteps: [{{speed_rpm: 45, pressure_bar: 2}}]\n')
    (tmp_path / 'broken.yaml').write_text(f'password: {secret}\nname: [x\n')
    (tmp_path / 'million.yaml').write_text(
        yaml.safe_dump({'name': 'm', 'grid': {'pressures_bar': [1.0] * 1000, 'speeds_rpm': list(range(1000))}})
    )
    (tmp_path / 'warm.yaml').write_text(
        yaml.safe_dump({'name': 'w', 'steps': [{'speed_rpm': 45, 'pressure_bar': 2, 'disc_temperature_c': 90}]})
    )
    cases = {
        'x' * 5000: 'is not a matrix name',
        str(outside): 'is not a matrix name',
        '/proc/self/status': 'is not a matrix name',
        '../' + outside.stem: 'is not a matrix name',
        '~/.bashrc': 'is not a matrix name',
        '': 'is not a matrix name',
        'binary': 'binary.yaml: not UTF-8 text',
        'leaky': "unknown key(s) 'api_token'",
        'broken': 'broken.yaml: not valid YAML at line 3',
        'million': '= 1000000 brake applications, more than the bound 5000',
        'warm': 'cannot condition the disc to a temperature',
    }
    for name, needle in cases.items():
        reply = _start(ros, name)
        assert not reply.accepted, name[:40]
        assert needle in reply.reason, (name[:40], reply.reason)
        assert secret not in reply.reason and 'VmRSS' not in reply.reason
        assert len(reply.reason) < 600
        status = ros.call('/bench/get_status', GetBenchStatus, GetBenchStatus.Request()).status
        assert status.state == BenchStatus.STATE_IDLE
    assert controller.popen.poll() is None
    assert not plant.calls  # nothing was ever commanded
