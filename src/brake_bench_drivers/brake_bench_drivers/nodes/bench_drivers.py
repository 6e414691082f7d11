"""The simulated bench in one process: CAN driver + DAQ driver + the plant (CAN peer on a virtual bus), /clock."""

from __future__ import annotations

import dataclasses
import math
import os
import sys
import threading
import time
from collections.abc import Sequence

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.clock import ROSClock
from rclpy.node import Node
from rclpy.time import Time
from rclpy.time_source import TimeSource
from rosgraph_msgs.msg import Clock

from brake_bench_drivers.backends.can import open_bus
from brake_bench_drivers.backends.daq_sim import SimDaqBackend
from brake_bench_drivers.calibration import STANDARD_GRAVITY_M_S2
from brake_bench_drivers.channels import sim_volts
from brake_bench_drivers.diagnostics import Level, Report
from brake_bench_drivers.errors import DriverError
from brake_bench_drivers.nodes.can_driver import CanDriver
from brake_bench_drivers.nodes.daq_driver import DaqDriver
from brake_bench_drivers.nodes.ros_diagnostics import diagnostic_array
from brake_bench_drivers.nodes.threads import name_os_thread
from brake_bench_drivers.plant.bench import SimulatedBench
from brake_bench_drivers.plant.can_peer import PlantCanPeer
from brake_bench_drivers.plant.config import PlantConfig, load_plant_config
from brake_bench_drivers.plant.faults import parse_faults
from brake_bench_drivers.plant.runner import SimRunner
from brake_bench_drivers.plant.truth import load_truth
from brake_bench_drivers.settings import SimulationSettings
from brake_bench_ros import QOS_EVENTS, Topics, run_node
from brake_bench_ros.parameters import declare_settings


def node_ros_args(argv: Sequence[str]) -> list[str]:
    """The process's --ros-args without `__node` remaps, so each composed node keeps its own name."""
    out: list[str] = []
    in_ros = False
    args = list(argv)
    i = 0
    while i < len(args):
        arg = args[i]
        if arg == '--ros-args':
            in_ros = True
            out.append(arg)
        elif arg == '--':
            in_ros = False
        elif in_ros and arg in ('-r', '--remap') and i + 1 < len(args):
            if not args[i + 1].startswith(('__node:=', '__name:=')):
                out += [arg, args[i + 1]]
            i += 1
        elif in_ros:
            out.append(arg)
        i += 1
    return out if out else ['--ros-args']


class BenchSimulation(Node):
    """The simulated bench's node: steps the plant, paces it, publishes /clock."""

    def __init__(self, cli_args: Sequence[str], name: str = 'bench_drivers') -> None:
        """Declare the plant's parameters, build the plant and the two drivers around it."""
        super().__init__(name, cli_args=list(cli_args), use_global_arguments=False)
        settings = declare_settings(self, SimulationSettings)
        self.settings = settings
        self.seed = settings.seed
        self.real_time_factor = settings.real_time_factor
        self.publish_clock = settings.publish_clock
        self.clock_period_s = settings.clock_period_s
        self._next_clock_s = 0.0
        plant_path = settings.plant_config
        truth_path = settings.truth_path
        truth_model = settings.truth_model
        initial_temperature_c = settings.initial_temperature_c
        faults = parse_faults(list(settings.inject_faults))
        self.duration_s = settings.duration_s
        self.max_driver_lag_s = settings.max_driver_lag_s
        self.max_driver_wait_s = settings.max_driver_wait_s
        self.driver_wait_s = 0.0
        self.driver_wait_timeouts = 0
        if not self.publish_clock and self.real_time_factor != 1.0:
            self.get_logger().warning('publish_clock is false: running at real time (real_time_factor 1)')
            self.real_time_factor = 1.0

        channel = f'brake_bench_sim_{os.getpid()}'
        self.driver_bus = open_bus('virtual', channel)
        self.plant_bus = open_bus('virtual', channel, preserve_timestamps=True)
        # The composed drivers run on the plant's time: their clocks are set directly from the plant loop
        # (no /clock subscription, no executor callback per tick); /clock is still published for other nodes.
        driver_args = [*cli_args, '-p', 'use_sim_time:=false']
        self.can = CanDriver(bus=self.driver_bus, cli_args=driver_args, use_global_arguments=False)
        # the DAQ node owns the sample rate: the backend gets it once the node has read its parameters
        self.daq_backend = SimDaqBackend(0.0, 2)
        self.daq = DaqDriver(backend=self.daq_backend, cli_args=driver_args, use_global_arguments=False)
        self.daq_backend.sample_rate_hz = self.daq.sample_rate_hz
        self.daq_backend.n_channels = len(self.daq.channels)
        self._drivers_time_source: TimeSource | None = None
        if self.publish_clock:
            self._drivers_time_source = TimeSource()
            for node in (self.can, self.daq):
                clock = node.get_clock()
                if not isinstance(clock, ROSClock):
                    msg = f'{node.get_name()}: clock {clock.clock_type} cannot follow the plant time (needs ROS time)'
                    raise DriverError(msg)
                self._drivers_time_source.attach_clock(clock)
            self._drivers_time_source.ros_time_is_active = True

        config = load_plant_config(plant_path) if plant_path else PlantConfig()
        config = config.with_sample_rate(self.daq.sample_rate_hz)
        if math.isfinite(initial_temperature_c):
            config = dataclasses.replace(
                config, thermal=dataclasses.replace(config.thermal, initial_temperature_c=initial_temperature_c)
            )
        truth = load_truth(truth_path or config.truth_path or None, truth_model or None)
        self.bench = SimulatedBench(config, seed=self.seed, truth=truth)
        self.time_offset_s = float(int(time.time()))
        self._channel_rng = np.random.default_rng(np.random.SeedSequence(self.seed).spawn(4)[3])
        self.peer = PlantCanPeer(self.bench, self.can.codec, self.plant_bus, self.time_offset_s)
        self.runner = SimRunner(
            self.bench,
            self.peer,
            self._push_channels if self.daq.custom_channels else self.daq_backend.push,
            self.daq.chunk_samples,
            time_offset_s=self.time_offset_s,
            faults=faults,
            on_substep=self._publish_clock,
        )
        self.pub_clock = self.create_publisher(Clock, Topics.CLOCK, QOS_EVENTS) if self.publish_clock else None
        self.pub_diag = self.create_publisher(DiagnosticArray, Topics.DIAGNOSTICS, QOS_EVENTS)
        self.create_timer(1.0, self._publish_truth)
        self.get_logger().info(
            f'simulated bench: truth {truth.name}, seed {self.seed}, {self.daq.sample_rate_hz:g} Hz, '
            f'real-time factor {self.real_time_factor:g} (0 = unpaced), /clock {"on" if self.publish_clock else "off"}'
            + (f', faults {[f"{f.kind.value}@{f.time_s:g}" for f in faults]}' if faults else '')
        )
        self._stop = threading.Event()
        self._plant_lock = threading.Lock()
        self.done = threading.Event()
        self._thread = threading.Thread(target=self._loop, name='plant', daemon=True)

    def _push_channels(self, first_sample_index: int, start_time_s: float, volts: np.ndarray) -> None:
        """The plant's two reference sensors heard by the configured channels (N microphones, accelerometers...)."""
        a = self.bench.config.acoustics
        pa = volts[:, 0] / a.microphone_v_per_pa
        ms2 = volts[:, 1] / a.accelerometer_v_per_g * STANDARD_GRAVITY_M_S2
        self.daq_backend.push(
            first_sample_index, start_time_s, sim_volts(self.daq.channels, pa, ms2, self._channel_rng)
        )

    def start(self) -> None:
        """Start the plant loop thread."""
        self._thread.start()

    def _set_time_offset(self, offset_s: float) -> None:
        """Stamp plant time t as offset_s + t everywhere (frames, chunks, /clock)."""
        self.time_offset_s = offset_s
        self.peer.time_offset_s = offset_s
        self.runner.time_offset_s = offset_s

    def _publish_clock(self) -> None:
        """After every CAN cycle: set the drivers' clocks; every clock_period_s: publish /clock."""
        if self.pub_clock is None or self._drivers_time_source is None:
            return
        msg = Clock()
        msg.clock = Time(nanoseconds=round((self.time_offset_s + self.bench.time_s) * 1e9)).to_msg()
        self._drivers_time_source.clock_callback(msg)
        if self.bench.time_s >= self._next_clock_s - 1e-9:
            period = max(self.clock_period_s, 1e-6)
            self._next_clock_s = (math.floor(self.bench.time_s / period + 1e-6) + 1) * period
            self.pub_clock.publish(msg)

    def truth_report(self) -> Report:
        """The plant's ground truth now (true operating point, audible tones, unstable modes) as a status."""
        with self._plant_lock:
            state = self.bench.state
            unstable = self.bench.unstable_modes()
        values = {
            'time_s': f'{state.time_s:.3f}',
            'pressure_bar': f'{state.pressure_bar:.3f}',
            'speed_rpm': f'{state.speed_rpm:.2f}',
            'disc_temperature_c': f'{state.disc_temperature_c:.2f}',
            'application_index': str(state.application_index),
            'truth_model': self.bench.truth.name,
            'seed': str(self.seed),
            'tones': '; '.join(f'{t.frequency_hz:.0f} Hz {t.spl_db:.1f} dB ({t.label})' for t in state.tones),
            'unstable_modes': '; '.join(f'{f:.0f} Hz {g:.1f}/s ({label})' for label, f, g in unstable),
            'daq_queue_overflows': str(self.daq_backend.overflowed_blocks),
            'waited_for_drivers_s': f'{self.driver_wait_s:.2f}',
            'driver_wait_timeouts': str(self.driver_wait_timeouts),
            'faults_staged': ', '.join(f'{f.kind.value}@{f.time_s:g}' for f in self.runner.faults_staged),
        }
        squealing = [t for t in state.tones if t.spl_db >= self.bench.config.squeal.audible_spl_db]
        message = ('squeal: ' + ', '.join(f'{t.frequency_hz:.0f} Hz' for t in squealing)) if squealing else 'quiet'
        level = Level.WARN if self.daq_backend.overflowed_blocks else Level.OK
        return Report('plant (ground truth)', level, message, values)

    def _publish_truth(self) -> None:
        self.pub_diag.publish(
            diagnostic_array(
                [self.truth_report()],
                self.get_name(),
                'simulated bench',
                Time(nanoseconds=round((self.time_offset_s + self.bench.time_s) * 1e9)),
            )
        )

    def _wait_for_drivers(self) -> float:
        """Hold the plant while the drivers lag (a starved CPU): simulated time never outruns its consumers.

        Lag: plant time minus the newest CAN frame time the CAN driver has processed, and DAQ blocks waiting.

        Returns the wall seconds waited (the pacing does not catch them up). Gives up after
        max_driver_wait_s and counts it, so a wedged driver cannot freeze the plant.
        """
        start = time.monotonic()
        while not self._stop.is_set():
            now = self.time_offset_s + self.bench.time_s
            can_lag = 0.0 if self.can.newest_frame_s is None else now - self.can.newest_frame_s
            if can_lag <= self.max_driver_lag_s and self.daq_backend.pending() <= 4:
                break
            if time.monotonic() - start > self.max_driver_wait_s:
                self.driver_wait_timeouts += 1
                break
            time.sleep(0.002)
        waited = time.monotonic() - start
        self.driver_wait_s += waited
        return waited

    def _loop(self) -> None:
        """Plant loop: one DAQ chunk per tick, paced at real_time_factor (0 = as fast as possible)."""
        name_os_thread('plant')
        try:
            self._publish_clock()
            time.sleep(0.5)  # let the drivers' clocks and subscriptions come up
            if not self.publish_clock:  # stamps on the wall clock: anchor plant time to it now
                self._set_time_offset(time.time() - self.bench.time_s)
            wall0 = time.monotonic()
            sim0 = self.bench.time_s
            while not self._stop.is_set() and self.context.ok():
                wall0 += self._wait_for_drivers()
                with self._plant_lock:
                    self.runner.tick()
                if self.duration_s and self.bench.time_s >= self.duration_s:
                    break
                if self.real_time_factor > 0.0:
                    due = wall0 + (self.bench.time_s - sim0) / self.real_time_factor
                    wait = due - time.monotonic()
                    if wait > 0:
                        self._stop.wait(wait)
        except Exception as exc:  # the plant must never die silently (unless the process is shutting down)
            if self.context.ok() and not self._stop.is_set():
                self.get_logger().fatal(f'simulated bench stopped: {exc!r}')
                raise
        finally:
            self.done.set()

    def close(self) -> None:
        """Stop the loop, the drivers and the buses (idempotent)."""
        if self._stop.is_set():
            return
        self._stop.set()
        if self._thread.is_alive():
            self._thread.join(timeout=2.0)
        self.daq.close()
        self.can.close()
        self.driver_bus.shutdown()
        self.plant_bus.shutdown()


def _make() -> list[Node]:
    sim = BenchSimulation(node_ros_args(sys.argv))
    sim.start()
    return [sim, sim.can, sim.daq]


def main(args: list[str] | None = None) -> int:
    """Run the simulated bench with both drivers in this process."""
    return run_node(_make, args, name='bench_drivers')


if __name__ == '__main__':
    sys.exit(main())
