"""Bench CAN frames: encode and decode sensor and setpoint frames with a DBC (cantools) and a signal map.

The map (`brake_bench_drivers.can_map`) says which message and signal carries each quantity; cantools does the
bits (scaling, signedness, byte order, multiplexing); this module converts units to the bench's (bar, rpm,
degC) and checks rolling counters and CRCs where the map declares them.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import cantools
from cantools.database.can import Database, Message

from brake_bench_drivers.can_map import (
    BENCH_UNITS,
    SETPOINT_QUANTITIES,
    CanMap,
    MessageChecks,
    Quantity,
    SignalMap,
    crc8_sae_j1850,
    load_can_map,
    unit_conversion,
)
from brake_bench_drivers.errors import DriverError

__all__ = ['COUNTER_MODULO', 'BenchCodec', 'Frame', 'Quantity', 'SignalRange', 'default_map_path']

COUNTER_MODULO = 16
"""Modulo of the bench DBC's 4-bit rolling counters (a map's counter takes its signal's own 2^bits)."""
NO_COUNTER = -1


def default_map_path() -> Path:
    """config/can/bench_map.yaml of the workspace: the bench's own DBC as a map."""
    from bench_config.paths import config_path

    return config_path('can', 'bench_map.yaml')


@dataclass(frozen=True)
class Frame:
    """A decoded bench frame: a sensor reading or an actuator setpoint, in the bench unit."""

    quantity: Quantity
    value: float
    unit: str
    counter: int
    """The frame's rolling counter; -1 when its message has none."""
    is_setpoint: bool
    message: str = ''
    """Message (and multiplexer page, 'NAME[3]') the frame came in: counters are checked per message."""
    counter_modulo: int = COUNTER_MODULO


@dataclass(frozen=True)
class SignalRange:
    """The DBC range of one signal in the bench unit: the sensor's or actuator's span."""

    minimum: float
    maximum: float
    unit: str


@dataclass(frozen=True)
class _Mapped:
    """A mapped signal resolved against the DBC."""

    map: SignalMap
    message: Message
    scale: float
    offset: float
    mux: int | None
    key: str

    def to_bench(self, raw: float) -> float:
        return self.scale * raw + self.offset

    def to_dbc(self, value: float) -> float:
        return (value - self.offset) / self.scale


class BenchCodec:
    """Encoder/decoder of the bench's frames, defined by a signal map over one DBC file.

    `path` is a map file (.yaml), or a DBC laid out like the bench's own (the default map with that DBC).
    """

    def __init__(self, path: str | Path, dbc_path: str | Path | None = None) -> None:
        """Load the map and its DBC; check that the DBC defines every mapped message and signal."""
        path = Path(path)
        if path.suffix.lower() in {'.yaml', '.yml'}:
            self.map: CanMap = load_can_map(path, dbc_path)
        else:
            self.map = load_can_map(default_map_path(), path)
        dbc = self.map.dbc_path
        try:
            self._db: Database = cantools.database.load_file(str(dbc), strict=True)  # type: ignore[assignment]
        except (OSError, cantools.database.UnsupportedDatabaseFormatError) as exc:
            msg = f'cannot load DBC {dbc}: {exc}'
            raise DriverError(msg) from exc
        self.path = dbc
        self._inputs: dict[Quantity, _Mapped] = {}
        self._setpoints: dict[Quantity, _Mapped] = {}
        self._by_id: dict[int, list[_Mapped]] = {}
        self._crc_byte: dict[str, int] = {}
        for sm in self.map.signals:
            mapped = self._resolve(sm)
            (self._setpoints if sm.setpoint else self._inputs)[sm.quantity] = mapped
            self._by_id.setdefault(mapped.message.frame_id, []).append(mapped)
        for name, checks in self.map.messages.items():
            self._check_message(name, checks)
        self._ranges = {
            (q, sp): self._range(q, sp) for sp, table in ((False, self._inputs), (True, self._setpoints)) for q in table
        }
        self._templates: dict[str, dict[str, Any]] = {}

    # -- set-up ---------------------------------------------------------------------------------------
    def _message(self, name: str, where: str) -> Message:
        try:
            return self._db.get_message_by_name(name)
        except KeyError as exc:
            msg = f'DBC {self.path} lacks frame {name} ({where})'
            raise DriverError(msg) from exc

    def _resolve(self, sm: SignalMap) -> _Mapped:
        kind = 'setpoints' if sm.setpoint else 'inputs'
        where = f'{self.map.path.name}: {kind}.{sm.quantity.value}'
        message = self._message(sm.message, where)
        names = {s.name for s in message.signals}
        if sm.signal not in names:
            msg = f'DBC {self.path} frame {sm.message} lacks signal {sm.signal} ({where})'
            raise DriverError(msg)
        signal = message.get_signal_by_name(sm.signal)
        scale, offset = unit_conversion(BENCH_UNITS[sm.quantity], sm.unit or str(signal.unit or ''), where)
        mux = None
        if signal.multiplexer_ids:
            if len(signal.multiplexer_ids) != 1:
                msg = f'{where}: signal {sm.signal} is in several multiplexer pages; map one page per signal'
                raise DriverError(msg)
            mux = int(signal.multiplexer_ids[0])
        checks = self.map.messages.get(sm.message, MessageChecks())
        no_cycle = message.cycle_time is None or message.cycle_time <= 0
        if no_cycle and checks.cycle_s is None and sm.timeout_s is None:
            msg = f'DBC {self.path} frame {sm.message} has no GenMsgCycleTime; give messages.{sm.message}.cycle_s'
            raise DriverError(msg)
        key = sm.message if mux is None else f'{sm.message}[{mux}]'
        return _Mapped(sm, message, scale, offset, mux, key)

    def _check_message(self, name: str, checks: MessageChecks) -> None:
        where = f'{self.map.path.name}: messages.{name}'
        message = self._message(name, where)
        names = {s.name for s in message.signals}
        for role, signal_name in (('counter', checks.counter), ('crc', checks.crc)):
            if signal_name and signal_name not in names:
                msg = f'DBC {self.path} frame {name} lacks signal {signal_name} ({where}.{role})'
                raise DriverError(msg)
        if checks.crc:
            signal = message.get_signal_by_name(checks.crc)
            if signal.length != 8:
                msg = f'{where}.crc: {checks.crc} is {signal.length} bits; a CRC-8 needs a whole byte'
                raise DriverError(msg)
            start = signal.start
            byte = start // 8
            aligned = start % 8 == (0 if signal.byte_order == 'little_endian' else 7)
            if not aligned:
                msg = f'{where}.crc: {checks.crc} does not sit on one byte'
                raise DriverError(msg)
            self._crc_byte[name] = byte

    # -- facts ----------------------------------------------------------------------------------------
    @property
    def inputs(self) -> tuple[Quantity, ...]:
        """The input quantities the map carries (the operating point's three, plus any optional ones)."""
        return tuple(self._inputs)

    def _get(self, quantity: Quantity, setpoint: bool) -> _Mapped:
        table = self._setpoints if setpoint else self._inputs
        if quantity not in table:
            kind = 'setpoint' if setpoint else 'input'
            msg = f'{self.map.path.name}: no {kind} {quantity.value} mapped'
            raise DriverError(msg)
        return table[quantity]

    def frame_id(self, quantity: Quantity, *, setpoint: bool = False) -> int:
        """The arbitration id of a quantity's sensor (or setpoint) frame."""
        return int(self._get(quantity, setpoint).message.frame_id)

    def message_key(self, quantity: Quantity, *, setpoint: bool = False) -> str:
        """The message (and multiplexer page) carrying a quantity: quantities of one key travel in one frame."""
        return self._get(quantity, setpoint).key

    def cycle_time_s(self, quantity: Quantity, *, setpoint: bool = False) -> float:
        """The frame's nominal cycle time from the DBC's GenMsgCycleTime (or the map's cycle_s) [s]."""
        mapped = self._get(quantity, setpoint)
        checks = self.map.messages.get(mapped.map.message, MessageChecks())
        if checks.cycle_s is not None:
            return checks.cycle_s
        cycle_ms = mapped.message.cycle_time
        if not cycle_ms:
            msg = f'DBC {self.path} frame {mapped.map.message} has no GenMsgCycleTime'
            raise DriverError(msg)
        return float(cycle_ms) / 1000.0

    def stale_after_s(self, quantity: Quantity, stale_cycles: float) -> float:
        """How long without a value makes an input stale: its map timeout, else stale_cycles cycle times [s]."""
        mapped = self._get(quantity, False)
        if mapped.map.timeout_s is not None:
            return mapped.map.timeout_s
        return stale_cycles * self.cycle_time_s(quantity)

    def signal_range(self, quantity: Quantity, *, setpoint: bool = False) -> SignalRange:
        """The DBC range of a quantity's sensor (or setpoint) signal, in the bench unit."""
        found = self._ranges.get((quantity, setpoint))
        return found if found is not None else self._range(quantity, setpoint)

    def _range(self, quantity: Quantity, setpoint: bool) -> SignalRange:
        mapped = self._get(quantity, setpoint)
        signal = mapped.message.get_signal_by_name(mapped.map.signal)
        lo = -math.inf if signal.minimum is None else mapped.to_bench(float(signal.minimum))
        hi = math.inf if signal.maximum is None else mapped.to_bench(float(signal.maximum))
        return SignalRange(min(lo, hi), max(lo, hi), BENCH_UNITS[quantity])

    def is_known(self, arbitration_id: int) -> bool:
        """Whether the map has a bench frame with this id."""
        return arbitration_id in self._by_id

    # -- decoding -------------------------------------------------------------------------------------
    def decode(self, arbitration_id: int, data: bytes) -> Frame:
        """Decode one frame to its first mapped quantity (see decode_all); DriverError names bad frames."""
        frames = self.decode_all(arbitration_id, data)
        if not frames:
            msg = f'CAN frame 0x{arbitration_id:03X} carries no mapped signal in this multiplexer page'
            raise DriverError(msg)
        return frames[0]

    def decode_all(self, arbitration_id: int, data: bytes) -> list[Frame]:
        """Every mapped quantity a frame carries; raise DriverError naming the id when unknown or malformed."""
        entries = self._by_id.get(arbitration_id)
        if entries is None:
            msg = f'unknown CAN frame id 0x{arbitration_id:03X} (not in {self.path.name})'
            raise DriverError(msg)
        message = entries[0].message
        name = message.name
        if len(data) != message.length:
            msg = (
                f'malformed CAN frame {name} (0x{arbitration_id:03X}): {len(data)} data bytes, '
                f'DBC says {message.length}'
            )
            raise DriverError(msg)
        checks = self.map.messages.get(name, MessageChecks())
        if checks.crc:
            byte = self._crc_byte[name]
            expected = crc8_sae_j1850(bytes(data[:byte]) + bytes(data[byte + 1 :]))
            if data[byte] != expected:
                msg = (
                    f'malformed CAN frame {name} (0x{arbitration_id:03X}): '
                    f'CRC 0x{data[byte]:02X}, computed 0x{expected:02X}'
                )
                raise DriverError(msg)
        try:
            decoded: dict[str, Any] = dict(message.decode(bytes(data), decode_choices=False, scaling=True))  # type: ignore[arg-type]
        except Exception as exc:  # cantools raises several types for bad payloads
            msg = f'malformed CAN frame {name} (0x{arbitration_id:03X}): {exc}'
            raise DriverError(msg) from exc
        counter, modulo = NO_COUNTER, COUNTER_MODULO
        if checks.counter:
            counter = int(decoded[checks.counter])
            modulo = 2 ** message.get_signal_by_name(checks.counter).length
        frames = []
        for mapped in entries:
            if mapped.map.signal not in decoded:
                continue  # another multiplexer page
            frames.append(
                Frame(
                    quantity=mapped.map.quantity,
                    value=mapped.to_bench(float(decoded[mapped.map.signal])),
                    unit=BENCH_UNITS[mapped.map.quantity],
                    counter=counter,
                    is_setpoint=mapped.map.setpoint,
                    message=mapped.key,
                    counter_modulo=modulo,
                )
            )
        return frames

    # -- encoding -------------------------------------------------------------------------------------
    def encode(self, quantity: Quantity, value: float, counter: int, *, setpoint: bool = False) -> tuple[int, bytes]:
        """Encode a sensor (or setpoint) frame; raise DriverError naming the signal when out of the DBC range."""
        return self.encode_values({quantity: value}, counter, setpoint=setpoint)

    def encode_values(
        self, values: Mapping[Quantity, float], counter: int, *, setpoint: bool = False
    ) -> tuple[int, bytes]:
        """Encode one frame carrying these quantities (all of one message and page); other signals at rest."""
        mapped = [self._get(q, setpoint) for q in values]
        keys = {m.key for m in mapped}
        if len(keys) != 1:
            msg = f'quantities {", ".join(q.value for q in values)} travel in different frames ({sorted(keys)})'
            raise DriverError(msg)
        message = mapped[0].message
        template = self._templates.get(mapped[0].key)
        if template is None:
            template = self._templates[mapped[0].key] = self._at_rest(message, mapped[0].mux)
        signals = dict(template)
        checks = self.map.messages.get(message.name, MessageChecks())
        if checks.counter:
            signals[checks.counter] = counter % 2 ** message.get_signal_by_name(checks.counter).length
        for m, value in zip(mapped, values.values(), strict=True):
            if not math.isfinite(value):
                msg = f'{m.map.signal} = {value} cannot be encoded (not finite)'
                raise DriverError(msg)
            signals[m.map.signal] = m.to_dbc(float(value))
        try:
            data = bytearray(message.encode(signals, strict=True))
        except Exception as exc:  # EncodeError for out-of-range values
            shown = ', '.join(f'{m.map.signal} = {v:g}' for m, v in zip(mapped, values.values(), strict=True))
            msg = f'{shown} cannot be encoded into {message.name}: {exc}'
            raise DriverError(msg) from exc
        if checks.crc:
            byte = self._crc_byte[message.name]
            data[byte] = crc8_sae_j1850(bytes(data[:byte]) + bytes(data[byte + 1 :]))
        return int(message.frame_id), bytes(data)

    @staticmethod
    def _at_rest(message: Message, mux: int | None) -> dict[str, Any]:
        """Every signal of one message page at rest (0 within its range), the page's selector set."""
        signals: dict[str, Any] = {}
        for signal in message.signals:
            if signal.multiplexer_ids and (mux is None or mux not in signal.multiplexer_ids):
                continue
            if signal.is_multiplexer:
                signals[signal.name] = mux if mux is not None else 0
                continue
            rest = 0.0
            if signal.minimum is not None and rest < signal.minimum:
                rest = float(signal.minimum)
            if signal.maximum is not None and rest > signal.maximum:
                rest = float(signal.maximum)
            signals[signal.name] = rest
        return signals

    def sensor_groups(self) -> list[tuple[Quantity, ...]]:
        """Input quantities grouped by the frame that carries them (one group = one frame to send)."""
        groups: dict[str, list[Quantity]] = {}
        for q, mapped in self._inputs.items():
            groups.setdefault(mapped.key, []).append(q)
        return [tuple(g) for g in groups.values()]

    def encode_setpoints(self, values: Mapping[Quantity, float], counter: int) -> list[tuple[int, bytes]]:
        """The setpoint frames for these setpoints (two in one frame when the map puts them in one message)."""
        groups: dict[str, dict[Quantity, float]] = {}
        for q in SETPOINT_QUANTITIES:
            if q in values:
                groups.setdefault(self._get(q, True).key, {})[q] = values[q]
        return [self.encode_values(g, counter, setpoint=True) for g in groups.values()]
