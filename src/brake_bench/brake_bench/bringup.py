"""Bring-up of the bench's node graph: each node its own process, started from config/bench.yaml.

No `ros2 launch` exists in this install, so the graph is started here: the list of nodes comes from the
`brake_bench_up` section of the ROS parameter file, each node runs as `python -m MODULE --ros-args ...`
with the same parameter file, and the whole graph is shut down when any node dies or on SIGINT/SIGTERM.

Shutdown is ordered, the same on Ctrl-C and when a node dies: the `stop_first` nodes (the controller) are stopped
and waited for (the controller confirms the brake released, as the drivers report it, before it exits), then the
other nodes, and the `stop_last` nodes (the drivers) only after them.
"""

from __future__ import annotations

import importlib.util
import re
import signal
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any

import yaml

from bench_config import config_path
from bench_config.files import read_text
from brake_bench.errors import BenchError
from brake_bench_ros.processes import NodeProcess, NodeSpec, node_command

BRINGUP_SECTION = 'brake_bench_up'
_NODE_NAME = re.compile(r'^[A-Za-z][A-Za-z0-9_]*$')
_MODULE = re.compile(r'^[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*)*$')


@dataclass(frozen=True)
class BringupConfig:
    """What `brake-bench up` starts, read from the parameter file."""

    path: Path
    nodes: tuple[NodeSpec, ...]
    startup_timeout_s: float = 20.0
    shutdown_timeout_s: float = 10.0
    stop_first: tuple[str, ...] = ('bench_controller',)
    stop_last: tuple[str, ...] = ('bench_drivers', 'can_driver', 'daq_driver')

    def stop_stages(self) -> list[tuple[NodeSpec, ...]]:
        """The nodes in shutdown order: stop_first, then the others, then stop_last (empty stages left out)."""
        first = tuple(n for n in self.nodes if n.name in self.stop_first)
        last = tuple(n for n in self.nodes if n.name in self.stop_last and n not in first)
        middle = tuple(n for n in reversed(self.nodes) if n not in first and n not in last)
        return [stage for stage in (first, middle, last) if stage]


def read_params_file(path: Path) -> dict[str, Any]:
    """Read a ROS 2 parameter file and check its shape: node name -> {ros__parameters: {...}}."""
    if not path.is_file():
        msg = f'{path}: config file not found'
        raise BenchError(msg)
    try:
        data = yaml.safe_load(read_text(path, 'parameter file'))
    except yaml.YAMLError as exc:
        msg = f'{path}: not valid YAML: {exc}'
        raise BenchError(msg) from exc
    if not isinstance(data, dict):
        msg = f'{path}: expected a mapping of node names to {{ros__parameters: ...}}, got {type(data).__name__}'
        raise BenchError(msg)
    for node, section in data.items():
        if not isinstance(section, dict) or not isinstance(section.get('ros__parameters'), dict):
            msg = f'{path}: key {node!r}: expected a mapping with a ros__parameters mapping inside'
            raise BenchError(msg)
    return data


def _positive_float(path: Path, params: dict[str, Any], key: str, default: float) -> float:
    value = params.get(key, default)
    if isinstance(value, bool) or not isinstance(value, int | float) or not value > 0:
        where = f'{BRINGUP_SECTION}.ros__parameters.{key}'
        msg = f'{path}: key {where}: expected a positive number of seconds, got {value!r}'
        raise BenchError(msg)
    return float(value)


def _names(path: Path, params: dict[str, Any], key: str, default: tuple[str, ...]) -> tuple[str, ...]:
    value = params.get(key, list(default))
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        msg = f'{path}: key {BRINGUP_SECTION}.ros__parameters.{key}: expected a list of node names, got {value!r}'
        raise BenchError(msg)
    return tuple(v for v in value if v)


def load_bringup(path: Path, only: Sequence[str] = (), exclude: Sequence[str] = ()) -> BringupConfig:
    """Load and validate the bring-up section; errors name the file, the key and what was expected."""
    data = read_params_file(path)
    if BRINGUP_SECTION not in data:
        msg = f'{path}: key {BRINGUP_SECTION!r} missing: expected the list of nodes to start under it'
        raise BenchError(msg)
    params = data[BRINGUP_SECTION]['ros__parameters']
    entries = params.get('nodes')
    key = f'{BRINGUP_SECTION}.ros__parameters.nodes'
    if not isinstance(entries, list) or not entries:
        msg = f'{path}: key {key}: expected a non-empty list of "node_name=python.module", got {entries!r}'
        raise BenchError(msg)
    nodes: list[NodeSpec] = []
    for i, entry in enumerate(entries):
        name, sep, module = str(entry).partition('=')
        name, module = name.strip(), module.strip()
        if not sep or not _NODE_NAME.match(name) or not _MODULE.match(module):
            msg = f'{path}: key {key}[{i}]: expected "node_name=python.module", got {entry!r}'
            raise BenchError(msg)
        if any(n.name == name for n in nodes):
            msg = f'{path}: key {key}[{i}]: node name {name!r} appears twice'
            raise BenchError(msg)
        nodes.append(NodeSpec(name, module))
    names = {n.name for n in nodes}
    for option, values in (('--only', only), ('--exclude', exclude)):
        unknown = sorted(set(values) - names)
        if unknown:
            msg = f'{option}: unknown node(s) {", ".join(unknown)}; the config {path} has {", ".join(sorted(names))}'
            raise BenchError(msg)
    selected = tuple(n for n in nodes if (not only or n.name in only) and n.name not in exclude)
    for i, node in enumerate(nodes):
        if node in selected and importlib.util.find_spec(node.module.split('.')[0]) is not None:
            try:
                found = importlib.util.find_spec(node.module)
            except ModuleNotFoundError:
                found = None
            if found is None:
                msg = f'{path}: key {key}[{i}]: module {node.module!r} of node {node.name!r} is not installed'
                raise BenchError(msg)
        elif node in selected:
            msg = f'{path}: key {key}[{i}]: package of module {node.module!r} is not installed (run make setup)'
            raise BenchError(msg)
    return BringupConfig(
        path=path,
        nodes=selected,
        startup_timeout_s=_positive_float(path, params, 'startup_timeout_s', 20.0),
        shutdown_timeout_s=_positive_float(path, params, 'shutdown_timeout_s', 10.0),
        stop_first=_names(path, params, 'stop_first', BringupConfig.stop_first),
        stop_last=_names(path, params, 'stop_last', BringupConfig.stop_last),
    )


def node_ros_args(name: str, params_file: Path | None) -> list[str]:
    """`--ros-args -r __node:=NAME`, with `--params-file FILE` when that file exists (a node run in this process)."""
    ros = ['--ros-args', '-r', f'__node:={name}']
    if params_file and Path(params_file).is_file():
        ros += ['--params-file', str(params_file)]
    return ros


class Graph:
    """The running node graph: start all nodes, watch them, shut all down together."""

    def __init__(
        self,
        config: BringupConfig,
        log_dir: Path,
        echo: IO[str] | None = None,
        extra_ros_args: Sequence[str] = (),
        env: dict[str, str] | None = None,
    ) -> None:
        self.config = config
        self.log_dir = log_dir
        self.echo = echo
        self.extra_ros_args = tuple(extra_ros_args)
        self.env = env
        self.processes: list[NodeProcess] = []

    def start(self) -> None:
        """Start every node of the config, each in its own process."""
        for spec in self.config.nodes:
            cmd = node_command(spec, self.config.path, self.extra_ros_args)
            self.processes.append(NodeProcess(spec, cmd, self.log_dir / f'{spec.name}.log', self.echo, self.env))

    def dead(self) -> list[NodeProcess]:
        """The nodes that have exited."""
        return [p for p in self.processes if p.returncode is not None]

    def wait_ready(self, is_up: Callable[[set[str]], set[str]], timeout_s: float | None = None) -> list[str]:
        """Wait until `is_up(names)` reports every node on the graph; returns the names still missing."""
        names = {p.spec.name for p in self.processes}
        deadline = time.monotonic() + (timeout_s or self.config.startup_timeout_s)
        missing = names
        while time.monotonic() < deadline and not self.dead():
            missing = names - is_up(names)
            if not missing:
                return []
            time.sleep(0.1)
        return sorted(missing)

    def stop(self, after_stage: Callable[[list[NodeProcess]], None] | None = None) -> dict[str, int]:
        """Stop the nodes stage by stage (config.stop_stages), each stage in parallel and waited for before the next.

        `after_stage(stopped)` is called after each stage (`up` reports there what the controller confirmed).
        Returns each node's exit code.
        """
        by_spec = {p.spec: p for p in self.processes}
        codes: dict[str, int] = {}
        for stage in self.config.stop_stages():
            procs = [by_spec[spec] for spec in stage if spec in by_spec]
            for proc in procs:
                proc.signal(signal.SIGINT)
            for proc in procs:
                codes[proc.spec.name] = proc.stop(self.config.shutdown_timeout_s, interrupted=True)
            if after_stage is not None and procs:
                after_stage(procs)
        return codes

    def supervise(self, stop_event: threading.Event, poll_s: float = 0.1) -> NodeProcess | None:
        """Block until a node dies (returned) or stop_event is set (None)."""
        while not stop_event.is_set():
            dead = self.dead()
            if dead:
                return dead[0]
            stop_event.wait(poll_s)
        return None


def default_config_path() -> Path:
    """config/bench.yaml of the workspace (bench_config.config_dir's resolution order)."""
    return config_path('bench.yaml')
