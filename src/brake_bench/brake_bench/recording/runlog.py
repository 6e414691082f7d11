"""The runs and steps seen in a recording (from /bench/status), kept in the recording's recording.yaml.

/bench/status itself is recorded too; this index lets analysis split a campaign by step without reading the
whole bag, and records which splits hold which time span.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Mapping
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import yaml

from brake_bench.errors import BenchError
from brake_bench.recording.splitter import SplitInfo

if TYPE_CHECKING:
    from squeal_detector.offline.analysis import Step

INDEX_FILE = 'recording.yaml'

# BenchStatus states in which a step is being run (see brake_bench_msgs/msg/BenchStatus.msg).
ACTIVE_STATES = frozenset({1, 2, 3, 4, 5, 6})


@dataclass
class StepSpan:
    """One (run_id, step_index) of the controller: when it was active and what states it went through."""

    run_id: str
    matrix: str
    step_index: int
    start_ns: int
    end_ns: int
    pressure_setpoint_bar: float = 0.0
    speed_setpoint_rpm: float = 0.0
    states: list[str] = field(default_factory=list)
    outcome: str = ''  # the run's end state and message when it ended in this step


def indexed_spans(recording: Path) -> list[StepSpan]:
    """The step spans the recorder's index lists; [] when it has none or cannot be read (the bag still can)."""
    try:
        return [StepSpan(**s) for s in read_index(recording).get('steps', [])]
    except (BenchError, TypeError, ValueError):
        return []


def analysis_steps(spans: Iterable[StepSpan]) -> list[Step]:
    """The spans as the offline analysis's Steps (times in seconds): what analysis and export split a recording by."""
    from squeal_detector.offline.analysis import Step  # the analysis stack stays out of the recorder node

    return [
        Step(
            run_id=s.run_id,
            step_index=s.step_index,
            start_s=s.start_ns * 1e-9,
            end_s=s.end_ns * 1e-9,
            pressure_setpoint_bar=s.pressure_setpoint_bar,
            speed_setpoint_rpm=s.speed_setpoint_rpm,
            matrix=s.matrix,
            outcome=s.outcome,
        )
        for s in spans
    ]


class RunLog:
    """Builds the list of step spans from a stream of controller status updates."""

    def __init__(self) -> None:
        self.steps: list[StepSpan] = []
        self._current: StepSpan | None = None

    def update(
        self,
        stamp_ns: int,
        *,
        run_id: str,
        matrix: str,
        step_index: int,
        state: int,
        state_name: str,
        pressure_setpoint_bar: float,
        speed_setpoint_rpm: float,
        message: str = '',
    ) -> None:
        """Feed one BenchStatus (its fields as arguments); opens, extends and closes step spans."""
        cur = self._current
        if state in ACTIVE_STATES and run_id:
            if cur is None or (cur.run_id, cur.step_index) != (run_id, step_index):
                cur = StepSpan(run_id=run_id, matrix=matrix, step_index=step_index, start_ns=stamp_ns, end_ns=stamp_ns)
                self.steps.append(cur)
                self._current = cur
            cur.end_ns = max(cur.end_ns, stamp_ns)
            cur.pressure_setpoint_bar = max(cur.pressure_setpoint_bar, pressure_setpoint_bar)
            cur.speed_setpoint_rpm = speed_setpoint_rpm
            if not cur.states or cur.states[-1] != state_name:
                cur.states.append(state_name)
        elif cur is not None:
            if cur.run_id == run_id:
                cur.end_ns = max(cur.end_ns, stamp_ns)
                cur.outcome = f'{state_name}: {message}' if message else state_name
            self._current = None

    def update_from_status(self, msg: Any, received_ns: int = 0) -> None:
        """Feed one BenchStatus message, at its header stamp (or `received_ns` when the stamp is zero)."""
        stamp_ns = msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec or received_ns
        self.update(
            stamp_ns,
            run_id=msg.run_id,
            matrix=msg.matrix_name,
            step_index=msg.step_index,
            state=msg.state,
            state_name=msg.state_name,
            pressure_setpoint_bar=msg.pressure_setpoint_bar,
            speed_setpoint_rpm=msg.speed_setpoint_rpm,
            message=msg.message,
        )


def write_index(
    out_dir: Path,
    *,
    metadata: Mapping[str, str],
    splits: Iterable[SplitInfo],
    steps: Iterable[StepSpan],
    topics: Mapping[str, str],
    complete: bool,
) -> Path:
    """Write recording.yaml atomically (temp file + rename), so a hard kill never leaves it half written."""
    data: dict[str, Any] = {
        'format': 'brake_bench recording 1',
        'complete': complete,
        'metadata': dict(metadata),
        'topics': dict(sorted(topics.items())),
        'splits': [{**asdict(s), 'path': s.path.name} for s in splits],
        'steps': [asdict(s) for s in steps],
    }
    path = out_dir / INDEX_FILE
    tmp = out_dir / f'.{INDEX_FILE}.tmp'
    tmp.write_text(yaml.safe_dump(data, sort_keys=False))
    os.replace(tmp, path)
    return path


def read_index(out_dir: Path) -> dict[str, Any]:
    """Read a recording's recording.yaml."""
    path = out_dir / INDEX_FILE
    if not path.is_file():
        msg = f'{out_dir}: no {INDEX_FILE} (not a brake_bench recording folder)'
        raise BenchError(msg)
    data = yaml.safe_load(path.read_text())
    if not isinstance(data, dict) or 'splits' not in data:
        msg = f'{path}: not a brake_bench recording index'
        raise BenchError(msg)
    return data
