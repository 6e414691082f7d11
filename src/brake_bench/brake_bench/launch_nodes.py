"""The nodes `ros2 launch brake_bench bench.launch.py` starts, read from config/bench.yaml (no launch import).

The launch file on a system ROS 2 install and `brake-bench up` here start the same graph: both take the node list
of the parameter file's `brake_bench_up` section (bench_config's one reader, brake_bench.bringup.load_bringup).
For the launch system a node is a package and an executable: the package is the module's top-level package and
the executable its console script (setup.py entry point `<last module part> = <module>:main`), checked here.
"""

from __future__ import annotations

import importlib.metadata
from dataclasses import dataclass
from pathlib import Path

from brake_bench.bringup import load_bringup
from brake_bench.errors import BenchError
from brake_bench_ros.processes import NodeSpec

LIVE_BRIDGE = NodeSpec('bench_live_bridge', 'bench_live.nodes.bridge')
"""The optional Foxglove bridge (launch argument live:=true)."""


@dataclass(frozen=True)
class LaunchNode:
    """One node as launch_ros.actions.Node takes it."""

    name: str
    """ROS node name (also its parameter section in the parameter file)."""
    package: str
    executable: str
    module: str


def entry_point(spec: NodeSpec) -> LaunchNode:
    """The package and console script of a node; BenchError when the package does not install one for it."""
    package = spec.module.split('.')[0]
    executable = spec.module.rsplit('.', 1)[-1]
    try:
        scripts = importlib.metadata.distribution(package).entry_points.select(group='console_scripts')
    except importlib.metadata.PackageNotFoundError as exc:
        msg = f'node {spec.name!r}: package {package!r} is not installed (colcon build)'
        raise BenchError(msg) from exc
    target = {ep.name: ep.value for ep in scripts}.get(executable)
    if target != f'{spec.module}:main':
        msg = (
            f'node {spec.name!r}: package {package!r} has no console script {executable!r} = {spec.module}:main '
            f'(its setup.py entry_points), found {target!r}'
        )
        raise BenchError(msg)
    return LaunchNode(spec.name, package, executable, spec.module)


def launch_nodes(params_file: Path, *, live: bool = False) -> list[LaunchNode]:
    """The nodes of the parameter file's bring-up list (plus the Foxglove bridge when live), for the launch file."""
    specs = list(load_bringup(params_file).nodes)
    if live and all(s.name != LIVE_BRIDGE.name for s in specs):
        specs.append(LIVE_BRIDGE)
    return [entry_point(s) for s in specs]
