"""The thesis's test procedure (Fig. 5.1) as a state machine over a test matrix; pure, time passed in."""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import IntEnum

from bench_config.matrix import MatrixStep, TestMatrix
from brake_bench.errors import BenchError


class Phase(IntEnum):
    """Controller states; the values are BenchStatus.STATE_* ."""

    IDLE = 0
    SETTLING_SPEED = 1
    APPLYING = 2
    HOLDING = 3
    RAMPING = 4
    RELEASING = 5
    COOLING = 6
    DONE = 7
    STOPPED = 8
    FAULT = 9


_PHASE_TEXT = {
    Phase.SETTLING_SPEED: 'settling speed',
    Phase.APPLYING: 'applying pressure',
    Phase.HOLDING: 'holding pressure, watching for squeal',
    Phase.RAMPING: 'following the pressure ramp, watching for squeal',
    Phase.RELEASING: 'releasing pressure',
}

ACTIVE_PHASES = frozenset(
    {Phase.SETTLING_SPEED, Phase.APPLYING, Phase.HOLDING, Phase.RAMPING, Phase.RELEASING, Phase.COOLING}
)


@dataclass(frozen=True)
class Measurement:
    """The bench's measured operating point; NaN when not (yet) known."""

    pressure_bar: float
    speed_rpm: float
    disc_temperature_c: float


@dataclass(frozen=True)
class Setpoints:
    """Actuator setpoints to send to the drivers."""

    pressure_bar: float
    speed_rpm: float


SAFE = Setpoints(pressure_bar=0.0, speed_rpm=0.0)


@dataclass(frozen=True)
class StepRecord:
    """What happened in one finished step, for the run's metadata."""

    step_index: int
    speed_rpm: float
    pressure_bar: float
    start_s: float
    end_s: float
    disc_temperature_after_c: float  # read after release (Fig. 5.1) [degC]
    cooled_s: float  # time spent cooling down before the next step [s]


class Sequencer:
    """Runs a TestMatrix step by step: settle speed, apply and hold (or ramp) pressure, release, cool down.

    Call update() periodically with the time and the measurement; it returns the setpoints to command.
    stop() and fault() end the run safely (pressure released, motor stopped) and are always accepted.
    """

    def __init__(self, matrix: TestMatrix, run_id: str) -> None:
        if not matrix.steps:
            msg = f'matrix {matrix.name!r} has no steps'
            raise BenchError(msg)
        self.matrix = matrix
        self.run_id = run_id
        self.phase = Phase.IDLE
        self.step_index = 0
        self.message = ''
        self.records: list[StepRecord] = []
        self._phase_start_s = math.nan
        self._step_start_s = math.nan
        self._settled_since_s = math.nan
        self._release_from_bar = 0.0
        self._temperature_after_c = math.nan
        self._cool_start_s = math.nan
        self._setpoints = SAFE

    # ----------------------------------------------------------------- queries
    @property
    def active(self) -> bool:
        """Whether a run is in progress (a second start must be refused)."""
        return self.phase in ACTIVE_PHASES

    @property
    def step(self) -> MatrixStep:
        """The current step (the last one once done)."""
        return self.matrix.steps[min(self.step_index, len(self.matrix.steps) - 1)]

    @property
    def setpoints(self) -> Setpoints:
        """The setpoints of the latest update."""
        return self._setpoints

    def progress(self, now_s: float) -> float:
        """Share of the matrix done [0..1]: finished steps plus the fraction of the current step's hold or ramp."""
        n = len(self.matrix.steps)
        if self.phase == Phase.DONE:
            return 1.0
        fraction = 0.0
        step = self.step
        if self.phase in {Phase.HOLDING, Phase.RAMPING}:
            length = step.ramp.duration_s if step.ramp is not None else step.timing.hold_s
            fraction = 0.2 + 0.7 * min(1.0, (now_s - self._phase_start_s) / length) if length > 0 else 0.9
        elif self.phase == Phase.APPLYING:
            fraction = 0.1
        elif self.phase in {Phase.RELEASING, Phase.COOLING}:
            fraction = 0.95
        return min(1.0, (self.step_index + fraction) / n)

    # ----------------------------------------------------------------- commands
    def start(self, now_s: float) -> Setpoints:
        """Begin the first step."""
        if self.active:
            msg = f'run {self.run_id!r} is already active ({self.phase.name})'
            raise BenchError(msg)
        self.records.clear()
        self.step_index = 0
        self._begin_step(now_s)
        return self._setpoints

    def stop(self, now_s: float, reason: str) -> Setpoints:
        """Stop by request: release pressure and stop the motor."""
        if self.active:
            self._end(now_s, Phase.STOPPED, f'stopped: {reason}' if reason else 'stopped by request')
        return self._setpoints

    def fault(self, now_s: float, reason: str) -> Setpoints:
        """Stop because an interlock tripped; reason says which."""
        if self.active:
            self._end(now_s, Phase.FAULT, f'interlock: {reason}')
        return self._setpoints

    def update(self, now_s: float, m: Measurement) -> Setpoints:
        """Advance the state machine to now_s given the measurement; returns the setpoints to command."""
        if not self.active:
            return self._setpoints
        step, t = self.step, self.step.timing
        elapsed = now_s - self._phase_start_s

        if self.phase == Phase.SETTLING_SPEED:
            if math.isfinite(m.speed_rpm) and abs(m.speed_rpm - step.speed_rpm) <= t.settle_tolerance_rpm:
                if math.isnan(self._settled_since_s):
                    self._settled_since_s = now_s
                if now_s - self._settled_since_s >= t.settle_time_s:
                    self._enter(now_s, Phase.RAMPING if step.is_ramp else Phase.APPLYING)
            else:
                self._settled_since_s = math.nan
                if elapsed > t.settle_timeout_s:
                    return self.fault(
                        now_s,
                        f'speed did not settle at {step.speed_rpm:g} rpm '
                        f'within {t.settle_timeout_s:g} s (measured {m.speed_rpm:.1f} rpm)',
                    )
            self._setpoints = Setpoints(0.0, step.speed_rpm)

        if self.phase == Phase.APPLYING:
            elapsed = now_s - self._phase_start_s
            ramp_s = step.pressure_bar / t.apply_rate_bar_per_s
            command = min(step.pressure_bar, t.apply_rate_bar_per_s * elapsed)
            self._setpoints = Setpoints(command, step.speed_rpm)
            if command >= step.pressure_bar and abs(m.pressure_bar - step.pressure_bar) <= t.pressure_tolerance_bar:
                self._enter(now_s, Phase.HOLDING)
            elif elapsed > ramp_s + t.apply_timeout_s:
                return self.fault(
                    now_s,
                    f'pressure did not reach {step.pressure_bar:g} bar within '
                    f'{t.apply_timeout_s:g} s of the ramp (measured {m.pressure_bar:.2f} bar)',
                )

        if self.phase == Phase.HOLDING:
            self._setpoints = Setpoints(step.pressure_bar, step.speed_rpm)
            if now_s - self._phase_start_s >= t.hold_s:
                self._begin_release(now_s)

        if self.phase == Phase.RAMPING:
            assert step.ramp is not None
            ramp_t = now_s - self._phase_start_s
            self._setpoints = Setpoints(step.ramp.pressure_at(ramp_t), step.speed_rpm)
            if ramp_t >= step.ramp.duration_s:
                self._begin_release(now_s)

        if self.phase == Phase.RELEASING:
            elapsed = now_s - self._phase_start_s
            command = max(0.0, self._release_from_bar - t.release_rate_bar_per_s * elapsed)
            self._setpoints = Setpoints(command, step.speed_rpm)
            if command <= 0.0 and m.pressure_bar <= t.released_below_bar:
                # Fig. 5.1: after each test, squeal or not, read the disc temperature.
                self._temperature_after_c = m.disc_temperature_c
                if math.isfinite(m.disc_temperature_c) and m.disc_temperature_c > t.cool_below_c:
                    self._enter(now_s, Phase.COOLING)
                    self._cool_start_s = now_s
                    self.message = (
                        f'{step.describe()}: cooling from {m.disc_temperature_c:.1f} degC '
                        f'to below {t.cool_below_c:g} degC'
                    )
                else:
                    self._finish_step(now_s, cooled_s=0.0)
            elif elapsed > self._release_from_bar / t.release_rate_bar_per_s + t.release_timeout_s:
                return self.fault(
                    now_s,
                    f'pressure not released below {t.released_below_bar:g} bar within '
                    f'{t.release_timeout_s:g} s (measured {m.pressure_bar:.2f} bar)',
                )

        if self.phase == Phase.COOLING:
            self._setpoints = Setpoints(0.0, step.speed_rpm)
            if math.isfinite(m.disc_temperature_c) and m.disc_temperature_c <= t.cool_below_c:
                self._finish_step(now_s, cooled_s=now_s - self._cool_start_s)
            elif now_s - self._phase_start_s > t.cool_timeout_s:
                return self.fault(
                    now_s,
                    f'disc did not cool below {t.cool_below_c:g} degC within '
                    f'{t.cool_timeout_s:g} s (measured {m.disc_temperature_c:.1f} degC)',
                )
        return self._setpoints

    # ----------------------------------------------------------------- transitions
    def _enter(self, now_s: float, phase: Phase) -> None:
        self.phase = phase
        self._phase_start_s = now_s
        if phase in _PHASE_TEXT:
            self.message = f'{self.step.describe()}: {_PHASE_TEXT[phase]}'

    def _begin_step(self, now_s: float) -> None:
        self._step_start_s = now_s
        self._settled_since_s = math.nan
        self._enter(now_s, Phase.SETTLING_SPEED)
        self._setpoints = Setpoints(0.0, self.step.speed_rpm)

    def _begin_release(self, now_s: float) -> None:
        self._release_from_bar = self._setpoints.pressure_bar
        self._enter(now_s, Phase.RELEASING)

    def _finish_step(self, now_s: float, cooled_s: float) -> None:
        step = self.step
        self.records.append(
            StepRecord(
                step_index=step.index,
                speed_rpm=step.speed_rpm,
                pressure_bar=step.pressure_bar,
                start_s=self._step_start_s,
                end_s=now_s,
                disc_temperature_after_c=self._temperature_after_c,
                cooled_s=cooled_s,
            )
        )
        if self.step_index + 1 >= len(self.matrix.steps):
            self._end(now_s, Phase.DONE, f'matrix {self.matrix.name!r} done: {len(self.matrix.steps)} steps')
            return
        self.step_index += 1
        self._begin_step(now_s)

    def _end(self, now_s: float, phase: Phase, message: str) -> None:
        self._enter(now_s, phase)
        self.message = message
        self._setpoints = SAFE
