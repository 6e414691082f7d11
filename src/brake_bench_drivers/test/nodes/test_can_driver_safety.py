"""The CAN driver's setpoint service: interlock limits from any caller, the command report, release on close."""

from __future__ import annotations

import os

import can
import pytest

from bench_config.limits import load_limits
from brake_bench_drivers.backends.can import open_bus
from brake_bench_drivers.codec import Quantity
from brake_bench_drivers.nodes.can_driver import RELEASE_FRAMES, CanDriver
from brake_bench_msgs.srv import SetSetpoints
from brake_bench_ros.commands import read_command_report


@pytest.fixture
def driver_and_peer(ros_context: None):
    channel = f'can_safety_{os.getpid()}'
    bus, peer = open_bus('virtual', channel), open_bus('virtual', channel)
    driver = CanDriver(bus=bus, cli_args=['--ros-args', '-p', 'backend:=sim'], use_global_arguments=False)
    yield driver, peer
    driver.close()
    driver.destroy_node()
    bus.shutdown()
    peer.shutdown()


def _set(driver: CanDriver, pressure_bar: float, speed_rpm: float, caller: str) -> SetSetpoints.Response:
    request = SetSetpoints.Request(pressure_bar=pressure_bar, speed_rpm=speed_rpm, caller=caller)
    return driver._on_set_setpoints(request, SetSetpoints.Response())


def test_setpoints_above_the_interlock_limits_are_refused_from_any_caller(driver_and_peer) -> None:
    """The limits are config/limits.yaml's (8 bar, 400 rpm): above them refused, on them accepted, reported."""
    driver, _peer = driver_and_peer
    limits = load_limits()
    assert (driver.limits.pressure_max_bar, driver.limits.speed_max_rpm) == (8.0, 400.0)
    assert (limits.max_pressure_bar, limits.max_speed_rpm) == (8.0, 400.0)
    for caller in ('/bench_controller', 'intruder', ''):
        reply = _set(driver, 9.5, 390.0, caller)
        assert not reply.accepted
        assert reply.reason == 'pressure_bar = 9.5 bar is outside the bench limits [0, 8] bar'
        assert not _set(driver, 4.0, 401.0, caller).accepted
    assert driver.setpoints.pressure_bar == 0.0  # nothing refused reached the actuators
    assert _set(driver, 8.0, 400.0, 'intruder').accepted
    report = read_command_report(driver.command_status())
    assert report is not None
    assert (report.pressure_bar, report.speed_rpm, report.caller) == (8.0, 400.0, 'intruder')
    assert (report.accepted_total, report.refused_total) == (1, 6)
    assert _set(driver, 3.0, 50.0, '').accepted
    report = read_command_report(driver.command_status())
    assert report is not None and report.caller == '(caller not named)'
    assert driver.command_status().name == 'can_driver: setpoints'


def test_close_sends_release_frames(driver_and_peer) -> None:
    """On close the driver sends 0 bar and 0 rpm setpoint frames, whatever was commanded."""
    driver, peer = driver_and_peer
    assert _set(driver, 3.0, 50.0, 'test').accepted
    while peer.recv(timeout=0.0) is not None:  # drop the frames sent so far
        pass
    driver.close()
    frames: list[can.Message] = []
    while (msg := peer.recv(timeout=0.0)) is not None:
        frames.append(msg)
    decoded = [driver.codec.decode(m.arbitration_id, bytes(m.data)) for m in frames]
    setpoints = [(f.quantity, f.value) for f in decoded if f.is_setpoint]
    assert setpoints.count((Quantity.PRESSURE, 0.0)) >= RELEASE_FRAMES
    assert setpoints.count((Quantity.SPEED, 0.0)) >= RELEASE_FRAMES
    assert setpoints[-2:] == [(Quantity.PRESSURE, 0.0), (Quantity.SPEED, 0.0)]
