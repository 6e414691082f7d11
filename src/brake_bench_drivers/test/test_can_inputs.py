"""Tests of the CAN inputs: decoding, counters, range and staleness."""

from __future__ import annotations

import pytest

from brake_bench_drivers.can_inputs import CanInputs
from brake_bench_drivers.codec import BenchCodec, Quantity


def test_values_and_staleness(codec: BenchCodec) -> None:
    """Decoded values are kept with their stamps; inputs are stale after 10 cycles without frames."""
    inputs = CanInputs(codec, stale_cycles=10.0)
    for q, v in ((Quantity.PRESSURE, 3.9), (Quantity.SPEED, 50.0), (Quantity.TEMPERATURE, 31.0)):
        assert inputs.on_frame(*codec.encode(q, v, 0), timestamp_s=100.0) == []
    assert inputs.values[Quantity.PRESSURE] == pytest.approx(3.9)
    assert not inputs.stale(100.05)
    assert inputs.stale(100.2)  # pressure: 10 x 10 ms
    assert inputs.health[Quantity.TEMPERATURE].is_stale(100.5) is False  # 10 x 100 ms


def test_counter_jump_counts_lost_frames_once_reported(codec: BenchCodec) -> None:
    """Counter 1 -> 4 means two lost frames; the first such fault is reported, later ones only counted."""
    inputs = CanInputs(codec)
    inputs.on_frame(*codec.encode(Quantity.SPEED, 50.0, 1), timestamp_s=0.0)
    faults = inputs.on_frame(*codec.encode(Quantity.SPEED, 50.0, 4), timestamp_s=0.02)
    assert [(f.kind, f.first) for f in faults] == [('dropped', True)]
    assert inputs.health[Quantity.SPEED].faults['dropped'] == 2
    faults = inputs.on_frame(*codec.encode(Quantity.SPEED, 50.0, 6), timestamp_s=0.04)
    assert [(f.kind, f.first) for f in faults] == [('dropped', False)]
    assert inputs.health[Quantity.SPEED].faults['dropped'] == 3


def test_counter_wraps_without_loss(codec: BenchCodec) -> None:
    """15 -> 0 is the next frame, not a loss."""
    inputs = CanInputs(codec)
    inputs.on_frame(*codec.encode(Quantity.PRESSURE, 1.0, 15), timestamp_s=0.0)
    assert inputs.on_frame(*codec.encode(Quantity.PRESSURE, 1.0, 16), timestamp_s=0.01) == []


def test_out_of_range_value_is_not_used(codec: BenchCodec) -> None:
    """A 20 bar reading (gauge range 16 bar) is reported, counted and kept out of the data."""
    inputs = CanInputs(codec)
    inputs.on_frame(*codec.encode(Quantity.PRESSURE, 3.0, 0), timestamp_s=0.0)
    data = (20000).to_bytes(2, 'little') + bytes([1, 0])
    faults = inputs.on_frame(0x100, data, timestamp_s=0.01)
    assert faults[0].kind == 'out_of_range'
    assert '20 bar' in faults[0].detail
    assert inputs.values[Quantity.PRESSURE] == pytest.approx(3.0)
    assert inputs.health[Quantity.PRESSURE].faults['out_of_range'] == 1


def test_unknown_and_malformed_frames(codec: BenchCodec) -> None:
    """Unknown ids and short frames are faults, each reported once per id."""
    inputs = CanInputs(codec)
    assert inputs.on_frame(0x7F0, bytes(8), 0.0)[0].first
    assert not inputs.on_frame(0x7F0, bytes(8), 0.1)[0].first
    fault = inputs.on_frame(0x101, b'\x00', 0.2)[0]
    assert fault.kind == 'malformed'
    assert 'DISC_SPEED' in fault.detail
    assert inputs.log.total('unknown_frame') == 2
