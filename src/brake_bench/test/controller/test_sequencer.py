"""Tests of the Fig. 5.1 sequencing state machine against a simple first-order plant."""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import pytest

from bench_config.matrix import parse_matrix
from brake_bench.controller.sequencer import SAFE, Measurement, Phase, Sequencer, Setpoints
from brake_bench.errors import BenchError

DT = 0.05


@dataclass
class Plant:
    """First-order lags for speed and pressure; the disc heats while braked and cools otherwise."""

    speed_rpm: float = 0.0
    pressure_bar: float = 0.0
    temperature_c: float = 30.0
    speed_tau_s: float = 0.5
    pressure_tau_s: float = 0.1
    heat_c_per_bar_s: float = 0.0
    cool_per_s: float = 0.05
    ambient_c: float = 25.0

    def step(self, sp: Setpoints, dt: float) -> Measurement:
        """Advance the plant by dt under the setpoints and return what the sensors read."""
        self.speed_rpm += (sp.speed_rpm - self.speed_rpm) * dt / self.speed_tau_s
        self.pressure_bar += (sp.pressure_bar - self.pressure_bar) * min(1.0, dt / self.pressure_tau_s)
        self.temperature_c += self.heat_c_per_bar_s * self.pressure_bar * dt
        self.temperature_c -= (self.temperature_c - self.ambient_c) * self.cool_per_s * dt
        return Measurement(self.pressure_bar, self.speed_rpm, self.temperature_c)


def _run(
    seq: Sequencer, plant: Plant, max_s: float = 600.0, temps: list[float] | None = None
) -> list[tuple[float, Phase, Setpoints]]:
    trace = []
    t = 0.0
    sp = seq.start(t)
    m = Measurement(plant.pressure_bar, plant.speed_rpm, plant.temperature_c)
    while seq.active and t < max_s:
        m = plant.step(sp, DT)
        t += DT
        sp = seq.update(t, m)
        trace.append((t, seq.phase, sp))
        if temps is not None:
            temps.append(m.disc_temperature_c)
    return trace


MATRIX = parse_matrix(
    {
        'name': 'two',
        'defaults': {'hold_s': 2.0, 'settle_time_s': 0.5, 'apply_rate_bar_per_s': 4.0, 'cool_below_c': 40.0},
        'steps': [{'speed_rpm': 80, 'pressure_bar': 4.0}, {'speed_rpm': 45, 'pressure_bar': 3.8}],
    }
)


def test_matrix_runs_to_done_in_fig_5_1_order() -> None:
    """Each step goes settle -> apply -> hold -> release; the run ends DONE with safe setpoints."""
    seq = Sequencer(MATRIX, 'r1')
    trace = _run(seq, Plant())
    assert seq.phase == Phase.DONE
    assert seq.setpoints == SAFE
    assert seq.progress(trace[-1][0]) == 1.0
    phases = [p for _, p, _ in trace]
    collapsed = [p for i, p in enumerate(phases) if i == 0 or phases[i - 1] != p]
    step_cycle = [Phase.SETTLING_SPEED, Phase.APPLYING, Phase.HOLDING, Phase.RELEASING]
    assert collapsed == step_cycle + step_cycle + [Phase.DONE]
    assert [r.step_index for r in seq.records] == [0, 1]


def test_pressure_is_applied_only_after_speed_settled_and_never_overshoots() -> None:
    """No pressure while settling; commanded pressure ramps at the set rate up to the step's level."""
    seq = Sequencer(MATRIX, 'r1')
    trace = _run(seq, Plant())
    for _t, phase, sp in trace:
        if phase == Phase.SETTLING_SPEED:
            assert sp.pressure_bar == 0.0
        assert sp.pressure_bar <= 4.0
    applying = [sp.pressure_bar for _t, phase, sp in trace if phase == Phase.APPLYING]
    steps = [b - a for a, b in itertools.pairwise(applying) if b > a]
    assert max(steps) <= 4.0 * DT + 1e-9


def test_hold_lasts_the_hold_time() -> None:
    """The constant-pressure hold lasts hold_s (to the update period) at the step's pressure and speed."""
    seq = Sequencer(MATRIX, 'r1')
    trace = _run(seq, Plant())
    hold = [(t, sp) for t, phase, sp in trace if phase == Phase.HOLDING]
    first_step = [(t, sp) for t, sp in hold if sp.speed_rpm == 80.0]
    assert first_step[-1][0] - first_step[0][0] == pytest.approx(2.0, abs=2 * DT)
    assert {sp.pressure_bar for _, sp in first_step} == {4.0}


def test_hot_disc_waits_for_cool_down() -> None:
    """When the disc is above the step's limit after release, the run cools down before the next step."""
    plant = Plant(temperature_c=38.0, heat_c_per_bar_s=1.0, cool_per_s=0.1)
    seq = Sequencer(MATRIX, 'r1')
    temps: list[float] = []
    trace = _run(seq, plant, temps=temps)
    assert seq.phase == Phase.DONE
    cooling = [i for i, (_, phase, _) in enumerate(trace) if phase == Phase.COOLING]
    assert cooling, 'expected a cool-down phase'
    first = seq.records[0]
    assert first.disc_temperature_after_c > 40.0
    assert first.cooled_s > 1.0
    # while cooling no pressure is applied, and the next step starts only once the disc is at or below 40 degC
    assert all(trace[i][2].pressure_bar == 0.0 for i in cooling)
    after = cooling[0]
    while trace[after][1] == Phase.COOLING:
        after += 1
    assert trace[after][1] == Phase.SETTLING_SPEED
    assert temps[after] <= 40.0
    assert temps[cooling[-1] - 1] > 40.0


def test_pressure_ramp_follows_profile() -> None:
    """A ramp step commands the profile's pressure at the time since the ramp started."""
    matrix = parse_matrix(
        {
            'name': 'r',
            'defaults': {'settle_time_s': 0.2},
            'steps': [{'speed_rpm': 338, 'ramp': [[0, 0.3], [2, 0.3], [2, 2.0], [6, 4.0], [8, 0]]}],
        }
    )
    seq = Sequencer(matrix, 'r')
    trace = _run(seq, Plant())
    assert seq.phase == Phase.DONE
    ramp = [(t, sp.pressure_bar) for t, phase, sp in trace if phase == Phase.RAMPING]
    t0 = ramp[0][0]
    step = matrix.steps[0].ramp
    assert step is not None
    for t, p in ramp:
        assert p == pytest.approx(step.pressure_at(t - t0))
    assert max(p for _, p in ramp) == pytest.approx(4.0, abs=0.05)
    assert ramp[-1][0] - t0 == pytest.approx(8.0, abs=2 * DT)


def test_speed_that_never_settles_faults() -> None:
    """A motor that cannot reach the speed trips a fault naming the speed and the timeout; setpoints go safe."""
    matrix = parse_matrix(
        {'name': 'f', 'defaults': {'settle_timeout_s': 3.0}, 'steps': [{'speed_rpm': 80, 'pressure_bar': 4}]}
    )
    seq = Sequencer(matrix, 'r')
    seq.start(0.0)
    t = 0.0
    while seq.active:
        t += DT
        seq.update(t, Measurement(0.0, 10.0, 30.0))
    assert seq.phase == Phase.FAULT
    assert 'speed did not settle at 80 rpm within 3 s (measured 10.0 rpm)' in seq.message
    assert seq.setpoints == SAFE
    assert t == pytest.approx(3.0, abs=2 * DT)


def test_pressure_that_never_builds_faults() -> None:
    """A brake that cannot build pressure faults after the ramp plus apply_timeout_s."""
    matrix = parse_matrix(
        {
            'name': 'f',
            'defaults': {'apply_timeout_s': 1.0, 'settle_time_s': 0.0},
            'steps': [{'speed_rpm': 80, 'pressure_bar': 4}],
        }
    )
    seq = Sequencer(matrix, 'r')
    seq.start(0.0)
    t = 0.0
    while seq.active and t < 100:
        t += DT
        seq.update(t, Measurement(0.5, 80.0, 30.0))
    assert seq.phase == Phase.FAULT
    assert 'pressure did not reach 4 bar' in seq.message


def test_stop_and_fault_are_safe_and_second_start_refused() -> None:
    """Stop releases and stops the motor; a second start while active is refused; stop when idle is harmless."""
    seq = Sequencer(MATRIX, 'r')
    assert seq.stop(0.0, 'nothing running') == SAFE
    assert seq.phase == Phase.IDLE
    seq.start(0.0)
    with pytest.raises(BenchError, match="run 'r' is already active"):
        seq.start(0.1)
    seq.update(0.1, Measurement(0.0, 80.0, 30.0))
    assert seq.stop(0.2, 'operator') == SAFE
    assert seq.phase == Phase.STOPPED
    assert seq.message == 'stopped: operator'
    assert not seq.active
    seq.start(1.0)
    assert seq.fault(1.1, 'over-pressure: 9 bar') == SAFE
    assert seq.phase == Phase.FAULT
    assert seq.message == 'interlock: over-pressure: 9 bar'


def test_progress_increases_monotonically() -> None:
    """Progress only grows over a run and stays within [0, 1]."""
    seq = Sequencer(MATRIX, 'r')
    plant = Plant()
    t = 0.0
    sp = seq.start(t)
    last = 0.0
    while seq.active:
        t += DT
        sp = seq.update(t, plant.step(sp, DT))
        prog = seq.progress(t)
        assert last - 1e-12 <= prog <= 1.0
        last = prog
    assert last == 1.0
