"""Tests of the simulated bench's CAN peer over python-can's virtual bus, with the DBC."""

from __future__ import annotations

import os
from collections.abc import Iterator

import can
import numpy as np
import pytest

from brake_bench_drivers.backends.can import open_bus
from brake_bench_drivers.codec import BenchCodec, Quantity
from brake_bench_drivers.plant import PlantConfig, SimulatedBench
from brake_bench_drivers.plant.can_peer import PlantCanPeer
from brake_bench_drivers.plant.faults import FaultKind, StagedFault
from brake_bench_drivers.plant.runner import SimRunner
from brake_bench_drivers.plant.truth import load_truth


@pytest.fixture
def buses(request: pytest.FixtureRequest) -> Iterator[tuple[can.BusABC, can.BusABC]]:
    """A driver-side and a plant-side bus on one virtual channel, shut down after the test."""
    channel = f'test_{os.getpid()}_{request.node.name}'
    driver = open_bus('virtual', channel)
    plant = open_bus('virtual', channel, preserve_timestamps=True)
    yield driver, plant
    driver.shutdown()
    plant.shutdown()


def _drain(bus: can.BusABC) -> list[can.Message]:
    out = []
    while (m := bus.recv(timeout=0.0)) is not None:
        out.append(m)
    return out


def test_setpoint_frames_drive_the_plant(codec: BenchCodec, buses: tuple[can.BusABC, can.BusABC]) -> None:
    """Setpoint frames sent by the driver side become the plant's setpoints."""
    driver, plant_bus = buses
    bench = SimulatedBench(PlantConfig(), seed=0, truth=load_truth(model='instability_map'))
    peer = PlantCanPeer(bench, codec, plant_bus)
    for q, v in ((Quantity.PRESSURE, 3.8), (Quantity.SPEED, 55.0)):
        frame_id, data = codec.encode(q, v, 0, setpoint=True)
        driver.send(can.Message(arbitration_id=frame_id, data=data, is_extended_id=False))
    assert peer.poll_setpoints() == 2
    assert bench.pressure.setpoint_bar == pytest.approx(3.8)
    assert bench.speed.setpoint_rpm == pytest.approx(55.0)


def test_sensor_frames_at_dbc_cycle_times(codec: BenchCodec, buses: tuple[can.BusABC, can.BusABC]) -> None:
    """Over 1 s of plant time: 100 pressure, 50 speed, 10 temperature frames, stamped with plant time."""
    driver, plant_bus = buses
    bench = SimulatedBench(PlantConfig(), seed=0, truth=load_truth(model='instability_map'))
    peer = PlantCanPeer(bench, codec, plant_bus, time_offset_s=1000.0)
    bench.set_setpoints(speed_rpm=40.0)
    frames = []
    for _ in range(100):
        bench.step(0.01, render=False)
        peer.emit_due()
        frames += _drain(driver)
    decoded = [(codec.decode(m.arbitration_id, bytes(m.data)), m.timestamp) for m in frames]
    counts = {q: sum(1 for f, _ in decoded if f.quantity is q) for q in codec.inputs}
    assert counts == {Quantity.PRESSURE: 101, Quantity.SPEED: 51, Quantity.TEMPERATURE: 11}  # t = 0 ... 1 s
    stamps = [t for f, t in decoded if f.quantity is Quantity.PRESSURE]
    np.testing.assert_allclose(np.diff(stamps), 0.01, atol=1e-9)
    assert stamps[0] == pytest.approx(1000.0)
    speeds = [f.value for f, _ in decoded if f.quantity is Quantity.SPEED]
    assert speeds[-1] == pytest.approx(40.0, abs=1.0)


def test_runner_chunks_and_staged_faults(codec: BenchCodec, buses: tuple[can.BusABC, can.BusABC]) -> None:
    """The runner hands contiguous chunks to the DAQ, drops one when staged, and sends an unknown frame."""
    driver, plant_bus = buses
    bench = SimulatedBench(PlantConfig(), seed=0, truth=load_truth(model='instability_map'))
    peer = PlantCanPeer(bench, codec, plant_bus)
    got: list[tuple[int, np.ndarray]] = []
    runner = SimRunner(
        bench,
        peer,
        lambda i, _t, v: got.append((i, v)),
        chunk_samples=1000,
        faults=[
            StagedFault(FaultKind.DROP_CHUNK, 0.1),
            StagedFault(FaultKind.UNKNOWN_FRAME, 0.2),
            StagedFault(FaultKind.NAN_AUDIO, 0.25),
        ],
    )
    for _ in range(8):
        runner.tick()
    assert [i for i, _ in got] == [0, 1000, 3000, 4000, 5000, 6000, 7000]
    assert all(v.shape == (1000, 2) for _, v in got)
    assert np.isnan(got[4][1][:, 0]).sum() == 10  # the block starting at 0.25 s = sample 5000
    assert any(m.arbitration_id == 0x7F0 for m in _drain(driver))
