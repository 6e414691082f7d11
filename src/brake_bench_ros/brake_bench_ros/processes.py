"""A bench node as a child process (`python -m MODULE --ros-args ...`), its output copied to a log file.

The bring-up (brake_bench.bringup) starts the whole graph this way and the tests start single nodes this way,
so both stop a node alike: SIGINT, then SIGTERM, then SIGKILL.
"""

from __future__ import annotations

import signal
import subprocess
import sys
import threading
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import IO


@dataclass(frozen=True)
class NodeSpec:
    """One node of the graph: its ROS node name and the Python module that runs it."""

    name: str
    module: str


def node_command(spec: NodeSpec, params_file: Path, extra_ros_args: Sequence[str] = ()) -> list[str]:
    """The command line that runs one node as its own process."""
    return [
        sys.executable,
        '-m',
        spec.module,
        '--ros-args',
        '-r',
        f'__node:={spec.name}',
        '--params-file',
        str(params_file),
        *extra_ros_args,
    ]


class NodeProcess:
    """A node running as a child process, its output copied to a log file (and optionally the console)."""

    def __init__(
        self,
        spec: NodeSpec,
        cmd: Sequence[str],
        log_path: Path,
        echo: IO[str] | None = None,
        env: dict[str, str] | None = None,
    ) -> None:
        self.spec = spec
        self.log_path = log_path
        log_path.parent.mkdir(parents=True, exist_ok=True)
        self._log = log_path.open('w', buffering=1)
        self.popen = subprocess.Popen(
            list(cmd),
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            stdin=subprocess.DEVNULL,
            text=True,
            bufsize=1,
            env=env,
            start_new_session=True,
        )
        self._echo = echo
        self._pump = threading.Thread(target=self._copy_output, name=f'log-{spec.name}', daemon=True)
        self._pump.start()

    def _copy_output(self) -> None:
        assert self.popen.stdout is not None
        for line in self.popen.stdout:
            self._log.write(line)
            if self._echo is not None:
                self._echo.write(f'[{self.spec.name}] {line}')
                self._echo.flush()
        self._log.close()

    @property
    def returncode(self) -> int | None:
        """Exit code, or None while running."""
        return self.popen.poll()

    def signal(self, sig: int) -> None:
        """Send a signal to the node (ignored once it has exited)."""
        if self.popen.poll() is None:
            self.popen.send_signal(sig)

    def stop(self, timeout_s: float = 10.0, interrupted: bool = False) -> int:
        """Stop the node: SIGINT (unless already sent), then SIGTERM, then SIGKILL; returns the exit code."""
        for sig, share in ((signal.SIGINT, 0.6), (signal.SIGTERM, 0.3), (signal.SIGKILL, 0.1)):
            if self.popen.poll() is not None:
                break
            if not (interrupted and sig == signal.SIGINT):
                self.signal(sig)
            try:
                self.popen.wait(timeout=max(timeout_s * share, 0.5))
            except subprocess.TimeoutExpired:
                continue
        code = self.popen.wait()
        self._pump.join(timeout=2.0)
        return code

    def log_text(self) -> str:
        """What the node printed so far."""
        return self.log_path.read_text() if self.log_path.exists() else ''
