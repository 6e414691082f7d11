"""The CAN sensor inputs: latest decoded values, frame-counter continuity, range and staleness checks."""

from __future__ import annotations

import math
from dataclasses import dataclass

from brake_bench_drivers.can_map import SENSOR_QUANTITIES
from brake_bench_drivers.codec import NO_COUNTER, BenchCodec, Frame, Quantity
from brake_bench_drivers.diagnostics import FaultLog, StreamHealth
from brake_bench_drivers.errors import DriverError


@dataclass(frozen=True)
class Fault:
    """A bad input: its kind, where it came from and what was wrong; `first` when not seen before here."""

    kind: str
    where: str
    detail: str
    first: bool


class CanInputs:
    """Decoded sensor values of the bench CAN bus with per-quantity health."""

    def __init__(self, codec: BenchCodec, stale_cycles: float = 10.0) -> None:
        """Track every mapped input; stale after its map timeout, else stale_cycles frame cycle times."""
        self.codec = codec
        self.values: dict[Quantity, float] = {}
        self.stamps: dict[Quantity, float] = {}
        self.health: dict[Quantity, StreamHealth] = {}
        self.ranges = {q: codec.signal_range(q) for q in codec.inputs}
        for q in codec.inputs:
            cycle = codec.cycle_time_s(q)
            self.health[q] = StreamHealth(
                q.value, stale_after_s=codec.stale_after_s(q, stale_cycles), expected_rate_hz=1.0 / cycle, unit='frames'
            )
        self.bus_health = StreamHealth('bus', stale_after_s=math.inf, unit='frames')
        self.log = FaultLog()
        self._counters: dict[str, int] = {}

    def _fault(self, kind: str, where: str, detail: str, health: StreamHealth) -> Fault:
        health.fault(kind if kind in StreamHealth.FAULT_KINDS else 'malformed')
        return Fault(kind, where, detail, self.log.record(kind, where, detail))

    def on_frame(self, arbitration_id: int, data: bytes, timestamp_s: float) -> list[Fault]:
        """Take one received frame; return the faults it showed (unknown, malformed, dropped, out of range)."""
        self.bus_health.received(timestamp_s)
        if not self.codec.is_known(arbitration_id):
            detail = f'unknown CAN frame id 0x{arbitration_id:03X} ({len(data)} bytes)'
            self.bus_health.fault('malformed')
            return [
                Fault(
                    'unknown_frame',
                    f'0x{arbitration_id:03X}',
                    detail,
                    self.log.record('unknown_frame', f'0x{arbitration_id:03X}', detail),
                )
            ]
        try:
            frames = self.codec.decode_all(arbitration_id, data)
        except DriverError as exc:
            return [self._fault('malformed', f'0x{arbitration_id:03X}', str(exc), self.bus_health)]
        frames = [f for f in frames if not f.is_setpoint]  # our own setpoints echoed by another node on the bus
        faults: list[Fault] = []
        if frames:
            faults.extend(self._check_counter(frames[0], [self.health[f.quantity] for f in frames]))
        for frame in frames:
            faults.extend(self._take(frame, timestamp_s))
        return faults

    def _check_counter(self, frame: Frame, healths: list[StreamHealth]) -> list[Fault]:
        if frame.counter == NO_COUNTER:
            return []
        previous = self._counters.get(frame.message)
        self._counters[frame.message] = frame.counter
        if previous is None:
            return []
        lost = (frame.counter - previous - 1) % frame.counter_modulo
        if not lost:
            return []
        for health in healths:
            health.fault('dropped', lost)
        where = frame.quantity.value if len(healths) == 1 else frame.message
        detail = f'{lost} {where} frame(s) lost (counter {previous} -> {frame.counter})'
        return [Fault('dropped', where, detail, self.log.record('dropped', where, detail))]

    def _take(self, frame: Frame, timestamp_s: float) -> list[Fault]:
        q = frame.quantity
        health = self.health[q]
        span = self.ranges[q]
        if not (math.isfinite(frame.value) and span.minimum <= frame.value <= span.maximum):
            detail = (
                f'{q.value} = {frame.value:g} {frame.unit} outside the sensor range '
                f'[{span.minimum:g}, {span.maximum:g}] {span.unit}; value not used'
            )
            return [self._fault('out_of_range', q.value, detail, health)]
        self.values[q] = frame.value
        self.stamps[q] = timestamp_s
        health.received(timestamp_s)
        health.last_value = f'{frame.value:.3f} {frame.unit}'
        return []

    def stale(self, now_s: float) -> bool:
        """Whether any quantity is missing or older than its staleness limit."""
        return any(self.health[q].is_stale(now_s) for q in SENSOR_QUANTITIES)
