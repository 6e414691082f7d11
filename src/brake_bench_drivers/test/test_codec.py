"""Tests of the DBC codec of the bench frames."""

from __future__ import annotations

import pytest

from brake_bench_drivers.codec import BenchCodec, Quantity
from brake_bench_drivers.errors import DriverError


@pytest.mark.parametrize(
    ('quantity', 'value', 'resolution'),
    [
        (Quantity.PRESSURE, 3.912, 0.001),
        (Quantity.SPEED, 47.3, 0.1),
        (Quantity.TEMPERATURE, -12.3, 0.1),
        (Quantity.TEMPERATURE, 35.6, 0.1),
    ],
)
def test_sensor_frames_round_trip_within_resolution(
    codec: BenchCodec, quantity: Quantity, value: float, resolution: float
) -> None:
    """A sensor value encoded with the DBC decodes to itself within one bit."""
    frame_id, data = codec.encode(quantity, value, counter=7)
    frame = codec.decode(frame_id, data)
    assert frame.quantity is quantity
    assert not frame.is_setpoint
    assert frame.counter == 7
    assert frame.value == pytest.approx(value, abs=resolution / 2 + 1e-9)


def test_frame_ids_units_and_cycle_times(codec: BenchCodec) -> None:
    """The DBC defines the thesis gauge range, units and cycle times."""
    assert codec.frame_id(Quantity.PRESSURE) == 0x100
    assert codec.frame_id(Quantity.PRESSURE, setpoint=True) == 0x200
    span = codec.signal_range(Quantity.PRESSURE)
    assert (span.minimum, span.maximum, span.unit) == (0.0, 16.0, 'bar')
    assert codec.signal_range(Quantity.SPEED).unit == 'rpm'
    assert codec.signal_range(Quantity.TEMPERATURE).unit == 'degC'
    assert codec.cycle_time_s(Quantity.PRESSURE) == pytest.approx(0.010)
    assert codec.cycle_time_s(Quantity.TEMPERATURE) == pytest.approx(0.100)


def test_setpoint_frames_decode_as_setpoints(codec: BenchCodec) -> None:
    """Setpoint frames are flagged as setpoints, not sensor readings."""
    frame = codec.decode(*codec.encode(Quantity.SPEED, 55.0, 3, setpoint=True))
    assert frame.is_setpoint
    assert frame.value == pytest.approx(55.0)


def test_unknown_id_is_refused_naming_it(codec: BenchCodec) -> None:
    """An id outside the DBC is an error that names the id."""
    with pytest.raises(DriverError, match='0x7F0'):
        codec.decode(0x7F0, bytes(8))


def test_short_frame_is_refused_naming_frame_and_length(codec: BenchCodec) -> None:
    """A frame with the wrong data length is refused with its name and both lengths."""
    with pytest.raises(DriverError, match=r'LINE_PRESSURE.*1 data bytes.*4'):
        codec.decode(0x100, b'\x01')


def test_out_of_range_encode_names_signal(codec: BenchCodec) -> None:
    """Encoding 17 bar (beyond the DBC's 16 bar) names the signal; NaN too."""
    with pytest.raises(DriverError, match=r'PressureSetpoint = 17'):
        codec.encode(Quantity.PRESSURE, 17.0, 0, setpoint=True)
    with pytest.raises(DriverError, match=r'not finite'):
        codec.encode(Quantity.SPEED, float('nan'), 0)


def test_missing_dbc_is_a_clear_error(tmp_path) -> None:
    """A missing DBC file is named in the error."""
    with pytest.raises(DriverError, match=r'nope\.dbc'):
        BenchCodec(tmp_path / 'nope.dbc')
