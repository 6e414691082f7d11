"""A differently named DBC with its CAN map drives the simulated plant end to end, over real DDS and CAN frames."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from brake_bench_ros.testing import write_params_file

pytestmark = pytest.mark.dds

MODULE = 'brake_bench_drivers.nodes.bench_drivers'
DYNO_MAP = Path(__file__).resolve().parents[1] / 'data' / 'dyno_map.yaml'


def _stamp(msg: Any) -> float:
    return msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9


def _status(diag_msgs: list[Any], name: str) -> Any | None:
    for array in reversed(diag_msgs):
        for status in array.status:
            if status.name == name:
                return status
    return None


def _value(status: Any, key: str) -> str:
    return next(kv.value for kv in status.values if kv.key == key)


def test_dyno_map_drives_the_plant(ros, nodes, tmp_path: Path) -> None:
    """Setpoints go out in the dyno's command frame; its multiplexed kPa/K pages and 1/min frame come back."""
    from diagnostic_msgs.msg import DiagnosticArray
    from std_msgs.msg import UInt32

    from brake_bench_msgs.msg import OperatingPoint
    from brake_bench_msgs.srv import SetSetpoints

    params = write_params_file(
        tmp_path / 'bench_drivers.yaml',
        {
            'bench_drivers': {
                'seed': 1,
                'real_time_factor': 3.0,
                'publish_clock': True,
                'truth_model': 'instability_map',
            },
            'can_driver': {'backend': 'sim', 'can_map': str(DYNO_MAP), 'pressure_max_bar': 10.0},
            'daq_driver': {'backend': 'sim', 'sample_rate_hz': 20000.0},
        },
    )
    diag = ros.subscribe('/diagnostics', DiagnosticArray)
    ops = ros.subscribe('/bench/operating_point', OperatingPoint)
    stops = ros.subscribe('/bench/stop_number', UInt32)
    nodes.start(MODULE, 'bench_drivers', params_file=params)
    ros.wait_for_service('/bench/set_setpoints', SetSetpoints, timeout=30.0)
    ok = ros.call('/bench/set_setpoints', SetSetpoints, SetSetpoints.Request(pressure_bar=3.9, speed_rpm=50.0))
    assert ok.accepted
    start = _stamp(ops.wait_for(1, timeout=20.0)[-1])
    held = ops.wait_for(lambda m: _stamp(m[-1]) > start + 4.0, timeout=60.0)
    late = [o for o in held if _stamp(o) > start + 3.0]
    assert np.median([o.pressure_bar for o in late]) == pytest.approx(3.9, abs=0.1)
    assert np.median([o.speed_rpm for o in late]) == pytest.approx(50.0, abs=1.0)
    assert all(20.0 < o.disc_temperature_c < 60.0 for o in late)  # from kelvin
    assert not late[-1].stale
    # the dyno's stop number (page 2 of the status frame): the plant's first brake application
    assert stops.wait_for(lambda m: m[-1].data == 1, timeout=10.0)[0].data in (0, 1)

    def ok_reports(m: list[Any]) -> bool:
        names = ('pressure', 'speed', 'temperature')
        return all((st := _status(m, f'can_driver: {n}')) is not None and st.level == b'\x00' for n in names)

    msgs = diag.wait_for(ok_reports, timeout=20.0)
    for name, rate in (('pressure', 100.0), ('speed', 50.0), ('temperature', 100.0)):
        status = _status(msgs, f'can_driver: {name}')
        assert float(_value(status, 'rate_frames_per_s')) == pytest.approx(rate, rel=0.05)
        assert [_value(status, f'{k}_total') for k in ('dropped', 'malformed', 'out_of_range')] == ['0', '0', '0']
    bus = _status(msgs, 'can_driver: bus')
    assert _value(bus, 'unknown_frames_total') == '0'
    assert _value(bus, 'malformed_frames_total') == '0'
