"""CAN backends: any python-can interface by configuration, and replay of a CAN log file onto a virtual bus."""

from __future__ import annotations

import threading
import time
from enum import StrEnum
from pathlib import Path
from typing import Any

import can

from brake_bench_drivers.errors import DriverError


class CanBackendKind(StrEnum):
    """Where CAN frames come from."""

    HARDWARE = 'hardware'  # python-can interface from config (socketcan on the bench, pcan, kvaser, ...)
    SIM = 'sim'  # virtual bus shared with the simulated bench's CAN peer in this process
    REPLAY = 'replay'  # a python-can log file (.asc, .blf, .log, .csv) played onto a virtual bus


def open_bus(interface: str, channel: str, bitrate: int = 0, **kwargs: Any) -> can.BusABC:
    """Open a python-can bus with explicit arguments (no ~/.canrc or CAN_* environment leaking in)."""
    options: dict[str, Any] = dict(kwargs)
    if bitrate:
        options['bitrate'] = bitrate
    try:
        return can.Bus(channel=channel, interface=interface, **options)
    except (can.CanError, OSError, ValueError, ImportError) as exc:
        msg = f'cannot open CAN interface {interface!r} channel {channel!r}: {exc}'
        raise DriverError(msg) from exc


class CanLogPlayer:
    """Plays a CAN log onto a bus from its own thread, at recorded pace or as fast as possible."""

    def __init__(self, path: str | Path, bus: can.BusABC, realtime: bool = True) -> None:
        """Bind a log file to the bus it is sent on (a virtual bus the driver also opened)."""
        self.path = Path(path)
        if not self.path.exists():
            msg = f'CAN replay file {self.path} does not exist'
            raise DriverError(msg)
        self.bus = bus
        self.realtime = realtime
        self.sent = 0
        self.done = threading.Event()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name='can-replay', daemon=True)

    def start(self) -> None:
        """Start playing."""
        self._thread.start()

    def stop(self) -> None:
        """Stop playing and wait for the thread."""
        self._stop.set()
        self._thread.join(timeout=2.0)

    def _run(self) -> None:
        first: float | None = None
        t0 = time.monotonic()
        try:
            for message in can.LogReader(str(self.path)):
                if self._stop.is_set():
                    break
                if self.realtime:
                    first = message.timestamp if first is None else first
                    wait = t0 + (message.timestamp - first) - time.monotonic()
                    if wait > 0:
                        self._stop.wait(wait)
                message.timestamp = time.time()
                self.bus.send(message)
                self.sent += 1
        finally:
            self.done.set()
