"""Recordings made from the simulated plant without the graph: its signals written straight into a bench bag.

Tests of the offline side use them for recordings a controller never drove (the user's own procedure):
chunks, pressure and operating point are what the drivers would publish, serialized as the recorder stores them.
"""

from __future__ import annotations

import array
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from rclpy.serialization import serialize_message

from brake_bench.bag import BagWriter
from brake_bench.testing.recordings import stamp
from brake_bench_drivers.calibration import microphone
from brake_bench_drivers.plant import SimulatedBench

T0_S = 1000.0
"""ROS time of the recording's first sample [s]."""
BLOCK_S = 0.05


@dataclass(frozen=True)
class Application:
    """One brake application of the procedure: hold this pressure at this speed, then release."""

    pressure_bar: float
    speed_rpm: float
    hold_s: float = 3.0
    release_s: float = 1.5
    stopped: bool = False
    """With status: the controller reports STOPPED at the end of its hold (an operator's stop)."""


def write_plant_recording(
    path: Path,
    procedure: Sequence[Application],
    *,
    seed: int = 0,
    with_status: bool = False,
    with_stop_number: bool = False,
) -> list[bool]:
    """Run the procedure on a fresh plant and write a bag (microphone chunks, pressure, operating point).

    /bench/status (run 'r1', one step per application) only with_status; the dyno's stop number
    (/bench/stop_number, the plant's application count) only with_stop_number. Returns whether each application
    squealed (the plant's ground truth).
    """
    from sensor_msgs.msg import FluidPressure
    from std_msgs.msg import UInt32

    from brake_bench_msgs.msg import BenchStatus, OperatingPoint, SignalChunk

    bench = SimulatedBench(seed=seed)
    mic = microphone()
    squealed: list[bool] = []
    with BagWriter(path) as bag:
        bag.add_topic('/bench/audio', 'brake_bench_msgs/msg/SignalChunk')
        bag.add_topic('/bench/pressure', 'sensor_msgs/msg/FluidPressure')
        bag.add_topic('/bench/operating_point', 'brake_bench_msgs/msg/OperatingPoint')
        if with_status:
            bag.add_topic('/bench/status', 'brake_bench_msgs/msg/BenchStatus')
        if with_stop_number:
            bag.add_topic('/bench/stop_number', 'std_msgs/msg/UInt32')
        last_ns = 0

        def write(topic: str, t: float, msg: object) -> None:
            nonlocal last_ns
            last_ns = max(last_ns + 1, round(t * 1e9))
            bag.write(topic, last_ns, serialize_message(msg))

        def step(pressure_bar: float, speed_rpm: float, duration_s: float) -> bool:
            bench.set_setpoints(pressure_bar=pressure_bar, speed_rpm=speed_rpm)
            heard = False
            for _ in range(round(duration_s / BLOCK_S)):
                block = bench.step(BLOCK_S)
                t = T0_S + block.start_time_s
                chunk = SignalChunk(
                    channel='audio',
                    unit='Pa',
                    sample_rate_hz=block.sample_rate_hz,
                    first_sample_index=block.first_sample_index,
                    full_scale=float(mic.full_scale),
                )
                stamp(chunk, t)
                chunk.data = array.array('f', mic.to_units(block.audio_v).tobytes())
                write('/bench/audio', t + BLOCK_S, chunk)
                t_end = T0_S + bench.time_s
                fp = FluidPressure(fluid_pressure=bench.read_pressure_bar() * 1e5)
                stamp(fp, t_end)
                write('/bench/pressure', t_end, fp)
                op = OperatingPoint(
                    pressure_bar=bench.read_pressure_bar(),
                    speed_rpm=bench.read_speed_rpm(),
                    disc_temperature_c=bench.read_disc_temperature_c(),
                )
                stamp(op, t_end)
                write('/bench/operating_point', t_end, op)
                if with_stop_number:
                    write('/bench/stop_number', t_end, UInt32(data=bench.application_index))
                heard = heard or bool(block.state.tones)
            return heard

        def status(state: int, name: str, index: int, app: Application) -> None:
            st = BenchStatus(
                state=state,
                state_name=name,
                matrix_name='procedure',
                run_id='r1',
                step_index=index,
                step_count=len(procedure),
                pressure_setpoint_bar=app.pressure_bar,
                speed_setpoint_rpm=app.speed_rpm,
                message='stop requested' if name == 'STOPPED' else '',
            )
            t = T0_S + bench.time_s
            stamp(st, t)
            write('/bench/status', t, st)

        step(0.0, procedure[0].speed_rpm if procedure else 0.0, 1.0)
        for index, app in enumerate(procedure):
            step(0.0, app.speed_rpm, 1.5)
            if with_status:
                status(BenchStatus.STATE_HOLDING, 'HOLDING', index, app)
            squealed.append(step(app.pressure_bar, app.speed_rpm, app.hold_s))
            if with_status and app.stopped:
                status(BenchStatus.STATE_STOPPED, 'STOPPED', index, app)
            elif with_status:
                status(BenchStatus.STATE_RELEASING, 'RELEASING', index, app)
            step(0.0, app.speed_rpm, app.release_s)
            if with_status and not app.stopped:
                status(BenchStatus.STATE_IDLE, 'IDLE', index, app)
    return squealed
