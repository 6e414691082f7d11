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
        self._groups = codec.sensor_groups()
        self._cycle = [codec.cycle_time_s(g[0]) for g in self._groups]
        self._next_due = [0.0] * len(self._groups)
        self._group_of = {q: k for k, g in enumerate(self._groups) for q in g}
        self._counter = [0] * len(self._groups)
        self.muted: set[Quantity] = set()  # quantities whose sensor is "unplugged" (fault injection)
        self.log = FaultLog()
        self.sent = 0

    def take_counter(self, quantity: Quantity) -> int:
        """The rolling counter for the next frame carrying a quantity (and advance it)."""
        k = self._group_of[quantity]
        counter = self._counter[k]
        self._counter[k] += 1
        return counter

    def poll_setpoints(self) -> int:
        """Apply every setpoint frame waiting on the bus; return how many were applied."""
        applied = 0
        while (message := self.bus.recv(timeout=0.0)) is not None:
            try:
                frames = self.codec.decode_all(message.arbitration_id, bytes(message.data))
            except DriverError as exc:
                self.log.record('bad_frame', f'0x{message.arbitration_id:03X}', str(exc))
                continue
            for frame in frames:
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
        if quantity is Quantity.TEMPERATURE:
            return self.bench.read_disc_temperature_c()
        if quantity is Quantity.STOP_NUMBER:
            return float(self.bench.application_index)  # the dyno counts its stops
        return 1.0 if self.bench.pressure.setpoint_bar > 0.0 else 0.0  # status: braking

    def emit_due(self) -> int:
        """Send every sensor frame due up to the plant's current time; return how many were sent."""
        now = self.bench.time_s
        sent = 0
        for k, group in enumerate(self._groups):
            while self._next_due[k] <= now + 1e-9:
                stamp = self.time_offset_s + self._next_due[k]
                self._next_due[k] += self._cycle[k]
                if self.muted.intersection(group):
                    continue
                values = {}
                for q in group:
                    span = self.codec.signal_range(q)
                    values[q] = min(max(self._reading(q), span.minimum), span.maximum)
                frame_id, data = self.codec.encode_values(values, self.take_counter(group[0]))
                self.bus.send(can.Message(arbitration_id=frame_id, data=data, is_extended_id=False, timestamp=stamp))
                sent += 1
        self.sent += sent
        return sent
