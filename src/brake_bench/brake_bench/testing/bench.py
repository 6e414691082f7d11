"""Part of the real node graph on the simulated bench, for end-to-end tests: up, waited for, stopped, logs shown."""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import pytest
import yaml

from brake_bench.bringup import Graph, default_config_path, load_bringup
from brake_bench.campaign.session import BenchSession, prepare_params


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
