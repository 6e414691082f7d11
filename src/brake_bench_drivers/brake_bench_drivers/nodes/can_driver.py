"""CAN driver node: decodes pressure, speed and disc temperature frames, serves /bench/set_setpoints."""

from __future__ import annotations

import os
import sys
import threading
from collections.abc import Sequence
from pathlib import Path

import can
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rclpy.node import Node
from rclpy.time import Time
from sensor_msgs.msg import FluidPressure, Temperature
from std_msgs.msg import UInt32

from bench_config import config_path
from bench_config.limits import load_limits
from bench_config.units import PA_PER_BAR
from brake_bench_drivers.backends.can import CanBackendKind, CanLogPlayer, open_bus
from brake_bench_drivers.can_inputs import CanInputs
from brake_bench_drivers.codec import BenchCodec, Quantity
from brake_bench_drivers.diagnostics import Level, Report
from brake_bench_drivers.errors import DriverError
from brake_bench_drivers.nodes.ros_diagnostics import diagnostic_array
from brake_bench_drivers.nodes.threads import name_os_thread
from brake_bench_drivers.setpoints import SetpointLimits, Setpoints
from brake_bench_drivers.settings import CanDriverSettings
from brake_bench_msgs.msg import OperatingPoint
from brake_bench_msgs.srv import SetSetpoints
from brake_bench_ros import QOS_EVENTS, Topics, run_node
from brake_bench_ros.commands import REPORT_SUFFIX, UNNAMED_CALLER, CommandReport
from brake_bench_ros.parameters import declare_settings

RELEASE_FRAMES = 3  # setpoint frame pairs of 0 bar, 0 rpm sent on close, so the ECU sees the release


def default_dbc_path() -> Path:
    """config/can/bench.dbc of the workspace."""
    return config_path('can', 'bench.dbc')


class _Listener(can.Listener):
    """Hands received frames to the driver; never lets an exception kill the Notifier thread."""

    def __init__(self, driver: CanDriver) -> None:
        self._driver = driver
        self._named = False

    def on_message_received(self, msg: can.Message) -> None:
        if not self._named:
            name_os_thread('can-rx')
            self._named = True
        self._driver.on_frame(msg)

    def on_error(self, exc: Exception) -> None:
        self._driver.on_bus_error(exc)


class CanDriver(Node):
    """The bench's CAN node: sensor frames in (decoded by the DBC), setpoint frames out."""

    def __init__(
        self,
        name: str = 'can_driver',
        *,
        bus: can.BusABC | None = None,
        cli_args: Sequence[str] | None = None,
        use_global_arguments: bool = True,
    ) -> None:
        """Open the configured bus (or use the given one, as in simulation) and start publishing."""
        super().__init__(
            name, cli_args=list(cli_args) if cli_args is not None else None, use_global_arguments=use_global_arguments
        )
        s = declare_settings(self, CanDriverSettings)
        self.settings = s
        self.frame_id = s.frame_id
        self.hardware_id = s.hardware_id
        bench_limits = load_limits()  # the bench's one set of interlock limits, the same the controller reads
        self.limits = SetpointLimits(
            pressure_max_bar=bench_limits.max_pressure_bar, speed_max_rpm=bench_limits.max_speed_rpm
        )
        self.codec = (
            BenchCodec(s.can_map, s.dbc_path or None) if s.can_map else BenchCodec(s.dbc_path or default_dbc_path())
        )
        dbc_setpoint = {q: self.codec.signal_range(q, setpoint=True) for q in (Quantity.PRESSURE, Quantity.SPEED)}
        if (
            self.limits.pressure_max_bar > dbc_setpoint[Quantity.PRESSURE].maximum
            or self.limits.speed_max_rpm > dbc_setpoint[Quantity.SPEED].maximum
        ):
            msg = f'setpoint limits {self.limits} exceed the DBC setpoint ranges {dbc_setpoint}'
            raise DriverError(msg)
        self.inputs = CanInputs(self.codec, s.stale_cycles)
        self._lock = threading.Lock()
        self.setpoints = Setpoints(0.0, 0.0)
        self.last_command = CommandReport(0.0, 0.0, 'none (released at start)', 0, 0)
        self._setpoint_counter = 0
        self._send_errors = 0
        self._player: CanLogPlayer | None = None
        self._own_bus = bus is None
        self._closed = False
        self.newest_frame_s: float | None = None  # newest frame time processed (the plant's lag watch)
        self._last_emit_s: float | None = None
        self._published_stamps: dict[Quantity, float] = {}
        try:
            kind = CanBackendKind(s.backend)
        except ValueError as exc:
            msg = f'backend = {s.backend!r} is unknown (known: {", ".join(k.value for k in CanBackendKind)})'
            raise DriverError(msg) from exc
        if bus is None:
            if kind is CanBackendKind.SIM:
                msg = 'backend = sim needs the simulated bench in this process: run bench_drivers'
                raise DriverError(msg)
            if kind is CanBackendKind.REPLAY:
                channel = f'brake_bench_replay_{os.getpid()}'
                bus = open_bus('virtual', channel)
                self._player = CanLogPlayer(s.replay_path, open_bus('virtual', channel), realtime=s.replay_realtime)
            else:
                bus = open_bus(s.interface, s.channel, s.bitrate)
        self.bus = bus
        self.get_logger().info(f'CAN on {bus.channel_info}, DBC {self.codec.path}, limits {self.limits}')

        self.pub_op = self.create_publisher(OperatingPoint, Topics.OPERATING_POINT, QOS_EVENTS)
        self.pub_pressure = self.create_publisher(FluidPressure, Topics.PRESSURE, QOS_EVENTS)
        self.pub_temperature = self.create_publisher(Temperature, Topics.DISC_TEMPERATURE, QOS_EVENTS)
        self.pub_diag = self.create_publisher(DiagnosticArray, Topics.DIAGNOSTICS, QOS_EVENTS)
        self.pub_stop = (
            self.create_publisher(UInt32, Topics.STOP_NUMBER, QOS_EVENTS)
            if Quantity.STOP_NUMBER in self.codec.inputs
            else None
        )
        self.create_service(SetSetpoints, Topics.SET_SETPOINTS, self._on_set_setpoints)
        self._publish_period_s = 1.0 / s.publish_rate_hz
        self.create_timer(self._publish_period_s, self._watchdog)
        self.create_timer(s.setpoint_period_s, self._send_setpoints)
        self.create_timer(s.diagnostics_period_s, self._publish_diagnostics)
        self.notifier = can.Notifier(self.bus, [_Listener(self)], timeout=0.1)
        if self._player is not None:
            self._player.start()

    # -- input ----------------------------------------------------------------------------------------
    def on_frame(self, msg: can.Message) -> None:
        """Decode one received frame (Notifier thread); faults are logged once and counted."""
        if msg.is_error_frame:
            detail = f'CAN error frame (id 0x{msg.arbitration_id:X}, data {bytes(msg.data).hex()})'
            self.on_bus_error(RuntimeError(detail))
            return
        if msg.is_remote_frame:
            return
        stamp = float(msg.timestamp)
        with self._lock:
            faults = self.inputs.on_frame(msg.arbitration_id, bytes(msg.data), stamp)
            self.newest_frame_s = stamp if self.newest_frame_s is None else max(self.newest_frame_s, stamp)
            due = self._last_emit_s is None or stamp - self._last_emit_s >= self._publish_period_s - 1e-6
        if due and self.codec.is_known(msg.arbitration_id):
            self._emit(stamp)  # published on frame time: exact rate on simulated time, stamps of the data
        for fault in faults:
            if fault.first:
                self.get_logger().warning(
                    f'{fault.kind} on {fault.where}: {fault.detail} (reported once, counted on /diagnostics)'
                )

    def on_bus_error(self, exc: Exception) -> None:
        """A bus error in the Notifier thread: log once, count, keep running."""
        with self._lock:
            first = self.inputs.log.record('bus_error', 'bus', str(exc))
            self.inputs.bus_health.fault('malformed')
        if first:
            self.get_logger().error(f'CAN bus error: {exc}')

    # -- setpoints ------------------------------------------------------------------------------------
    def _on_set_setpoints(
        self, request: SetSetpoints.Request, response: SetSetpoints.Response
    ) -> SetSetpoints.Response:
        """Accept setpoints within the bench limits from any caller; report every command at once.

        None is coalesced, so a caller that signs with the controller's name is still told apart by its values.
        """
        caller = str(request.caller).strip()[:80] or UNNAMED_CALLER
        requested = Setpoints(float(request.pressure_bar), float(request.speed_rpm))
        last = self.last_command
        try:
            self.limits.check(requested)
        except DriverError as exc:
            response.accepted = False
            response.reason = str(exc)
            self.last_command = CommandReport(
                last.pressure_bar,
                last.speed_rpm,
                last.caller,
                last.accepted_total,
                last.refused_total + 1,
                f'{exc} (from {caller})',
            )
            self.get_logger().warning(f'setpoints from {caller} refused: {exc}')
            self._publish_command_report()
            return response
        with self._lock:
            self.setpoints = requested
        self.last_command = CommandReport(
            requested.pressure_bar,
            requested.speed_rpm,
            caller,
            last.accepted_total + 1,
            last.refused_total,
            last.last_refusal,
        )
        if caller != last.caller:
            self.get_logger().info(f'setpoints now commanded by {caller}: {self.last_command.describe()}')
        self._send_setpoints()
        self._publish_command_report()
        response.accepted = True
        response.reason = ''
        return response

    def command_status(self) -> DiagnosticStatus:
        """The last accepted command and its caller, as the `<node>: setpoints` status."""
        status = DiagnosticStatus()
        status.level = bytes([int(Level.OK)])
        status.name = f'{self.get_name()}{REPORT_SUFFIX}'
        status.message = f'last accepted: {self.last_command.describe()}'
        status.hardware_id = self.hardware_id
        status.values = self.last_command.to_values()
        return status

    def _publish_command_report(self) -> None:
        array = DiagnosticArray()
        array.header.stamp = self.get_clock().now().to_msg()
        array.status = [self.command_status()]
        self.pub_diag.publish(array)

    def _send_setpoints(self) -> None:
        with self._lock:
            setpoints = self.setpoints
            counter = self._setpoint_counter
            self._setpoint_counter += 1
        values = {Quantity.PRESSURE: setpoints.pressure_bar, Quantity.SPEED: setpoints.speed_rpm}
        for frame_id, data in self.codec.encode_setpoints(values, counter):
            try:
                self.bus.send(can.Message(arbitration_id=frame_id, data=data, is_extended_id=False), timeout=0.01)
            except can.CanError as exc:
                with self._lock:
                    self._send_errors += 1
                    first = self.inputs.log.record('send_error', 'bus', str(exc))
                if first:
                    self.get_logger().error(f'cannot send setpoint frame 0x{frame_id:03X}: {exc}')

    # -- output ---------------------------------------------------------------------------------------
    def _now_s(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    def _emit(self, now_s: float) -> None:
        """Publish the operating point (stale flag as of now_s) and the fresh standard messages."""
        with self._lock:
            values = dict(self.inputs.values)
            stamps = dict(self.inputs.stamps)
            stale = self.inputs.stale(now_s)
            self._last_emit_s = now_s
            fresh = {q for q, t in stamps.items() if self._published_stamps.get(q) != t}
            self._published_stamps.update(stamps)
        if not values:
            return
        op = OperatingPoint()
        op.header.stamp = Time(nanoseconds=round(now_s * 1e9)).to_msg()
        op.header.frame_id = self.frame_id
        nan = float('nan')
        op.pressure_bar = values.get(Quantity.PRESSURE, nan)
        op.speed_rpm = values.get(Quantity.SPEED, nan)
        op.disc_temperature_c = values.get(Quantity.TEMPERATURE, nan)
        op.stale = stale
        self.pub_op.publish(op)
        if Quantity.PRESSURE in fresh:
            msg = FluidPressure()
            msg.header.stamp = Time(nanoseconds=round(stamps[Quantity.PRESSURE] * 1e9)).to_msg()
            msg.header.frame_id = self.frame_id
            msg.fluid_pressure = values[Quantity.PRESSURE] * PA_PER_BAR
            msg.variance = 0.0
            self.pub_pressure.publish(msg)
        if self.pub_stop is not None and Quantity.STOP_NUMBER in fresh:
            self.pub_stop.publish(UInt32(data=max(0, round(values[Quantity.STOP_NUMBER]))))
        if Quantity.TEMPERATURE in fresh:
            msg = Temperature()
            msg.header.stamp = Time(nanoseconds=round(stamps[Quantity.TEMPERATURE] * 1e9)).to_msg()
            msg.header.frame_id = self.frame_id
            msg.temperature = values[Quantity.TEMPERATURE]
            msg.variance = 0.75**2  # IR thermometer, +-1.5 degC taken as 2 sigma
            self.pub_temperature.publish(msg)

    def _watchdog(self) -> None:
        """Publish on the clock when frames stopped (dead bus or sensors), so consumers see stale = true."""
        now_s = self._now_s()
        last = self._last_emit_s
        if last is None or now_s - last > 2.0 * self._publish_period_s:
            self._emit(now_s)

    def reports(self) -> list[Report]:
        """Health of the three sensor streams and of the bus."""
        now_s = self._now_s()
        with self._lock:
            reports = [health.report(now_s) for health in self.inputs.health.values()]
            bus = self.inputs.bus_health.report(now_s)
            log = self.inputs.log
            values = dict(bus.values)
            values.update(
                {
                    'unknown_frames_total': str(log.total('unknown_frame')),
                    'malformed_frames_total': str(log.total('malformed')),
                    'bus_errors_total': str(log.total('bus_error')),
                    'send_errors_total': str(self._send_errors),
                    'pressure_setpoint_bar': f'{self.setpoints.pressure_bar:.3f}',
                    'speed_setpoint_rpm': f'{self.setpoints.speed_rpm:.2f}',
                }
            )
        level = Level.WARN if bus.level is Level.WARN else Level.OK
        message = bus.message if bus.level is Level.WARN else 'ok'
        reports.append(Report('bus', level, message, values))
        return reports

    def _publish_diagnostics(self) -> None:
        array = diagnostic_array(self.reports(), self.get_name(), self.hardware_id, self.get_clock().now())
        array.status.append(self.command_status())
        self.pub_diag.publish(array)

    def close(self) -> None:
        """Send release frames (0 bar, 0 rpm), stop the Notifier and the replay, shut an own bus down (idempotent)."""
        if self._closed:
            return
        self._closed = True
        with self._lock:
            self.setpoints = Setpoints(0.0, 0.0)
        for _ in range(RELEASE_FRAMES):
            self._send_setpoints()
        self.get_logger().info(f'release frames sent on close: 0 bar, 0 rpm x {RELEASE_FRAMES}')
        if self._player is not None:
            self._player.stop()
            self._player.bus.shutdown()
        self.notifier.stop(timeout=1.0)
        if self._own_bus:
            self.bus.shutdown()


def main(args: list[str] | None = None) -> int:
    """Run the CAN driver alone (hardware bench or CAN log replay)."""
    return run_node(CanDriver, args, name='can_driver')


if __name__ == '__main__':
    sys.exit(main())
