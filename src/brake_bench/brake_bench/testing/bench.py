"""Part of the real node graph on the simulated bench, for end-to-end tests: up, waited for, stopped, logs shown."""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import pytest
import yaml

from brake_bench.bag import read_messages
from brake_bench.bringup import Graph, default_config_path, load_bringup
from brake_bench.campaign.session import BenchSession, prepare_params
from brake_bench.errors import BenchError
from brake_bench.recording.runlog import read_index
from brake_bench_ros.testing import wait_until


def installed_nodes(params: Path) -> set[str]:
    """Names in the bring-up list of a prepared parameter file (prepare_params leaves uninstalled ones out)."""
    data = yaml.safe_load(params.read_text())
    return {str(e).partition('=')[0].strip() for e in data['brake_bench_up']['ros__parameters']['nodes']}


@contextmanager
def simulated_bench(
    ros: Any,
    out: Path,
    nodes: Sequence[str],
    *,
    rate: float = 2.0,
    seed: int = 0,
    overrides: dict[str, dict[str, Any]] | None = None,
    config: Path | None = None,
) -> Iterator[tuple[Graph, BenchSession]]:
    """Bring up the named nodes of config/bench.yaml (sim time at `rate`) into `out`; skip when one is not installed.

    Yields the graph and a BenchSession on the probe's node; every node is stopped afterwards, and the tail of
    each node's log is printed when the body fails.
    """
    params, _ = prepare_params(config or default_config_path(), out, rate=rate, seed=seed, overrides=overrides)
    absent = set(nodes) - installed_nodes(params)
    if absent:
        pytest.skip(f'not installed: {sorted(absent)}')
    graph = Graph(load_bringup(params, only=list(nodes)), out / 'logs', extra_ros_args=['-p', 'use_sim_time:=true'])
    session = BenchSession(ros.node)
    try:
        graph.start()
        missing = graph.wait_ready(session.nodes_up, 60.0)
        assert not missing, f'nodes not up: {missing}; logs in {out / "logs"}'
        yield graph, session
    except BaseException:
        for proc in graph.processes:
            print(f'----- {proc.spec.name} (exit {proc.returncode}) -----\n{proc.log_text()[-4000:]}')
        raise
    finally:
        session.close()
        graph.stop()


def recording_index(recording: Path) -> dict[str, Any]:
    """The index of a recording being written ({} before its first split closed)."""
    try:
        return read_index(recording)
    except BenchError:
        return {}


def closed_split_messages(recording: Path, topics: Sequence[str]) -> list[Any]:
    """The messages of `topics` in the closed splits of a recording being written (the open split left alone)."""
    out: list[Any] = []
    for split in recording_index(recording).get('splits', []):
        out += [m.msg for m in read_messages(recording / split['path'], topics)]
    return out


def ended_event_ids(events: Sequence[Any]) -> set[tuple[str, int]]:
    """(channel, id) of the squeal events that have an ENDED update among `events` (SquealEvent messages)."""
    return {(m.channel, m.event_id) for m in events if m.state == m.STATE_ENDED}


def wait_events_ended_and_recorded(events: Any, recording: Path, timeout: float = 60.0) -> set[tuple[str, int]]:
    """Until every event a Collector saw is ENDED and those ENDED updates are in closed splits; returns their ids.

    The recorder may be stopped then without losing one of them.
    """
    wait_until(
        lambda: {(m.channel, m.event_id) for m in events.messages} == ended_event_ids(events.messages),
        timeout,
        'every squeal event ended',
    )
    ended = ended_event_ids(events.messages)
    wait_until(
        lambda: ended <= ended_event_ids(closed_split_messages(recording, ['/bench/squeal/events'])),
        timeout,
        f'the {len(ended)} ended squeal events in closed splits of {recording}',
    )
    return ended
