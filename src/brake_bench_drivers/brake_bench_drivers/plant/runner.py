"""The simulated bench's loop: advance the plant chunk by chunk, serve its CAN peer, feed the DAQ."""

from __future__ import annotations

import itertools
from collections.abc import Callable

import can
import numpy as np

from brake_bench_drivers.codec import Quantity
from brake_bench_drivers.plant.bench import SimulatedBench
from brake_bench_drivers.plant.can_peer import PlantCanPeer
from brake_bench_drivers.plant.faults import FaultKind, StagedFault

DaqSink = Callable[[int, float, np.ndarray], None]  # (first_sample_index, start_time_s, volts (n, 2))


class SimRunner:
    """Advances the plant one DAQ chunk per tick, in CAN-cycle sub-steps, and stages the configured faults."""

    def __init__(
        self,
        bench: SimulatedBench,
        peer: PlantCanPeer,
        daq_sink: DaqSink,
        chunk_samples: int,
        can_step_s: float = 0.01,
        time_offset_s: float = 0.0,
        faults: list[StagedFault] | None = None,
        on_substep: Callable[[], None] | None = None,
    ) -> None:
        """Tie the plant to its CAN peer and a DAQ sink; stamps are time_offset_s + plant time.

        on_substep is called after every CAN-cycle sub-step (the node publishes /clock there).
        """
        self.bench = bench
        self.peer = peer
        self.daq_sink = daq_sink
        self.chunk_samples = chunk_samples
        self.time_offset_s = time_offset_s
        self.faults = list(faults or [])
        self.on_substep = on_substep
        n_sub = max(1, round(chunk_samples / (can_step_s * bench.sample_rate_hz)))
        edges = np.round(np.linspace(0, chunk_samples, n_sub + 1)).astype(int)
        self._substeps = [int(b - a) for a, b in itertools.pairwise(edges) if b > a]
        self.chunks = 0
        self.faults_staged: list[StagedFault] = []

    def _due_faults(self) -> list[FaultKind]:
        due = [f for f in self.faults if f.time_s <= self.bench.time_s]
        for f in due:
            self.faults.remove(f)
            self.faults_staged.append(f)
        return [f.kind for f in due]

    def _stage_can_fault(self, kind: FaultKind) -> None:
        bus = self.peer.bus
        stamp = self.time_offset_s + self.bench.time_s
        if kind is FaultKind.UNKNOWN_FRAME:
            bus.send(can.Message(arbitration_id=0x7F0, data=bytes(8), is_extended_id=False, timestamp=stamp))
        elif kind is FaultKind.MALFORMED_FRAME:
            frame_id = self.peer.codec.frame_id(Quantity.PRESSURE)
            bus.send(can.Message(arbitration_id=frame_id, data=b'\x10', is_extended_id=False, timestamp=stamp))
        elif kind is FaultKind.PRESSURE_OUT_OF_RANGE:
            frame_id = self.peer.codec.frame_id(Quantity.PRESSURE)
            counter = self.peer.take_counter(Quantity.PRESSURE)
            data = (20000).to_bytes(2, 'little') + bytes([counter, 0])  # 20.000 bar at 0.001 bar/bit
            bus.send(can.Message(arbitration_id=frame_id, data=data, is_extended_id=False, timestamp=stamp))
        elif kind is FaultKind.MUTE_TEMPERATURE:
            self.peer.muted.add(Quantity.TEMPERATURE)
        elif kind is FaultKind.DROP_CAN_FRAME:
            self.peer.take_counter(Quantity.SPEED)  # a speed frame the bus lost: its counter value is skipped

    def tick(self) -> np.ndarray | None:
        """Advance one chunk; return the volts handed to the DAQ (None when the chunk was dropped)."""
        first = self.bench.sample_index
        start = self.time_offset_s + self.bench.time_s
        kinds = self._due_faults()
        for kind in kinds:
            self._stage_can_fault(kind)
        audio, vibration = [], []
        for n in self._substeps:
            self.peer.poll_setpoints()
            block = self.bench.step(n / self.bench.sample_rate_hz)
            audio.append(block.audio_v)
            vibration.append(block.vibration_v)
            self.peer.emit_due()
            if self.on_substep is not None:
                self.on_substep()
        volts = np.column_stack([np.concatenate(audio), np.concatenate(vibration)])
        if FaultKind.NAN_AUDIO in kinds:
            volts[10:20, 0] = np.nan
        if FaultKind.CLIP_AUDIO in kinds:
            limit = self.bench.config.acoustics.input_range_v
            half = volts.shape[0] // 2
            volts[:half, 0] = np.where(volts[:half, 0] >= 0.0, limit, -limit)  # the ADC saturated
        self.chunks += 1
        if FaultKind.DROP_CHUNK in kinds:
            return None
        self.daq_sink(first, start, volts)
        return volts
