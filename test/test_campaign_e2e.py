"""End to end on the simulated bench: matrix to completion, interlocks, recorder kill, playback through the detector.

Each test brings up part of the real graph from config/bench.yaml (each node its own process, sim time faster
than real time) and drives it only through the controller's services, as an operator would.
"""

from __future__ import annotations

import collections
import re
import signal
import time
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from sensor_msgs.msg import FluidPressure

from brake_bench.bag import read_messages, topics_in
from brake_bench.bringup import Graph, load_bringup
from brake_bench.campaign.session import BenchSession, prepare_params
from brake_bench.recording.runlog import read_index
from brake_bench.testing.bench import (
    installed_nodes,
    recording_index,
    simulated_bench,
    wait_events_ended_and_recorded,
)
from brake_bench_msgs.msg import SquealEvent
from brake_bench_msgs.srv import SetSetpoints
from brake_bench_ros.processes import NodeProcess, NodeSpec, node_command
from brake_bench_ros.testing import wait_until

pytestmark = pytest.mark.dds

REPO = Path(__file__).resolve().parents[1]
RATE = 2.0  # simulated seconds per wall second (the plant alone manages ~4x here)
SLIM = ('bench_drivers', 'bench_controller', 'bench_recorder')
WITH_DETECTOR = (*SLIM, 'squeal_detector')
BENCH_TOPICS = (
    '/bench/audio',
    '/bench/vibration',
    '/bench/operating_point',
    '/bench/pressure',
    '/bench/disc_temperature',
    '/bench/status',
    '/diagnostics',
    '/clock',
)


@contextmanager
def bench_graph(
    tmp_path: Path,
    ros: Any,
    nodes: Sequence[str] = SLIM,
    overrides: dict[str, dict[str, Any]] | None = None,
    rate: float = RATE,
) -> Iterator[tuple[Graph, BenchSession, Path]]:
    """Bring up the named nodes of config/bench.yaml on the simulated bench; stop all at the end.

    The controller looks matrix names up in tmp_path/matrices (the tests' own) and config/matrices.
    """
    out = tmp_path / 'bench'
    overrides = dict(overrides or {})
    overrides['bench_controller'] = {
        'matrix_dirs': [str(tmp_path / 'matrices'), ''],
        **overrides.get('bench_controller', {}),
    }
    with simulated_bench(ros, out, nodes, rate=rate, overrides=overrides, config=REPO / 'config' / 'bench.yaml') as (
        graph,
        session,
    ):
        yield graph, session, out


def _process(graph: Graph, name: str) -> NodeProcess:
    return next(p for p in graph.processes if p.spec.name == name)


def _long_hold_matrix(tmp_path: Path, hold_s: float = 300.0) -> str:
    """Write long_hold.yaml into the tests' matrix folder; returns its name."""
    (tmp_path / 'matrices').mkdir(exist_ok=True)
    path = tmp_path / 'matrices' / 'long_hold.yaml'
    path.write_text(
        yaml.safe_dump(
            {
                'name': 'long_hold',
                'defaults': {
                    'settle_time_s': 0.5,
                    'settle_tolerance_rpm': 3.0,
                    'hold_s': hold_s,
                    'apply_rate_bar_per_s': 4.0,
                },
                'steps': [{'speed_rpm': 45, 'pressure_bar': 3.0}],
            }
        )
    )
    return 'long_hold'


def _wait_state(session: BenchSession, run_id: str, state: str, timeout_s: float = 60.0) -> Any:
    reached: list[Any] = []

    def seen() -> bool:
        for status in list(session.statuses):
            if status.run_id == run_id and status.state_name == state:
                reached.append(status)
                return True
            if status.run_id == run_id and status.state_name in {'DONE', 'STOPPED', 'FAULT'}:
                msg = f'run {run_id} ended {status.state_name} before reaching {state}: {status.message}'
                raise AssertionError(msg)
        return False

    wait_until(seen, timeout_s, f'run {run_id} to reach {state}')
    return reached[0]


def _outcomes(recording: Path, run_id: str) -> list[str]:
    """The outcome states of a run's steps in the index of a recording being written."""
    steps = recording_index(recording).get('steps', [])
    return [str(s['outcome']).partition(':')[0] for s in steps if s['run_id'] == run_id]


def _chunk_gaps(recording: Path) -> dict[str, tuple[int, int]]:
    """Per signal topic: (chunks, gaps in first_sample_index)."""
    chunks: dict[str, list[tuple[int, int]]] = collections.defaultdict(list)
    for m in read_messages(recording, ['/bench/audio', '/bench/vibration']):
        chunks[m.topic].append((m.msg.first_sample_index, len(m.msg.data)))
    out = {}
    for topic, items in chunks.items():
        a = np.array(items)
        out[topic] = (len(a), int(np.sum(a[1:, 0] != a[:-1, 0] + a[:-1, 1])))
    return out


def _daq_drops(recording: Path) -> dict[str, str]:
    """The DAQ driver's last reported dropped-chunk totals per channel (from the recorded /diagnostics)."""
    out: dict[str, str] = {}
    for m in read_messages(recording, ['/diagnostics']):
        for status in m.msg.status:
            for kv in status.values:
                if kv.key == 'dropped_total' and status.name.startswith('daq_driver'):
                    out[status.name] = kv.value
    return out


def _ended_events(messages: Sequence[Any]) -> list[tuple[str, float, float, float]]:
    """(channel, start [s], end [s], frequency [Hz]) of every ended squeal event, in order."""

    def t(stamp: Any) -> float:
        return stamp.sec + stamp.nanosec * 1e-9

    return sorted(
        (m.channel, round(t(m.start), 3), round(t(m.end), 3), round(m.frequency_hz, 1))
        for m in messages
        if m.state == m.STATE_ENDED
    )


# --------------------------------------------------------------------------------------------------------------
def test_demo_matrix_runs_to_completion_and_the_bag_holds_everything_gap_free(ros, tmp_path: Path) -> None:
    """The demo matrix on the whole graph ends DONE; the bag is closed complete, holds every topic, chunks gap-free."""
    with bench_graph(tmp_path, ros, (*WITH_DETECTOR, 'cea_predictor')) as (_graph, session, out):
        final = session.run_matrix('demo', 'e2e_done', timeout_s=240.0)
        assert final.state_name == 'DONE', final.message
        assert final.step_count == 4
        wait_until(lambda: _outcomes(out / 'recording', 'e2e_done')[-1:] == ['DONE'], 60.0, 'DONE in the index')
    recording = out / 'recording'
    index = read_index(recording)
    assert index['complete'] is True
    assert all(split['first_ns'] > 0 for split in index['splits'])  # every message stamped with bench time
    topics = topics_in(recording)
    running = installed_nodes(out / 'params.yaml')
    expected = [
        *BENCH_TOPICS,
        *(['/bench/squeal/peaks', '/bench/squeal/events'] if 'squeal_detector' in running else []),
        *(['/bench/cea/prediction'] if 'cea_predictor' in running else []),
    ]
    for topic in expected:
        assert topic in topics, f'{topic} not recorded; got {sorted(topics)}'
    gaps = _chunk_gaps(recording)
    for topic in ('/bench/audio', '/bench/vibration'):
        count, n_gaps = gaps[topic]
        assert count > 100
        assert n_gaps == 0, f'{topic}: {n_gaps} gaps in {count} chunks; drivers report {_daq_drops(recording)}'
    steps = [s for s in index['steps'] if s['run_id'] == 'e2e_done']
    assert [s['step_index'] for s in steps] == [0, 1, 2, 3]
    assert steps[-1]['outcome'].startswith('DONE')
    assert all('HOLDING' in s['states'] for s in steps)
    statuses = [m.msg for m in read_messages(recording, ['/bench/status']) if m.msg.run_id == 'e2e_done']
    assert {s.step_index for s in statuses} == {0, 1, 2, 3}


def test_killed_driver_stops_the_run_within_a_second(ros, tmp_path: Path) -> None:
    """SIGKILL of the simulated bench mid-hold: /clock stops, the controller's watchdog faults the run."""
    with bench_graph(tmp_path, ros) as (graph, session, _out):
        run_id = session.start(_long_hold_matrix(tmp_path), 'e2e_kill')
        _wait_state(session, run_id, 'HOLDING')
        killed_at = time.monotonic()
        _process(graph, 'bench_drivers').signal(signal.SIGKILL)
        fault = _wait_state(session, run_id, 'FAULT', timeout_s=10.0)
        latency = time.monotonic() - killed_at
        print(f'driver killed -> FAULT seen after {latency:.2f} s wall: {fault.message}')
        assert fault.pressure_setpoint_bar == 0.0 and fault.speed_setpoint_rpm == 0.0
        stopped = re.search(
            r'sim clock stopped: /clock has not advanced for ([0-9.]+) s \(limit ([0-9.]+) s', fault.message
        )
        if stopped is not None:  # tripped within a second of the watchdog's limit
            assert float(stopped.group(1)) < float(stopped.group(2)) + 1.0, fault.message
        else:
            assert 'set_setpoints is not available' in fault.message, fault.message


def test_frozen_temperature_sensor_stops_the_run(ros, tmp_path: Path) -> None:
    """The IR thermometer stops sending mid-hold (drivers' staged fault): FAULT naming the temperature input."""
    overrides = {'bench_drivers': {'inject_faults': ['mute_temperature@60.0']}}
    with bench_graph(tmp_path, ros, overrides=overrides) as (_graph, session, _out):
        run_id = session.start(_long_hold_matrix(tmp_path), 'e2e_frozen')
        _wait_state(session, run_id, 'HOLDING')
        fault = _wait_state(session, run_id, 'FAULT', timeout_s=60.0)
        print(f'frozen temperature -> {fault.message}')
        assert 'temperature' in fault.message, fault.message
        assert fault.pressure_setpoint_bar == 0.0 and fault.speed_setpoint_rpm == 0.0
        own = re.search(r'no message for ([0-9.]+) s \(limit ([0-9.]+) s', fault.message)
        if own is not None:  # the controller's own staleness limit (wall time): tripped within a second of it
            assert float(own.group(1)) < float(own.group(2)) + 1.0, fault.message


def _stamp_s(stamp: Any) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


def test_foreign_commands_cannot_exceed_the_limits_and_fault_the_run(ros, tmp_path: Path) -> None:
    """Rogue setpoints above the limits are refused idle and in a run; accepted foreign ones warn or fault.

    9.5 bar / 390 rpm is refused by the drivers in every state; a foreign command they accept is warned about
    outside a run and faults a run within 1 s of bench time, naming it. The plant never exceeds 8 bar.
    """
    from diagnostic_msgs.msg import DiagnosticArray

    overrides = {'bench_controller': {'setpoint_refresh_s': 1000.0}}  # the controller does not re-command
    pressure = ros.subscribe('/bench/pressure', FluidPressure)
    diagnostics = ros.subscribe('/diagnostics', DiagnosticArray)
    # real time: bench time is wall time, so "within 1 s" is the operator's second
    with bench_graph(tmp_path, ros, overrides=overrides, rate=1.0) as (_graph, session, out):
        rogue = SetSetpoints.Request(pressure_bar=9.5, speed_rpm=390.0, caller='intruder')
        idle = session.call('/bench/set_setpoints', SetSetpoints, rogue)
        assert not idle.accepted and 'outside the bench limits [0, 8] bar' in idle.reason, idle.reason
        harmless = SetSetpoints.Request(pressure_bar=0.0, speed_rpm=0.0, caller='intruder')
        assert session.call('/bench/set_setpoints', SetSetpoints, harmless).accepted

        def controller_warning(arrays: list[Any]) -> bool:
            return any(
                st.name == 'bench_controller: commands' and st.level == b'\x01' and 'from intruder' in st.message
                for a in arrays
                for st in a.status
            )

        diagnostics.wait_for(controller_warning, timeout=30.0)
        run_id = session.start(_long_hold_matrix(tmp_path), 'e2e_foreign')
        _wait_state(session, run_id, 'HOLDING')
        during = session.call('/bench/set_setpoints', SetSetpoints, rogue)
        assert not during.accepted, during.reason
        assert _wait_state(session, run_id, 'HOLDING').state_name == 'HOLDING'  # a refused command changes nothing
        foreign = SetSetpoints.Request(pressure_bar=0.0, speed_rpm=45.0, caller='intruder')
        assert session.call('/bench/set_setpoints', SetSetpoints, foreign).accepted
        fault = _wait_state(session, run_id, 'FAULT', timeout_s=30.0)
        assert 'accepted setpoints not commanded by the controller: 0 bar, 45 rpm from intruder' in fault.message

        def accepted_report(arrays: list[Any]) -> Any:
            for array in arrays:
                for st in array.status:
                    values = {kv.key: kv.value for kv in st.values}
                    ours = (
                        values.get('last_command_caller') == 'intruder' and values['last_command_speed_rpm'] == '45.0'
                    )
                    if st.name == 'can_driver: setpoints' and ours:
                        return array
            return None

        report = accepted_report(diagnostics.wait_for(lambda m: accepted_report(m) is not None, timeout=30.0))
        latency_s = _stamp_s(fault.header.stamp) - _stamp_s(report.header.stamp)
        print(f'foreign command accepted -> FAULT after {latency_s:.3f} s of bench time: {fault.message}')
        # the controller's sim clock follows /clock (every 20 ms of bench time), a tick behind the drivers' own
        assert -0.05 < latency_s < 1.0
        pressure.wait_for(lambda ms: bool(ms) and ms[-1].fluid_pressure < 0.3e5, timeout=30.0)
    readings = [m.msg.fluid_pressure / 1e5 for m in read_messages(out / 'recording', ['/bench/pressure'])]
    assert readings and max(readings) < 8.0  # never above the interlock limit, whoever commanded


def test_recorder_killed_hard_leaves_a_readable_recording(ros, tmp_path: Path) -> None:
    """SIGKILL of the recorder mid-run: the closed splits read with rosbags, gap-free, losing at most one split."""
    overrides = {'bench_recorder': {'split_s': 1.0}}
    with bench_graph(tmp_path, ros, overrides=overrides) as (graph, session, out):
        run_id = session.start(_long_hold_matrix(tmp_path), 'e2e_rec_kill')
        _wait_state(session, run_id, 'HOLDING')
        wait_until(lambda: len(recording_index(out / 'recording').get('splits', [])) >= 3, 60.0, '3 closed splits')
        recorder = _process(graph, 'bench_recorder')
        recorder.signal(signal.SIGKILL)
        recorder.popen.wait(timeout=10)
        session.stop('test done')
    recording = out / 'recording'
    index = read_index(recording)
    assert index['complete'] is False
    assert len(index['splits']) >= 3
    gaps = _chunk_gaps(recording)
    count, n_gaps = gaps['/bench/audio']
    assert count > 50 and n_gaps == 0
    assert '/bench/status' in topics_in(recording)


def test_playback_through_the_detector_gives_the_live_events(ros, tmp_path: Path) -> None:
    """The recording played back (with /clock) into a fresh detector yields the same squeal events as live."""
    with bench_graph(tmp_path, ros, WITH_DETECTOR) as (_graph, session, out):
        live_events = ros.subscribe('/bench/squeal/events', SquealEvent)
        final = session.run_matrix('demo', 'e2e_play', timeout_s=240.0)
        assert final.state_name == 'DONE', final.message
        if 'squeal_detector' in installed_nodes(out / 'params.yaml'):
            wait_events_ended_and_recorded(live_events, out / 'recording')
    if 'squeal_detector' not in installed_nodes(out / 'params.yaml'):
        pytest.skip('squeal_detector node not installed')
    recording = out / 'recording'
    live = _ended_events([m.msg for m in read_messages(recording, ['/bench/squeal/events'])])
    assert live, 'the demo matrix squeals at 3.8-4.0 bar; the live run recorded no ended event'

    replay = tmp_path / 'replay'
    params, _ = prepare_params(
        REPO / 'config' / 'bench.yaml',
        replay,
        rate=RATE,
        seed=0,
        overrides={
            'bench_player': {
                'bag': str(recording),
                'rate': 2.0,
                'wait_for_subscribers': ['/bench/audio', '/bench/vibration', '/bench/operating_point'],
            }
        },
    )
    events = ros.subscribe('/bench/squeal/events', SquealEvent)
    config = load_bringup(params, only=['squeal_detector'])
    graph = Graph(config, replay / 'logs', extra_ros_args=['-p', 'use_sim_time:=true'])
    graph.start()
    try:
        assert not graph.wait_ready(lambda names: names & set(ros.node.get_node_names()), 60.0)
        spec = NodeSpec('bench_player', 'brake_bench.nodes.player')
        player = NodeProcess(spec, node_command(spec, params), replay / 'logs' / 'bench_player.log')
        assert player.popen.wait(timeout=300) == 0, player.log_text()
        # the fresh detector ends its last events after the player's last chunk
        events.wait_for(lambda ms: len(_ended_events(ms)) >= len(live), timeout=60.0)
    finally:
        graph.stop()
    replayed = _ended_events(events.messages)
    assert replayed == live
