"""Tests of the CAN backends: explicit bus opening and log replay onto a virtual bus."""

from __future__ import annotations

import os
from pathlib import Path

import can
import pytest

from brake_bench_drivers.backends.can import CanLogPlayer, open_bus
from brake_bench_drivers.codec import BenchCodec, Quantity
from brake_bench_drivers.errors import DriverError


def test_log_replay_reaches_a_listener_on_the_virtual_bus(tmp_path: Path, codec: BenchCodec) -> None:
    """Frames written to a python-can .log file are played onto the bus and decode to the logged values."""
    path = tmp_path / 'bench.log'
    with can.Logger(str(path)) as logger:
        for i in range(20):
            frame_id, data = codec.encode(Quantity.PRESSURE, 0.2 * i, i)
            logger.on_message_received(
                can.Message(timestamp=1000.0 + 0.01 * i, arbitration_id=frame_id, data=data, is_extended_id=False)
            )
    channel = f'replay_test_{os.getpid()}'
    rx = open_bus('virtual', channel)
    tx = open_bus('virtual', channel)
    try:
        player = CanLogPlayer(path, tx, realtime=False)
        player.start()
        assert player.done.wait(5.0)
        values = []
        while (m := rx.recv(timeout=0.2)) is not None:
            values.append(codec.decode(m.arbitration_id, bytes(m.data)).value)
        assert values == pytest.approx([0.2 * i for i in range(20)], abs=1e-3)
    finally:
        rx.shutdown()
        tx.shutdown()


def test_unknown_interface_and_missing_log_are_clear_errors(tmp_path: Path) -> None:
    """An interface python-can does not know, and a missing log file, are named in the error."""
    with pytest.raises(DriverError, match="'nosuchcan'"):
        open_bus('nosuchcan', 'can0')
    bus = open_bus('virtual', f'x_{os.getpid()}')
    try:
        with pytest.raises(DriverError, match=r'gone\.asc'):
            CanLogPlayer(tmp_path / 'gone.asc', bus)
    finally:
        bus.shutdown()
