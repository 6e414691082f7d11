"""The CAN signal map: which DBC message and signal carries each bench quantity, and how frames are checked.

A map is a YAML file (config/can/*.yaml) naming a DBC and, per bench quantity, its message and signal; per
message an optional rolling counter, CRC and cycle time; per signal an optional timeout and unit. The DBC
itself (read by cantools) gives ids, scaling, ranges, units and multiplexing, so the user's own DBC plugs in
without code: today's bench DBC is one such map (config/can/bench_map.yaml).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import StrEnum
from pathlib import Path
from typing import Any

import yaml

from brake_bench_drivers.errors import DriverError

FORMAT = 'brake_bench can map 1'


class Quantity(StrEnum):
    """A physical quantity carried on the bench CAN bus."""

    PRESSURE = 'pressure'
    SPEED = 'speed'
    TEMPERATURE = 'temperature'
    STOP_NUMBER = 'stop_number'
    STATUS = 'status'


SENSOR_QUANTITIES = (Quantity.PRESSURE, Quantity.SPEED, Quantity.TEMPERATURE)
"""Inputs every map must have: the operating point."""
OPTIONAL_INPUTS = (Quantity.STOP_NUMBER, Quantity.STATUS)
"""Inputs a map may have: the dyno's stop number (segments brake applications) and a status word."""
SETPOINT_QUANTITIES = (Quantity.PRESSURE, Quantity.SPEED)
"""Setpoints every map must have."""
BENCH_UNITS = {
    Quantity.PRESSURE: 'bar',
    Quantity.SPEED: 'rpm',
    Quantity.TEMPERATURE: 'degC',
    Quantity.STOP_NUMBER: '',
    Quantity.STATUS: '',
}
"""The unit each quantity has on the bench side (messages, limits), whatever the DBC's unit."""

_UNITS: dict[str, dict[str, tuple[float, float]]] = {
    'bar': {'bar': (1.0, 0.0), 'mbar': (1e-3, 0.0), 'kpa': (1e-2, 0.0), 'pa': (1e-5, 0.0), 'mpa': (10.0, 0.0)}
    | {'psi': (0.0689475729, 0.0)},
    'rpm': {'rpm': (1.0, 0.0), '1/min': (1.0, 0.0), 'min-1': (1.0, 0.0), 'rev/min': (1.0, 0.0)}
    | {'rad/s': (60.0 / (2.0 * math.pi), 0.0)},
    'degC': {'degc': (1.0, 0.0), '°c': (1.0, 0.0), 'c': (1.0, 0.0), 'deg c': (1.0, 0.0), 'k': (1.0, -273.15)}
    | {'degf': (5.0 / 9.0, -32.0 * 5.0 / 9.0), '°f': (5.0 / 9.0, -32.0 * 5.0 / 9.0)},
}
CRC_ALGORITHMS = ('crc8_sae_j1850',)


def unit_conversion(bench_unit: str, dbc_unit: str, where: str) -> tuple[float, float]:
    """(scale, offset) with bench value = scale * DBC value + offset; refuses a unit it does not know."""
    if not bench_unit:
        return 1.0, 0.0
    table = _UNITS[bench_unit]
    key = dbc_unit.strip().lower()
    if key not in table:
        msg = f'{where}: unit {dbc_unit!r} cannot be converted to {bench_unit} (known: {", ".join(sorted(table))})'
        raise DriverError(msg)
    return table[key]


@dataclass(frozen=True)
class SignalMap:
    """One bench quantity: the DBC message and signal carrying it, and its checks."""

    quantity: Quantity
    setpoint: bool
    message: str
    signal: str
    unit: str = ''
    """The signal's unit when the DBC gives none or another spelling; '' = the DBC's."""
    timeout_s: float | None = None
    """No value for this long makes the input stale; None = stale_cycles x the message's cycle time."""


@dataclass(frozen=True)
class MessageChecks:
    """Integrity checks of one DBC message: rolling counter, CRC and cycle time."""

    counter: str = ''
    """Signal holding a rolling counter (a jump counts lost frames); '' = none."""
    crc: str = ''
    """Signal holding a checksum over the frame's other bytes; '' = none."""
    crc_algorithm: str = 'crc8_sae_j1850'
    cycle_s: float | None = None
    """Cycle time when the DBC has no GenMsgCycleTime [s]."""


@dataclass(frozen=True)
class CanMap:
    """A parsed map file: the DBC it names and the mapped signals and message checks."""

    path: Path
    dbc_path: Path
    inputs: dict[Quantity, SignalMap]
    setpoints: dict[Quantity, SignalMap]
    messages: dict[str, MessageChecks]

    @property
    def signals(self) -> list[SignalMap]:
        """Every mapped signal, inputs first."""
        return [*self.inputs.values(), *self.setpoints.values()]


def _field(data: dict[str, Any], key: str, where: str, kind: type, default: Any = None) -> Any:
    if key not in data:
        if default is not None:
            return default
        msg = f'{where}: missing field {key!r}'
        raise DriverError(msg)
    value = data[key]
    if kind is float and isinstance(value, int) and not isinstance(value, bool):
        value = float(value)
    if not isinstance(value, kind) or isinstance(value, bool):
        msg = f'{where}: {key} = {value!r} must be a {kind.__name__}'
        raise DriverError(msg)
    return value


def _signals(section: Any, setpoint: bool, path: Path) -> dict[Quantity, SignalMap]:
    name = 'setpoints' if setpoint else 'inputs'
    if not isinstance(section, dict):
        msg = f'{path}: {name} must be a mapping of quantity -> {{message, signal}}'
        raise DriverError(msg)
    allowed = SETPOINT_QUANTITIES if setpoint else (*SENSOR_QUANTITIES, *OPTIONAL_INPUTS)
    out = {}
    for key, entry in section.items():
        where = f'{path}: {name}.{key}'
        q = next((a for a in allowed if a.value == key), None)
        if q is None:
            msg = f'{where}: unknown quantity {key!r} (known: {", ".join(a.value for a in allowed)})'
            raise DriverError(msg)
        if not isinstance(entry, dict):
            msg = f'{where}: must be a mapping with message and signal'
            raise DriverError(msg)
        unknown = set(entry) - {'message', 'signal', 'unit', 'timeout_s'}
        if unknown:
            msg = f'{where}: unknown field(s) {", ".join(sorted(unknown))}'
            raise DriverError(msg)
        timeout = entry.get('timeout_s')
        if timeout is not None:
            timeout = _field(entry, 'timeout_s', where, float)
            if not (math.isfinite(timeout) and timeout > 0.0):
                msg = f'{where}: timeout_s = {timeout!r} must be a positive number of seconds'
                raise DriverError(msg)
        out[q] = SignalMap(
            q,
            setpoint,
            _field(entry, 'message', where, str),
            _field(entry, 'signal', where, str),
            _field(entry, 'unit', where, str, ''),
            timeout,
        )
    required = SETPOINT_QUANTITIES if setpoint else SENSOR_QUANTITIES
    missing = [q.value for q in required if q not in out]
    if missing:
        msg = f'{path}: {name} lacks {", ".join(missing)}'
        raise DriverError(msg)
    return out


def _messages(section: Any, path: Path) -> dict[str, MessageChecks]:
    if section is None:
        return {}
    if not isinstance(section, dict):
        msg = f'{path}: messages must be a mapping of message name -> checks'
        raise DriverError(msg)
    out = {}
    for name, entry in section.items():
        where = f'{path}: messages.{name}'
        if not isinstance(entry, dict):
            msg = f'{where}: must be a mapping (counter, crc, crc_algorithm, cycle_s)'
            raise DriverError(msg)
        unknown = set(entry) - {'counter', 'crc', 'crc_algorithm', 'cycle_s'}
        if unknown:
            msg = f'{where}: unknown field(s) {", ".join(sorted(unknown))}'
            raise DriverError(msg)
        algorithm = _field(entry, 'crc_algorithm', where, str, 'crc8_sae_j1850')
        if algorithm not in CRC_ALGORITHMS:
            msg = f'{where}: crc_algorithm = {algorithm!r} is unknown (known: {", ".join(CRC_ALGORITHMS)})'
            raise DriverError(msg)
        cycle = entry.get('cycle_s')
        if cycle is not None:
            cycle = _field(entry, 'cycle_s', where, float)
            if not (math.isfinite(cycle) and cycle > 0.0):
                msg = f'{where}: cycle_s = {cycle!r} must be a positive number of seconds'
                raise DriverError(msg)
        out[str(name)] = MessageChecks(
            _field(entry, 'counter', where, str, ''), _field(entry, 'crc', where, str, ''), algorithm, cycle
        )
    return out


def load_can_map(path: str | Path, dbc_path: str | Path | None = None) -> CanMap:
    """Read a map file; dbc_path overrides the DBC it names (relative names are relative to the map)."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except OSError as exc:
        msg = f'cannot read CAN map {path}: {exc.strerror or exc}'
        raise DriverError(msg) from exc
    except yaml.YAMLError as exc:
        msg = f'CAN map {path} is not valid YAML: {exc}'
        raise DriverError(msg) from exc
    if not isinstance(data, dict) or data.get('format') != FORMAT:
        found = data.get('format') if isinstance(data, dict) else None
        msg = f'{path}: format = {found!r}, expected {FORMAT!r}'
        raise DriverError(msg)
    dbc = Path(dbc_path) if dbc_path else path.parent / _field(data, 'dbc', str(path), str)
    return CanMap(
        path,
        dbc,
        _signals(data.get('inputs'), False, path),
        _signals(data.get('setpoints'), True, path),
        _messages(data.get('messages'), path),
    )


def crc8_sae_j1850(data: bytes) -> int:
    """CRC-8 SAE J1850 (polynomial 0x1D, initial 0xFF, final XOR 0xFF), as AUTOSAR's Crc_CalculateCRC8."""
    crc = 0xFF
    for byte in data:
        crc ^= byte
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc ^ 0xFF
