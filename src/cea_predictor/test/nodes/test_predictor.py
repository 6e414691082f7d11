"""The predictor node as a real process over DDS: live predictions at the operating point, the query service."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from cea_predictor.table import CeaTable, sweep

pytestmark = pytest.mark.dds

AXES = {
    'pressure_bar': [2.0, 3.0, 4.0, 5.0],
    'speed_rpm': [0.0, 100.0],
    'mu': [0.3, 0.4, 0.5],
    'disc_temperature_c': [20.0, 60.0],
}


@pytest.fixture(scope='module')
def table_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A small engine table on disk."""
    return sweep(AXES).save(tmp_path_factory.mktemp('cea') / 'small.npz')


def _request(p: float, s: float, t: float, mu: float):
    from brake_bench_msgs.srv import QueryCea

    req = QueryCea.Request()
    req.pressure_bar, req.speed_rpm, req.disc_temperature_c, req.mu = p, s, t, mu
    return req


def test_predicts_at_the_operating_point_and_answers_queries(ros, nodes, table_file: Path) -> None:
    """Published predictions and service answers equal the in-process lookup; bad queries are refused."""
    from brake_bench_msgs.msg import CeaPrediction, OperatingPoint
    from brake_bench_msgs.srv import QueryCea
    from brake_bench_ros.topics import QOS_EVENTS, Topics

    table = CeaTable.load(table_file)
    nodes.start('cea_predictor.nodes.predictor', 'cea_predictor', params={'table_path': str(table_file)})
    ros.wait_for_service(Topics.CEA_QUERY, QueryCea, timeout=60.0)
    ros.wait_for_subscriber(Topics.OPERATING_POINT, timeout=30.0)
    preds = ros.subscribe(Topics.CEA_PREDICTION, CeaPrediction, QOS_EVENTS)
    ros.wait_for_topic(Topics.CEA_PREDICTION)

    points = [(3.5, 45.0, 35.0, False), (4.0, 0.0, 20.0, False), (7.0, 45.0, 35.0, False), (4.0, 45.0, 35.0, True)]
    for p, s, t, stale in points:
        msg = OperatingPoint()
        msg.pressure_bar, msg.speed_rpm, msg.disc_temperature_c, msg.stale = p, s, t, stale
        ros.publish(Topics.OPERATING_POINT, msg, QOS_EVENTS)
    got = preds.wait_for(3, timeout=30.0)
    assert len(got) == 3  # the stale point is not predicted
    for msg, (p, s, t, _) in zip(got, points[:3], strict=True):
        ref = table.lookup(p, s, t, None)
        assert msg.table_id == table.table_id
        assert (msg.pressure_bar, msg.speed_rpm, msg.disc_temperature_c, msg.mu) == (p, s, t, 0.4)
        assert msg.outside_grid == ref.outside_grid
        assert msg.grid_distance == pytest.approx(ref.grid_distance)
        assert [m.frequency_hz for m in msg.unstable_modes] == pytest.approx([m.frequency_hz for m in ref.unstable])
        assert [m.label for m in msg.unstable_modes] == [m.label for m in ref.unstable]
    assert got[1].grid_distance == 0.0
    assert got[2].outside_grid and len(got[2].unstable_modes) == 0

    ok = ros.call(Topics.CEA_QUERY, QueryCea, _request(4.0, 45.0, 35.0, 0.5))
    assert ok.accepted and ok.prediction.mu == 0.5
    ref = table.lookup(4.0, 45.0, 35.0, 0.5)
    assert [m.real_part_per_s for m in ok.prediction.unstable_modes] == pytest.approx(
        [m.real_part_per_s for m in ref.unstable]
    )
    default_mu = ros.call(Topics.CEA_QUERY, QueryCea, _request(4.0, 45.0, 35.0, math.nan))
    assert default_mu.accepted and default_mu.prediction.mu == 0.4
    outside = ros.call(Topics.CEA_QUERY, QueryCea, _request(4.0, 45.0, 35.0, 0.7))
    assert outside.accepted and outside.prediction.outside_grid and not outside.prediction.unstable_modes
    for req, field in (
        (_request(math.nan, 45.0, 35.0, 0.4), 'pressure_bar'),
        (_request(4.0, -5.0, 35.0, 0.4), 'speed_rpm'),
        (_request(4.0, 45.0, math.inf, 0.4), 'disc_temperature_c'),
        (_request(4.0, 45.0, 35.0, 3.0), 'mu'),
    ):
        refused = ros.call(Topics.CEA_QUERY, QueryCea, req)
        assert not refused.accepted and field in refused.reason


def test_a_missing_table_exits_2_naming_it(tmp_path: Path) -> None:
    """A table_path that does not exist ends the node at start-up with exit code 2 and one line naming it."""
    import os
    import subprocess
    import sys

    missing = tmp_path / 'nope.npz'
    proc = subprocess.run(
        [sys.executable, '-m', 'cea_predictor.nodes.predictor', '--ros-args', '-p', f'table_path:={missing}'],
        capture_output=True,
        text=True,
        timeout=120,
        env=dict(os.environ),
        check=False,
    )
    assert proc.returncode == 2, proc.stderr
    assert f'cea_predictor: table_path {missing} does not exist' in proc.stderr
    assert 'Traceback' not in proc.stderr


def test_an_idle_bench_is_not_warned_about_and_a_problem_once(ros, nodes, table_file: Path) -> None:
    """20 operating points at 0 bar (brake released): no warning; 5 with NaN speed: one warning, not five."""
    from brake_bench_msgs.msg import CeaPrediction, OperatingPoint
    from brake_bench_ros.topics import QOS_EVENTS, Topics

    proc = nodes.start('cea_predictor.nodes.predictor', 'cea_predictor', params={'table_path': str(table_file)})
    ros.wait_for_subscriber(Topics.OPERATING_POINT, timeout=30.0)
    preds = ros.subscribe(Topics.CEA_PREDICTION, CeaPrediction, QOS_EVENTS)
    ros.wait_for_topic(Topics.CEA_PREDICTION)
    for p, s in [(0.0, 45.0)] * 20 + [(4.0, math.nan)] * 5 + [(4.0, 45.0)]:
        msg = OperatingPoint()
        msg.pressure_bar, msg.speed_rpm, msg.disc_temperature_c = p, s, 35.0
        ros.publish(Topics.OPERATING_POINT, msg, QOS_EVENTS)
    assert len(preds.wait_for(1, timeout=30.0)) == 1  # the last point: everything before it was handled
    log = proc.log_text()
    assert 'pressure_bar' not in log
    assert log.count('operating point not predicted: speed_rpm') == 1


def test_model_path_predicts_on_that_brake(ros, nodes) -> None:
    """With model_path and no table_path the node sweeps the default grid on that brake file and answers from it."""
    from brake_bench_msgs.srv import QueryCea
    from brake_bench_ros.topics import Topics
    from cea_predictor.conditions import OperatingConditions
    from cea_predictor.engine import solve
    from cea_predictor.model import BrakeModel

    brake = Path(__file__).parents[1] / 'data' / 'second_brake.yaml'
    nodes.start('cea_predictor.nodes.predictor', 'cea_predictor', params={'model_path': str(brake)})
    ros.wait_for_service(Topics.CEA_QUERY, QueryCea, timeout=300.0)
    got = ros.call(Topics.CEA_QUERY, QueryCea, _request(4.0, 0.0, 35.0, 0.4))
    want = solve(OperatingConditions(4.0, 0.0, 0.4, 35.0), model=BrakeModel.load(brake)).unstable
    thesis = solve(OperatingConditions(4.0, 0.0, 0.4, 35.0)).unstable
    assert got.accepted
    freqs = [m.frequency_hz for m in got.prediction.unstable_modes]
    assert freqs == pytest.approx([m.frequency_hz for m in want], rel=1e-6)
    assert len(freqs) != len(thesis) or freqs != pytest.approx([m.frequency_hz for m in thesis], rel=1e-3)
