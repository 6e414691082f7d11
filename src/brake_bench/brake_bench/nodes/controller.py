"""bench_controller: runs test matrices (thesis Fig. 5.1) through the drivers' setpoints, with interlocks.

Thin node over brake_bench.controller. Step timing and sensor staleness follow the node clock (sim time when
use_sim_time), so the simulated bench runs a matrix faster than real time and a plant that lags behind on a busy
machine is not mistaken for a dead sensor. The update loop runs on the steady wall clock, and with sim time a
watchdog trips when /clock stops advancing (a simulator that died), so every interlock still fires.

Matrices are named, never given as paths: found in the allowed folders only (`matrix_dirs`), read size-bounded and
checked against the step and bench-time bounds before anything is expanded. The limits are the bench's one set
(config/limits.yaml), the same the drivers enforce on every setpoint. The drivers' command reports on /diagnostics
show every accepted command and its caller: one the controller did not send faults an active run at once and is
warned about outside a run. On exit (`close()`, run by run_node) the controller sends 0 bar / 0 rpm and waits
until the drivers report the pressure released; the exit code says whether that was confirmed.
"""

from __future__ import annotations

import sys
import time
import uuid
from pathlib import Path
from typing import Any

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from sensor_msgs.msg import FluidPressure, Temperature

from bench_config.limits import BenchLimits, load_limits
from bench_config.matrix import TestMatrix, load_matrix
from bench_config.paths import config_path
from bench_config.units import PA_PER_BAR
from brake_bench.controller.commands import CommandWatch
from brake_bench.controller.interlocks import InterlockLimits, Interlocks
from brake_bench.controller.sequencer import SAFE, Measurement, Phase, Sequencer, Setpoints
from brake_bench.controller.settings import ControllerSettings
from brake_bench.controller.squeals import is_microphone_squeal
from brake_bench.errors import BenchError
from brake_bench_msgs.msg import BenchStatus, OperatingPoint, SquealEvent
from brake_bench_msgs.srv import GetBenchStatus, SetSetpoints, StartRun, StopRun
from brake_bench_ros import QOS_EVENTS, QOS_STATE, Topics, run_node
from brake_bench_ros.commands import CommandReport, read_command_report
from brake_bench_ros.parameters import declare_settings

SETPOINT_SERVICE = Topics.SET_SETPOINTS
RELEASE_NOT_CONFIRMED = 3
"""Exit code of a controller that could not confirm the release of the brake on exit."""
DIAGNOSTICS_PERIOD_S = 1.0
STARVED_TICK_S = 0.25
"""A tick this long (or three periods) after the previous one finds its inputs still queued: it defers the check [s]."""


class BenchController(Node):
    """Services /bench/start_run, /bench/stop_run, /bench/get_status; publishes /bench/status."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__('bench_controller', **kwargs)
        s = declare_settings(self, ControllerSettings)
        self.settings = s
        self.matrix_dirs = [Path(d) if d else config_path('matrices') for d in s.matrix_dirs or ('',)]
        self.bounds = s.bounds()
        self.bench_limits: BenchLimits = load_limits()
        self.limits = InterlockLimits(
            stale_pressure_s=s.stale_pressure_s,
            stale_speed_s=s.stale_speed_s,
            stale_temperature_s=s.stale_temperature_s,
            max_pressure_bar=self.bench_limits.max_pressure_bar,
            max_speed_rpm=self.bench_limits.max_speed_rpm,
            max_temperature_c=self.bench_limits.max_temperature_c,
        )
        self.shutdown_release_timeout_s = s.shutdown_release_timeout_s
        self.commands = CommandWatch(self.get_fully_qualified_name())
        self._commands_message = 'no foreign command seen'
        self._commands_level = DiagnosticStatus.OK
        self._pressure_arrivals = 0
        self._commanded_anything = False
        self.watch_diagnostics = s.watch_diagnostics
        self.ignore_diagnostics = s.ignore_diagnostics
        self.setpoint_timeout_s = s.setpoint_timeout_s
        self.setpoint_refresh_s = s.setpoint_refresh_s
        self.trip_on_stale_flag = s.trip_on_stale_flag
        self.clock_stale_s = s.clock_stale_s
        self.use_sim_time = bool(self.get_parameter('use_sim_time').value)
        self._clock_seen = -1.0
        self._clock_seen_wall = time.monotonic()
        self._last_tick_wall = time.monotonic()
        self.interlocks = Interlocks(self.limits)
        self.sequencer: Sequencer | None = None
        self._idle_message = 'idle: no run started'
        self._last_status_key: tuple[Any, ...] = ()
        self._last_status_wall = 0.0
        self._squeal_onsets = 0
        self._squeal_step: tuple[str, int] = ('', -1)

        # Setpoint delivery: one call in flight at a time, the latest wanted value sent next.
        self._wanted = SAFE
        self._sent: Setpoints | None = None
        self._sent_wall = 0.0
        self._sent_confirmed: Setpoints | None = None
        self._in_flight_since: float | None = None

        self.create_subscription(FluidPressure, Topics.PRESSURE, self._on_pressure, QOS_EVENTS)
        self.create_subscription(OperatingPoint, Topics.OPERATING_POINT, self._on_operating_point, QOS_EVENTS)
        self.create_subscription(Temperature, Topics.DISC_TEMPERATURE, self._on_temperature, QOS_EVENTS)
        self.create_subscription(DiagnosticArray, Topics.DIAGNOSTICS, self._on_diagnostics, QOS_EVENTS)
        self.create_subscription(SquealEvent, Topics.EVENTS, self._on_squeal, QOS_EVENTS)
        self.status_pub = self.create_publisher(BenchStatus, Topics.STATUS, QOS_STATE)
        self.diag_pub = self.create_publisher(DiagnosticArray, Topics.DIAGNOSTICS, QOS_EVENTS)
        self.setpoint_client = self.create_client(SetSetpoints, SETPOINT_SERVICE)
        self.create_service(StartRun, Topics.START_RUN, self._on_start)
        self.create_service(StopRun, Topics.STOP_RUN, self._on_stop)
        self.create_service(GetBenchStatus, Topics.GET_STATUS, self._on_get_status)
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(1.0 / s.update_rate_hz, self._tick, clock=steady)
        self._starved_after_s = max(STARVED_TICK_S, 3.0 / s.update_rate_hz)
        self.create_timer(DIAGNOSTICS_PERIOD_S, self._publish_diagnostics, clock=steady)
        self.status_period_s = 1.0 / s.status_rate_hz
        self.get_logger().info(
            f'bench controller ready: matrices in {", ".join(map(str, self.matrix_dirs))} (at most '
            f'{self.bounds.max_steps} applications, {self.bounds.max_bench_time_s / 3600:g} h, '
            f'{self.bounds.max_file_bytes} bytes); limits {self.limits.max_pressure_bar:g} bar, '
            f'{self.limits.max_speed_rpm:g} rpm, {self.limits.max_temperature_c:g} degC; stale after '
            f'{self.limits.stale_pressure_s:g}/{self.limits.stale_speed_s:g}/{self.limits.stale_temperature_s:g} s'
        )

    # ----------------------------------------------------------------- inputs
    def _on_pressure(self, msg: FluidPressure) -> None:
        self.interlocks.note_pressure(self._now_s(), msg.fluid_pressure / PA_PER_BAR)
        self._pressure_arrivals += 1

    def _on_operating_point(self, msg: OperatingPoint) -> None:
        self.interlocks.note_speed(self._now_s(), msg.speed_rpm)
        if self.trip_on_stale_flag:
            self.interlocks.note_driver_stale(msg.stale, 'the drivers flag /bench/operating_point stale')

    def _on_temperature(self, msg: Temperature) -> None:
        self.interlocks.note_temperature(self._now_s(), msg.temperature)

    def _on_diagnostics(self, msg: DiagnosticArray) -> None:
        for status in msg.status:
            name = status.name
            report = read_command_report(status)
            if report is not None:
                self._check_command(name, report)
                continue
            if any(name.startswith(p) for p in self.ignore_diagnostics if p):
                continue
            if any(name.startswith(p) for p in self.watch_diagnostics):
                level = status.level if isinstance(status.level, int) else int.from_bytes(status.level, 'little')
                self.interlocks.note_diagnostic(name, level, status.message)

    def _on_squeal(self, msg: SquealEvent) -> None:
        seq = self.sequencer
        if seq is None or not seq.active or msg.state != SquealEvent.STATE_ONSET or not is_microphone_squeal(msg):
            return
        key = (seq.run_id, seq.step_index)
        if key != self._squeal_step:
            self._squeal_step, self._squeal_onsets = key, 0
        self._squeal_onsets += 1

    # ----------------------------------------------------------------- loop
    def _now_s(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    def _tick(self) -> None:
        seq = self.sequencer
        wall = time.monotonic()
        clock_now = self._now_s()
        if clock_now != self._clock_seen:
            self._clock_seen, self._clock_seen_wall = clock_now, wall
        # After this process was held off the CPU, the executor runs this timer before the messages that queued
        # meanwhile: judge the inputs one tick later, once they are read, not as stale.
        starved = wall - self._last_tick_wall > self._starved_after_s
        self._last_tick_wall = wall
        if seq is not None and seq.active and not starved:
            reason = self.interlocks.check(clock_now)
            stopped_s = wall - self._clock_seen_wall
            if not reason and self.use_sim_time and stopped_s > self.clock_stale_s:
                reason = (
                    f'sim clock stopped: /clock has not advanced for {stopped_s:.2f} s '
                    f'(limit {self.clock_stale_s:g} s; simulated bench down?)'
                )
            if reason:
                self._trip(reason)
            else:
                m = Measurement(self.interlocks.pressure_bar, self.interlocks.speed_rpm, self.interlocks.temperature_c)
                before = (seq.phase, seq.step_index)
                self._wanted = seq.update(self._now_s(), m)
                if (seq.phase, seq.step_index) != before:
                    self._log_progress(seq)
        self._deliver_setpoints(wall)
        self._publish_status(wall)

    def _check_command(self, driver: str, report: CommandReport) -> None:
        """Fault an active run on a command the controller did not send; outside a run, warn and report it."""
        foreign = self.commands.check(driver, report)
        if foreign is None:
            return
        text = foreign.describe()
        seq = self.sequencer
        if seq is not None and seq.active and not foreign.refused:
            self._set_commands_status(DiagnosticStatus.ERROR, f'run {seq.run_id} faulted: {text}')
            self._trip(text)
        else:
            where = f'during run {seq.run_id}' if seq is not None and seq.active else 'outside a run'
            self.get_logger().warning(f'{where}: {text}')
            self._set_commands_status(DiagnosticStatus.WARN, f'{where}: {text}')

    def _set_commands_status(self, level: int, message: str) -> None:
        self._commands_level, self._commands_message = level, message
        self._publish_diagnostics()

    def _publish_diagnostics(self) -> None:
        status = DiagnosticStatus(
            level=self._commands_level,
            name=f'{self.get_name()}: commands',
            message=self._commands_message,
            hardware_id='bench controller',
        )
        last = self.commands.last_foreign
        if last is not None:
            status.values = [KeyValue(key='foreign_driver', value=last.driver), *last.report.to_values()]
        array = DiagnosticArray(status=[status])
        array.header.stamp = self.get_clock().now().to_msg()
        self.diag_pub.publish(array)

    def on_callback_error(self, where: str, exc: Exception) -> None:
        """Called by the callback guard: an internal error during a run faults it (the actuators go safe)."""
        seq = self.sequencer
        if seq is not None and seq.active:
            self._trip(f'internal error in {where}: {type(exc).__name__}')

    def _trip(self, reason: str) -> None:
        seq = self.sequencer
        assert seq is not None
        self._wanted = seq.fault(self._now_s(), reason)
        self.get_logger().error(f'run {seq.run_id}: {seq.message}; safe setpoints (0 bar, 0 rpm) requested')
        self._deliver_setpoints(time.monotonic(), force=True)
        self._publish_status(time.monotonic(), force=True)

    def _log_progress(self, seq: Sequencer) -> None:
        if seq.phase == Phase.DONE:
            self.get_logger().info(f'run {seq.run_id}: {seq.message}')
        elif seq.phase in {Phase.FAULT, Phase.STOPPED}:
            self.get_logger().warning(f'run {seq.run_id}: {seq.message}')
        else:
            self.get_logger().info(f'run {seq.run_id} [{100 * seq.progress(self._now_s()):.0f} %] {seq.message}')

    def _deliver_setpoints(self, wall: float, force: bool = False) -> None:
        """Send the wanted setpoints when they changed (or periodically), one call in flight at a time."""
        if self._in_flight_since is not None:
            if wall - self._in_flight_since < self.setpoint_timeout_s:
                return
            self.get_logger().error(f'{SETPOINT_SERVICE} did not answer within {self.setpoint_timeout_s:g} s')
            self._in_flight_since = None
        due = self._sent != self._wanted or wall - self._sent_wall >= self.setpoint_refresh_s
        if not (due or force):
            return
        if self.sequencer is None and self._sent is None and self._wanted == SAFE:
            return  # nothing commanded yet: leave the bench alone until a run starts
        if not self.setpoint_client.service_is_ready():
            seq = self.sequencer
            if seq is not None and seq.active:
                self._trip(f'{SETPOINT_SERVICE} is not available (drivers down?)')
            return
        sent = self._wanted
        request = self._request(sent)
        self._in_flight_since = wall
        future = self.setpoint_client.call_async(request)
        future.add_done_callback(lambda f, sent=sent: self._on_setpoint_reply(f, sent))

    def _on_setpoint_reply(self, future: Any, sent: Setpoints) -> None:
        self._in_flight_since = None
        self._sent, self._sent_wall = sent, time.monotonic()
        try:
            reply = future.result()
        except Exception as exc:  # a failed call is a fault during a run
            reply = SetSetpoints.Response(accepted=False, reason=f'call failed: {exc}')
        if reply is not None and reply.accepted and sent == SAFE and self._sent_confirmed != SAFE:
            self.get_logger().info('drivers accepted the safe setpoints (0 bar, 0 rpm)')
        if reply is not None:
            self._sent_confirmed = sent if reply.accepted else None
        if reply is not None and not reply.accepted:
            self.get_logger().error(
                f'drivers refused setpoints {sent.pressure_bar:.2f} bar, {sent.speed_rpm:.1f} rpm: {reply.reason}'
            )
            seq = self.sequencer
            if seq is not None and seq.active:
                self._trip(
                    f'drivers refused setpoints ({sent.pressure_bar:.2f} bar, {sent.speed_rpm:.1f} rpm): {reply.reason}'
                )

    def _request(self, setpoints: Setpoints) -> SetSetpoints.Request:
        """A setpoint request signed with this node's name; remembered, so its report is known as ours."""
        self.commands.note_sent(setpoints)
        self._commanded_anything = True
        return SetSetpoints.Request(
            pressure_bar=float(setpoints.pressure_bar),
            speed_rpm=float(setpoints.speed_rpm),
            caller=self.commands.caller,
        )

    # ----------------------------------------------------------------- status
    def status(self) -> BenchStatus:
        """The current BenchStatus."""
        msg = BenchStatus()
        msg.header.stamp = self.get_clock().now().to_msg()
        seq = self.sequencer
        if seq is None:
            msg.state, msg.state_name, msg.message = Phase.IDLE.value, Phase.IDLE.name, self._idle_message
            return msg
        msg.state = seq.phase.value
        msg.state_name = seq.phase.name
        msg.matrix_name = seq.matrix.name
        msg.run_id = seq.run_id
        msg.step_index = seq.step_index
        msg.step_count = len(seq.matrix.steps)
        msg.progress = float(seq.progress(self._now_s()))
        msg.pressure_setpoint_bar = float(seq.setpoints.pressure_bar)
        msg.speed_setpoint_rpm = float(seq.setpoints.speed_rpm)
        text = seq.message
        if seq.active and self._squeal_step == (seq.run_id, seq.step_index) and self._squeal_onsets:
            text += f' ({self._squeal_onsets} squeal onset{"s" if self._squeal_onsets > 1 else ""} in this step)'
        msg.message = text
        return msg

    def _publish_status(self, wall: float, force: bool = False) -> None:
        msg = self.status()
        key = (
            msg.state,
            msg.run_id,
            msg.step_index,
            msg.message,
            round(msg.pressure_setpoint_bar, 2),
            round(msg.speed_setpoint_rpm, 1),
        )
        if force or key != self._last_status_key or wall - self._last_status_wall >= self.status_period_s:
            self.status_pub.publish(msg)
            self._last_status_key, self._last_status_wall = key, wall

    # ----------------------------------------------------------------- services
    def _on_start(self, request: StartRun.Request, response: StartRun.Response) -> StartRun.Response:
        seq = self.sequencer
        if seq is not None and seq.active:
            response.accepted = False
            response.reason = (
                f'run {seq.run_id!r} of matrix {seq.matrix.name!r} is active '
                f'({seq.phase.name}, step {seq.step_index}); stop it first'
            )
            return response
        try:
            matrix = load_matrix(request.matrix, self.matrix_dirs, self.bounds)
            self._check_limits(matrix)
        except BenchError as exc:
            response.accepted, response.reason = False, str(exc)
            self.get_logger().warning(f'start_run refused: {exc}')
            return response
        reason = self.interlocks.check(self._now_s())
        if reason:
            response.accepted, response.reason = False, f'bench not ready: {reason}'
            return response
        if not self.setpoint_client.service_is_ready():
            response.accepted, response.reason = False, f'bench not ready: {SETPOINT_SERVICE} is not available'
            return response
        run_id = request.run_id.strip() or time.strftime('run_%Y%m%d_%H%M%S_') + uuid.uuid4().hex[:6]
        self.sequencer = Sequencer(matrix, run_id)
        self._squeal_step, self._squeal_onsets = ('', -1), 0
        self._wanted = self.sequencer.start(self._now_s())
        self.get_logger().info(
            f'run {run_id}: matrix {matrix.name!r} ({len(matrix.steps)} steps, at least '
            f'{matrix.nominal_duration_s():.0f} s of bench time) from {matrix.source}'
        )
        self._log_progress(self.sequencer)
        self._deliver_setpoints(time.monotonic(), force=True)
        self._publish_status(time.monotonic(), force=True)
        response.accepted, response.reason, response.run_id = True, '', run_id
        return response

    def _check_limits(self, matrix: TestMatrix) -> None:
        for step in matrix.steps:
            if step.pressure_bar > self.limits.max_pressure_bar:
                msg = (
                    f'{matrix.source}: {step.field("pressure_bar")} {step.pressure_bar:g} bar exceeds the '
                    f'over-pressure limit {self.limits.max_pressure_bar:g} bar'
                )
                raise BenchError(msg)
            if step.speed_rpm > self.limits.max_speed_rpm:
                msg = (
                    f'{matrix.source}: {step.field("speed_rpm")} {step.speed_rpm:g} rpm exceeds the '
                    f'over-speed limit {self.limits.max_speed_rpm:g} rpm'
                )
                raise BenchError(msg)
            if step.disc_temperature_c is not None:
                msg = (
                    f'{matrix.source}: {step.field("disc_temperature_c")} {step.disc_temperature_c:g} degC: '
                    'this controller cannot condition the disc to a temperature (a simulated campaign can)'
                )
                raise BenchError(msg)
            if step.timing.cool_below_c >= self.limits.max_temperature_c:
                msg = (
                    f'{matrix.source}: {step.field("cool_below_c")} {step.timing.cool_below_c:g} degC is not '
                    f'below the over-temperature limit {self.limits.max_temperature_c:g} degC'
                )
                raise BenchError(msg)

    def _on_stop(self, request: StopRun.Request, response: StopRun.Response) -> StopRun.Response:
        seq = self.sequencer
        response.accepted = True
        if seq is not None and seq.active:
            self._wanted = seq.stop(self._now_s(), request.reason[:200])
            self.get_logger().warning(f'run {seq.run_id}: {seq.message}; safe setpoints (0 bar, 0 rpm) requested')
            response.reason = f'run {seq.run_id!r} stopped at step {seq.step_index}'
        else:
            self._wanted = SAFE
            response.reason = 'no run active; safe setpoints (0 bar, 0 rpm) requested'
        self._deliver_setpoints(time.monotonic(), force=True)
        self._publish_status(time.monotonic(), force=True)
        return response

    def _on_get_status(
        self, _request: GetBenchStatus.Request, response: GetBenchStatus.Response
    ) -> GetBenchStatus.Response:
        response.status = self.status()
        return response

    def close(self) -> int:
        """On exit: stop any run, send 0 bar / 0 rpm and wait until the drivers report the pressure released.

        Returns 0 when the release was confirmed (or nothing was ever commanded and no drivers are up), else
        RELEASE_NOT_CONFIRMED; each outcome is logged as what was confirmed, not what was meant.
        """
        seq = self.sequencer
        if seq is not None and seq.active:
            self._wanted = seq.stop(self._now_s(), 'controller shutting down')
        self._wanted = SAFE
        threshold = self.bench_limits.released_below_bar
        log = self.get_logger()
        if not self.setpoint_client.wait_for_service(timeout_sec=0.5):
            if not self._commanded_anything:
                log.info('shutting down: no drivers up and nothing commanded; nothing to release')
                return 0
            log.error(f'shutting down: release NOT confirmed: {SETPOINT_SERVICE} is not available (drivers down?)')
            return RELEASE_NOT_CONFIRMED
        deadline = time.monotonic() + self.shutdown_release_timeout_s
        future = self.setpoint_client.call_async(self._request(SAFE))
        executor = self.executor
        while not future.done() and time.monotonic() < deadline and executor is not None:
            executor.spin_once(timeout_sec=0.05)
        reply = future.result() if future.done() else None
        if reply is None or not reply.accepted:
            why = 'no answer' if reply is None else f'refused: {reply.reason}'
            log.error(f'shutting down: release NOT confirmed: the drivers did not accept 0 bar, 0 rpm ({why})')
            return RELEASE_NOT_CONFIRMED
        arrivals = self._pressure_arrivals
        while time.monotonic() < deadline and executor is not None:
            fresh = self._pressure_arrivals > arrivals
            if fresh and self.interlocks.pressure_bar <= threshold:
                log.info(
                    f'shutting down: release confirmed: the drivers report {self.interlocks.pressure_bar:.3f} bar '
                    f'(released below {threshold:g} bar), speed setpoint 0 rpm accepted'
                )
                return 0
            executor.spin_once(timeout_sec=0.05)
        log.error(
            f'shutting down: release NOT confirmed within {self.shutdown_release_timeout_s:g} s: last pressure '
            f'reported {self.interlocks.pressure_bar:.3f} bar (released below {threshold:g} bar)'
        )
        return RELEASE_NOT_CONFIRMED


def main(args: list[str] | None = None) -> int:
    """Run the bench controller until SIGINT/SIGTERM, then leave the bench safe and say whether that was confirmed."""
    return run_node(BenchController, args, name='bench_controller')


if __name__ == '__main__':
    sys.exit(main())
