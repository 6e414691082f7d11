"""The CAN signal map: a differently named DBC (multiplexed, kPa, kelvin, 1/min, CRC) decoded to bench units."""

from __future__ import annotations

from pathlib import Path

import pytest

from brake_bench_drivers.can_inputs import CanInputs
from brake_bench_drivers.can_map import crc8_sae_j1850
from brake_bench_drivers.codec import BenchCodec, Quantity
from brake_bench_drivers.errors import DriverError

DATA = Path(__file__).parent / 'data'
DYNO_MAP = DATA / 'dyno_map.yaml'


@pytest.fixture(scope='module')
def dyno() -> BenchCodec:
    """The test dyno's codec."""
    return BenchCodec(DYNO_MAP)


def test_crc8_sae_j1850_check_value() -> None:
    """CRC-8 SAE J1850 of '123456789' is 0x4B (its catalogued check value)."""
    assert crc8_sae_j1850(b'123456789') == 0x4B


def test_units_are_converted_to_the_bench_units(dyno: BenchCodec) -> None:
    """Units convert to the bench's: kPa -> bar, K -> degC, 1/min -> rpm, each within the DBC's resolution."""
    for quantity, value, resolution in ((Quantity.PRESSURE, 3.9, 0.001), (Quantity.TEMPERATURE, 35.0, 0.1)):
        frame = dyno.decode(*dyno.encode(quantity, value, counter=3))
        assert frame.quantity is quantity
        assert frame.value == pytest.approx(value, abs=resolution / 2 + 1e-9)
    frame = dyno.decode(*dyno.encode(Quantity.SPEED, 47.3, counter=200))
    assert (frame.value, frame.unit, frame.counter, frame.counter_modulo) == (pytest.approx(47.25), 'rpm', 200, 256)
    assert dyno.signal_range(Quantity.PRESSURE) == pytest.approx(
        type(dyno.signal_range(Quantity.PRESSURE))(0, 16, 'bar')
    )
    span = dyno.signal_range(Quantity.TEMPERATURE)
    assert (span.minimum, span.maximum, span.unit) == (pytest.approx(-273.15), pytest.approx(926.85), 'degC')


def test_multiplexed_pages_carry_one_quantity_each(dyno: BenchCodec) -> None:
    """Pages of one message id decode to their own quantity; the page's counters are tracked apart."""
    ids = {dyno.frame_id(q) for q in (Quantity.PRESSURE, Quantity.TEMPERATURE, Quantity.STOP_NUMBER)}
    assert ids == {0x500}
    frames = dyno.decode_all(*dyno.encode(Quantity.STOP_NUMBER, 7, counter=1))
    assert [(f.quantity, f.value, f.message) for f in frames] == [(Quantity.STOP_NUMBER, 7.0, 'BrkSys_Status[2]')]
    assert dyno.sensor_groups() == [
        (Quantity.PRESSURE,),
        (Quantity.TEMPERATURE,),
        (Quantity.STOP_NUMBER,),
        (Quantity.SPEED,),
    ]


def test_both_setpoints_travel_in_one_frame(dyno: BenchCodec) -> None:
    """The dyno's command frame carries pressure and speed requests together."""
    ((frame_id, data),) = dyno.encode_setpoints({Quantity.PRESSURE: 4.2, Quantity.SPEED: 60.0}, counter=5)
    assert frame_id == 0x600
    frames = {f.quantity: f for f in dyno.decode_all(frame_id, data)}
    assert frames[Quantity.PRESSURE].value == pytest.approx(4.2)
    assert frames[Quantity.SPEED].value == pytest.approx(60.0)
    assert all(f.is_setpoint for f in frames.values())


def test_crc_mismatch_is_malformed_and_counted(dyno: BenchCodec) -> None:
    """A frame whose CRC does not match is refused naming message and both CRCs; the input counts it."""
    frame_id, data = dyno.encode(Quantity.PRESSURE, 3.0, counter=0)
    bad = bytes(data[:2]) + bytes([data[2] ^ 0x01]) + bytes(data[3:])
    with pytest.raises(DriverError, match=r'BrkSys_Status \(0x500\): CRC 0x[0-9A-F]{2}, computed'):
        dyno.decode(frame_id, bad)
    inputs = CanInputs(dyno)
    (fault,) = inputs.on_frame(frame_id, bad, 1.0)
    assert fault.kind == 'malformed'
    assert Quantity.PRESSURE not in inputs.values


def test_counter_jump_and_timeouts(dyno: BenchCodec) -> None:
    """A page's counter jump counts lost frames of that quantity; the map's timeout sets the staleness limit."""
    inputs = CanInputs(dyno, stale_cycles=10.0)
    assert inputs.health[Quantity.TEMPERATURE].stale_after_s == pytest.approx(0.5)  # timeout_s in the map
    assert inputs.health[Quantity.PRESSURE].stale_after_s == pytest.approx(0.1)  # 10 x 10 ms
    assert inputs.on_frame(*dyno.encode(Quantity.PRESSURE, 3.0, counter=14), 1.00) == []
    assert inputs.on_frame(*dyno.encode(Quantity.TEMPERATURE, 40.0, counter=2), 1.00) == []
    (fault,) = inputs.on_frame(*dyno.encode(Quantity.PRESSURE, 3.1, counter=1), 1.01)  # 15, 0 lost
    assert (fault.kind, fault.where) == ('dropped', 'pressure')
    assert '2 pressure frame(s) lost' in fault.detail
    assert inputs.values[Quantity.PRESSURE] == pytest.approx(3.1)
    assert inputs.values[Quantity.TEMPERATURE] == pytest.approx(40.0, abs=0.051)  # 0.1 K per bit


@pytest.mark.parametrize(
    ('text', 'match'),
    [
        ('format: nope\n', r"format = 'nope', expected 'brake_bench can map 1'"),
        (
            'dbc: dyno.dbc\nformat: brake_bench can map 1\ninputs: {pressure: {message: M}}\n',
            r"inputs.pressure: missing field 'signal'",
        ),
        (
            'format: brake_bench can map 1\ndbc: dyno.dbc\ninputs: {torque: {message: M, signal: S}}\n',
            r'unknown quantity',
        ),
    ],
)
def test_bad_maps_are_refused_naming_file_and_field(tmp_path: Path, text: str, match: str) -> None:
    """A bad map names the file and the field at fault."""
    path = tmp_path / 'bad_map.yaml'
    path.write_text(text)
    with pytest.raises(DriverError, match=match) as info:
        BenchCodec(path)
    assert str(path) in str(info.value)


def test_map_naming_a_signal_the_dbc_lacks(tmp_path: Path) -> None:
    """A mapped signal missing from the DBC is named with its frame and the map field."""
    text = (
        (DYNO_MAP.read_text())
        .replace('signal: RollSpd', 'signal: RollSpeed')
        .replace('dbc: dyno.dbc', f'dbc: {DATA / "dyno.dbc"}')
    )
    path = tmp_path / 'map.yaml'
    path.write_text(text)
    with pytest.raises(DriverError, match=r'frame Dyno_Speed lacks signal RollSpeed \(map.yaml: inputs.speed\)'):
        BenchCodec(path)


def test_unknown_unit_is_refused(tmp_path: Path) -> None:
    """A DBC unit the map cannot convert (here forced to 'furlong') is refused naming it."""
    text = (
        DYNO_MAP.read_text()
        .replace('signal: RollSpd}', 'signal: RollSpd, unit: furlong}')
        .replace('dbc: dyno.dbc', f'dbc: {DATA / "dyno.dbc"}')
    )
    path = tmp_path / 'map.yaml'
    path.write_text(text)
    with pytest.raises(DriverError, match=r"inputs.speed: unit 'furlong' cannot be converted to rpm"):
        BenchCodec(path)


def test_bench_dbc_is_one_such_map(codec: BenchCodec) -> None:
    """The bench's own DBC is read through config/can/bench_map.yaml: the same ids and counters as before."""
    assert codec.map.path.name == 'bench_map.yaml'
    assert codec.inputs == (Quantity.PRESSURE, Quantity.SPEED, Quantity.TEMPERATURE)
    assert codec.frame_id(Quantity.SPEED, setpoint=True) == 0x201
    assert len(codec.encode_setpoints({Quantity.PRESSURE: 1.0, Quantity.SPEED: 2.0}, 0)) == 2
