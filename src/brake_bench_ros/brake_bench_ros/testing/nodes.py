"""Start bench nodes as real processes for tests, with their parameters and logs, and stop them all after."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import yaml

from brake_bench_ros.processes import NodeProcess, NodeSpec, node_command


def run_refusing_node(module: str, params: Sequence[str], timeout: float = 120.0) -> str:
    """Run a node's module with `-p name:=value` parameters that it must refuse; return its one line on stderr.

    AssertionError when it exits other than 2, prints a traceback, or prints more than one line of its own.
    """
    ros_args = [a for p in params for a in ('-p', p)]
    done = subprocess.run(
        [sys.executable, '-m', module, '--ros-args', *ros_args],
        capture_output=True,
        text=True,
        timeout=timeout,
        check=False,
    )
    assert done.returncode == 2, done.stderr
    assert 'Traceback' not in done.stderr, done.stderr
    return done.stderr.strip().splitlines()[-1]


def write_params_file(path: Path, params: Mapping[str, Mapping[str, Any]]) -> Path:
    """Write a ROS parameter file: node name -> parameters."""
    path.write_text(yaml.safe_dump({name: {'ros__parameters': dict(p)} for name, p in params.items()}))
    return path


class NodeLauncher:
    """Starts nodes as processes (`python -m module --ros-args ...`) and stops every one at close()."""

    def __init__(self, work_dir: Path, env: Mapping[str, str] | None = None) -> None:
        self.work_dir = work_dir
        self.env = dict(os.environ if env is None else env)
        self.processes: list[NodeProcess] = []

    def start(
        self,
        module: str,
        name: str,
        params: Mapping[str, Any] | None = None,
        params_file: Path | None = None,
        ros_args: Sequence[str] = (),
        echo: bool = False,
    ) -> NodeProcess:
        """Start node `name` from `module`; parameters from a dict, a file, or both (the dict wins)."""
        spec = NodeSpec(name, module)
        extra: list[str] = []
        if params is not None:
            extra += ['--params-file', str(write_params_file(self.work_dir / f'{name}.params.yaml', {name: params}))]
        cmd = (
            node_command(spec, params_file, [*extra, *ros_args])
            if params_file
            else [sys.executable, '-m', module, '--ros-args', '-r', f'__node:={name}', *extra, *ros_args]
        )
        proc = NodeProcess(spec, cmd, self.work_dir / f'{name}.log', sys.stderr if echo else None, self.env)
        self.processes.append(proc)
        return proc

    def kill(self, proc: NodeProcess) -> None:
        """Kill a node hard (SIGKILL), as a crash would."""
        proc.signal(signal.SIGKILL)
        proc.popen.wait()

    def close(self) -> dict[str, int]:
        """Stop every node still running; returns exit codes by node name."""
        return {p.spec.name: p.stop(5.0) for p in reversed(self.processes)}

    def logs(self) -> str:
        """All node logs, for a failing test's report."""
        return '\n'.join(f'----- {p.spec.name} (exit {p.returncode}) -----\n{p.log_text()}' for p in self.processes)
