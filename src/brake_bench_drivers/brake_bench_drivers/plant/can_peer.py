"""The simulated bench's CAN peer: obeys setpoint frames and sends the sensor frames at their DBC cycle times."""

from __future__ import annotations

import can

from brake_bench_drivers.codec import BenchCodec, Quantity
from brake_bench_drivers.diagnostics import FaultLog
from brake_bench_drivers.errors import DriverError
from brake_bench_drivers.plant.bench import PRESSURE_SENSOR_RANGE_BAR, SimulatedBench


class PlantCanPeer:
    """The bench I/O module of the simulated bench, on a python-can bus (virtual in simulation).

    Sensor frames carry the plant time (offset by time_offset_s) as their timestamp; open the bus with
    preserve_timestamps=True so receivers see it.
    """

    def __init__(self, bench: SimulatedBench, codec: BenchCodec, bus: can.BusABC, time_offset_s: float = 0.0) -> None:
        """Attach the plant to a bus; first frames are due at plant time 0."""
        self.bench = bench
        self.codec = codec
        self.bus = bus
        self.time_offset_s = time_offset_s
        self._cycle = {q: codec.cycle_time_s(q) for q in Quantity}
        self._next_due = dict.fromkeys(Quantity, 0.0)
        self._counter = dict.fromkeys(Quantity, 0)
        self.muted: set[Quantity] = set()  # quantities whose sensor is "unplugged" (fault injection)
        self.log = FaultLog()
        self.sent = 0

    def take_counter(self, quantity: Quantity) -> int:
        """The rolling counter for the next frame of a quantity (and advance it)."""
        counter = self._counter[quantity] % 16
        self._counter[quantity] += 1
        return counter

    def poll_setpoints(self) -> int:
        """Apply every setpoint frame waiting on the bus; return how many were applied."""
        applied = 0
        while (message := self.bus.recv(timeout=0.0)) is not None:
            try:
                frame = self.codec.decode(message.arbitration_id, bytes(message.data))
            except DriverError as exc:
                self.log.record('bad_frame', f'0x{message.arbitration_id:03X}', str(exc))
                continue
            if not frame.is_setpoint:
                continue
            if frame.quantity is Quantity.PRESSURE:
                self.bench.set_setpoints(pressure_bar=frame.value)
            elif frame.quantity is Quantity.SPEED:
                self.bench.set_setpoints(speed_rpm=frame.value)
            applied += 1
        return applied

    def _reading(self, quantity: Quantity) -> float:
        if quantity is Quantity.PRESSURE:
            return min(max(self.bench.read_pressure_bar(), PRESSURE_SENSOR_RANGE_BAR[0]), PRESSURE_SENSOR_RANGE_BAR[1])
        if quantity is Quantity.SPEED:
            return self.bench.read_speed_rpm()
        return self.bench.read_disc_temperature_c()

    def emit_due(self) -> int:
        """Send every sensor frame due up to the plant's current time; return how many were sent."""
        now = self.bench.time_s
        sent = 0
        for q in Quantity:
            while self._next_due[q] <= now + 1e-9:
                stamp = self.time_offset_s + self._next_due[q]
                self._next_due[q] += self._cycle[q]
                if q in self.muted:
                    continue
                span = self.codec.signal_range(q)
                value = min(max(self._reading(q), span.minimum), span.maximum)
                frame_id, data = self.codec.encode(q, value, self.take_counter(q))
                self.bus.send(can.Message(arbitration_id=frame_id, data=data, is_extended_id=False, timestamp=stamp))
                sent += 1
        self.sent += sent
        return sent
