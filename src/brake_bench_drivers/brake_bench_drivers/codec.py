"""Bench CAN frames: encode and decode sensor and setpoint frames with the DBC (cantools)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import StrEnum
from pathlib import Path

import cantools
from cantools.database.can import Database

from brake_bench_drivers.errors import DriverError


class Quantity(StrEnum):
    """A physical quantity carried on the bench CAN bus."""

    PRESSURE = 'pressure'
    SPEED = 'speed'
    TEMPERATURE = 'temperature'


@dataclass(frozen=True)
class _Layout:
    message: str
    signal: str
    counter: str


SENSOR_LAYOUT: dict[Quantity, _Layout] = {
    Quantity.PRESSURE: _Layout('LINE_PRESSURE', 'LinePressure', 'PressureCounter'),
    Quantity.SPEED: _Layout('DISC_SPEED', 'DiscSpeed', 'SpeedCounter'),
    Quantity.TEMPERATURE: _Layout('DISC_TEMPERATURE', 'DiscTemperature', 'TemperatureCounter'),
}
SETPOINT_LAYOUT: dict[Quantity, _Layout] = {
    Quantity.PRESSURE: _Layout('PRESSURE_SETPOINT', 'PressureSetpoint', 'PressureSetpointCounter'),
    Quantity.SPEED: _Layout('SPEED_SETPOINT', 'SpeedSetpoint', 'SpeedSetpointCounter'),
}
COUNTER_MODULO = 16


@dataclass(frozen=True)
class Frame:
    """A decoded bench frame: a sensor reading or an actuator setpoint."""

    quantity: Quantity
    value: float
    unit: str
    counter: int
    is_setpoint: bool


@dataclass(frozen=True)
class SignalRange:
    """The DBC range of one signal: the sensor's or actuator's span."""

    minimum: float
    maximum: float
    unit: str


class BenchCodec:
    """Encoder/decoder of the bench's frames, defined by one DBC file."""

    def __init__(self, dbc_path: str | Path) -> None:
        """Load the DBC and check that it defines every bench frame."""
        path = Path(dbc_path)
        try:
            db = cantools.database.load_file(str(path), strict=True)
        except (OSError, cantools.database.UnsupportedDatabaseFormatError) as exc:
            msg = f'cannot load DBC {path}: {exc}'
            raise DriverError(msg) from exc
        if not isinstance(db, Database):
            msg = f'cannot load DBC {path}: a {type(db).__name__}, not a CAN database'
            raise DriverError(msg)
        self._db = db
        self.path = path
        self._by_id: dict[int, tuple[Quantity, _Layout, bool]] = {}
        for is_setpoint, layouts in ((False, SENSOR_LAYOUT), (True, SETPOINT_LAYOUT)):
            for quantity, layout in layouts.items():
                try:
                    message = self._db.get_message_by_name(layout.message)
                except KeyError as exc:
                    msg = f'DBC {path} lacks frame {layout.message}'
                    raise DriverError(msg) from exc
                names = {s.name for s in message.signals}
                for name in (layout.signal, layout.counter):
                    if name not in names:
                        msg = f'DBC {path} frame {layout.message} lacks signal {name}'
                        raise DriverError(msg)
                self._by_id[message.frame_id] = (quantity, layout, is_setpoint)

    def frame_id(self, quantity: Quantity, *, setpoint: bool = False) -> int:
        """The arbitration id of a quantity's sensor (or setpoint) frame."""
        layout = (SETPOINT_LAYOUT if setpoint else SENSOR_LAYOUT)[quantity]
        return int(self._db.get_message_by_name(layout.message).frame_id)

    def cycle_time_s(self, quantity: Quantity, *, setpoint: bool = False) -> float:
        """The frame's nominal cycle time from the DBC's GenMsgCycleTime [s]."""
        layout = (SETPOINT_LAYOUT if setpoint else SENSOR_LAYOUT)[quantity]
        cycle_ms = self._db.get_message_by_name(layout.message).cycle_time
        if not cycle_ms:
            msg = f'DBC {self.path} frame {layout.message} has no GenMsgCycleTime'
            raise DriverError(msg)
        return float(cycle_ms) / 1000.0

    def signal_range(self, quantity: Quantity, *, setpoint: bool = False) -> SignalRange:
        """The DBC range and unit of a quantity's sensor (or setpoint) signal."""
        layout = (SETPOINT_LAYOUT if setpoint else SENSOR_LAYOUT)[quantity]
        signal = self._db.get_message_by_name(layout.message).get_signal_by_name(layout.signal)
        if signal.minimum is None or signal.maximum is None:
            msg = f'DBC {self.path} signal {layout.message}.{layout.signal} has no [minimum|maximum] range'
            raise DriverError(msg)
        return SignalRange(float(signal.minimum), float(signal.maximum), str(signal.unit or ''))

    def is_known(self, arbitration_id: int) -> bool:
        """Whether the DBC defines a bench frame with this id."""
        return arbitration_id in self._by_id

    def decode(self, arbitration_id: int, data: bytes) -> Frame:
        """Decode one frame; raise DriverError naming the id when unknown or malformed."""
        entry = self._by_id.get(arbitration_id)
        if entry is None:
            msg = f'unknown CAN frame id 0x{arbitration_id:03X} (not in {self.path.name})'
            raise DriverError(msg)
        quantity, layout, is_setpoint = entry
        message = self._db.get_message_by_name(layout.message)
        if len(data) != message.length:
            msg = (
                f'malformed CAN frame {layout.message} (0x{arbitration_id:03X}): {len(data)} data bytes, '
                f'DBC says {message.length}'
            )
            raise DriverError(msg)
        try:
            decoded = message.decode(bytes(data), decode_choices=False, scaling=True)
        except Exception as exc:  # cantools raises several types for bad payloads
            msg = f'malformed CAN frame {layout.message} (0x{arbitration_id:03X}): {exc}'
            raise DriverError(msg) from exc
        values = decoded if isinstance(decoded, dict) else {}  # a container frame has no signals of its own
        value, counter = values.get(layout.signal), values.get(layout.counter)
        if not isinstance(value, int | float) or not isinstance(counter, int | float):
            msg = (
                f'malformed CAN frame {layout.message} (0x{arbitration_id:03X}): '
                f'no number in {layout.signal}/{layout.counter}'
            )
            raise DriverError(msg)
        signal = message.get_signal_by_name(layout.signal)
        return Frame(
            quantity=quantity,
            value=float(value),
            unit=str(signal.unit or ''),
            counter=int(counter),
            is_setpoint=is_setpoint,
        )

    def encode(self, quantity: Quantity, value: float, counter: int, *, setpoint: bool = False) -> tuple[int, bytes]:
        """Encode a sensor (or setpoint) frame; raise DriverError naming the signal when out of the DBC range."""
        layout = (SETPOINT_LAYOUT if setpoint else SENSOR_LAYOUT)[quantity]
        message = self._db.get_message_by_name(layout.message)
        if not math.isfinite(value):
            msg = f'{layout.signal} = {value} cannot be encoded (not finite)'
            raise DriverError(msg)
        try:
            data = message.encode({layout.signal: value, layout.counter: counter % COUNTER_MODULO}, strict=True)
        except Exception as exc:  # EncodeError for out-of-range values
            msg = f'{layout.signal} = {value} cannot be encoded into {layout.message}: {exc}'
            raise DriverError(msg) from exc
        return int(message.frame_id), bytes(data)
