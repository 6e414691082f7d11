"""The CAN sensor inputs: latest decoded values, frame-counter continuity, range and staleness checks."""

from __future__ import annotations

import math
from dataclasses import dataclass

from brake_bench_drivers.codec import COUNTER_MODULO, BenchCodec, Quantity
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
        """Track the three sensor quantities; stale after stale_cycles frame cycle times without a frame."""
        self.codec = codec
        self.values: dict[Quantity, float] = {}
        self.stamps: dict[Quantity, float] = {}
        self.health: dict[Quantity, StreamHealth] = {}
        self.ranges = {q: codec.signal_range(q) for q in Quantity}
        for q in Quantity:
            cycle = codec.cycle_time_s(q)
            self.health[q] = StreamHealth(
                q.value, stale_after_s=stale_cycles * cycle, expected_rate_hz=1.0 / cycle, unit='frames'
            )
        self.bus_health = StreamHealth('bus', stale_after_s=math.inf, unit='frames')
        self.log = FaultLog()
        self._counters: dict[Quantity, int] = {}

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
            frame = self.codec.decode(arbitration_id, data)
        except DriverError as exc:
            return [self._fault('malformed', f'0x{arbitration_id:03X}', str(exc), self.bus_health)]
        if frame.is_setpoint:
            return []  # our own setpoints echoed by another node on the bus
        q = frame.quantity
        health = self.health[q]
        faults = []
        previous = self._counters.get(q)
        if previous is not None:
            lost = (frame.counter - previous - 1) % COUNTER_MODULO
            if lost:
                health.fault('dropped', lost)
                detail = f'{lost} {q.value} frame(s) lost (counter {previous} -> {frame.counter})'
                faults.append(Fault('dropped', q.value, detail, self.log.record('dropped', q.value, detail)))
        self._counters[q] = frame.counter
        span = self.ranges[q]
        if not (math.isfinite(frame.value) and span.minimum <= frame.value <= span.maximum):
            detail = (
                f'{q.value} = {frame.value:g} {frame.unit} outside the sensor range '
                f'[{span.minimum:g}, {span.maximum:g}] {span.unit}; value not used'
            )
            faults.append(self._fault('out_of_range', q.value, detail, health))
            return faults
        self.values[q] = frame.value
        self.stamps[q] = timestamp_s
        health.received(timestamp_s)
        health.last_value = f'{frame.value:.3f} {frame.unit}'
        return faults

    def stale(self, now_s: float) -> bool:
        """Whether any quantity is missing or older than its staleness limit."""
        return any(self.health[q].is_stale(now_s) for q in Quantity)
