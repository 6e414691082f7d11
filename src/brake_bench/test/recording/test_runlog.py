"""Tests of the run/step index built from controller status."""

from __future__ import annotations

from pathlib import Path

import pytest

from brake_bench.errors import BenchError
from brake_bench.recording.runlog import RunLog, StepSpan, analysis_steps, indexed_spans, read_index, write_index
from brake_bench.recording.splitter import SplitInfo


def _status(
    log: RunLog, t: int, step: int, state: int, name: str, run: str = 'r1', p: float = 0.0, message: str = ''
) -> None:
    log.update(
        t,
        run_id=run,
        matrix='demo',
        step_index=step,
        state=state,
        state_name=name,
        pressure_setpoint_bar=p,
        speed_setpoint_rpm=45.0,
        message=message,
    )


def test_steps_are_split_by_step_index_and_closed_by_the_end_state() -> None:
    """Each (run_id, step_index) becomes one span with its states; the final state ends the last span."""
    log = RunLog()
    _status(log, 0, 0, 0, 'IDLE', run='')
    _status(log, 10, 0, 1, 'SETTLING_SPEED')
    _status(log, 20, 0, 3, 'HOLDING', p=4.0)
    _status(log, 30, 0, 5, 'RELEASING', p=1.0)
    _status(log, 40, 1, 1, 'SETTLING_SPEED')
    _status(log, 50, 1, 3, 'HOLDING', p=3.8)
    _status(log, 60, 1, 7, 'DONE', message='matrix done')
    assert [(s.step_index, s.start_ns, s.end_ns) for s in log.steps] == [(0, 10, 30), (1, 40, 60)]
    assert log.steps[0].states == ['SETTLING_SPEED', 'HOLDING', 'RELEASING']
    assert log.steps[0].pressure_setpoint_bar == 4.0
    assert log.steps[1].pressure_setpoint_bar == 3.8
    assert log.steps[1].outcome == 'DONE: matrix done'
    assert log.steps[0].outcome == ''


def test_fault_is_kept_as_outcome() -> None:
    """A run ending in FAULT keeps the interlock's message on the step it ended in."""
    log = RunLog()
    _status(log, 10, 0, 3, 'HOLDING', p=4.0)
    _status(log, 11, 0, 9, 'FAULT', message='interlock: over-pressure: 9.1 bar > limit 8 bar')
    assert log.steps[0].outcome == 'FAULT: interlock: over-pressure: 9.1 bar > limit 8 bar'


def test_index_round_trip(tmp_path: Path) -> None:
    """recording.yaml holds metadata, topics, splits and steps and reads back."""
    log = RunLog()
    _status(log, 10, 0, 3, 'HOLDING', p=4.0)
    split = SplitInfo(path=tmp_path / 'split_00000', index=0, first_ns=1, last_ns=9, messages=3, bytes=99)
    write_index(
        tmp_path,
        metadata={'k': 'v'},
        splits=[split],
        steps=log.steps,
        topics={'/bench/audio': 'brake_bench_msgs/msg/SignalChunk'},
        complete=True,
    )
    data = read_index(tmp_path)
    assert data['complete'] is True
    assert data['splits'][0]['path'] == 'split_00000'
    assert data['steps'][0]['run_id'] == 'r1'
    assert data['topics'] == {'/bench/audio': 'brake_bench_msgs/msg/SignalChunk'}
    with pytest.raises(BenchError, match=r'no recording\.yaml'):
        read_index(tmp_path / 'nothing')


def test_spans_become_the_analysis_steps_in_seconds() -> None:
    from squeal_detector.offline.analysis import Step

    span = StepSpan('r1', 'demo', 2, 1_500_000_000, 4_250_000_000, 3.8, 45.0, ['HOLDING'], 'DONE: done')
    (step,) = analysis_steps([span])
    assert step == Step('r1', 2, 1.5, 4.25, 3.8, 45.0, 'demo', 'DONE: done')
    assert analysis_steps([]) == []


def test_indexed_spans_read_back_and_are_empty_without_a_readable_index(tmp_path: Path) -> None:
    log = RunLog()
    _status(log, 10, 0, 3, 'HOLDING', p=4.0)
    write_index(tmp_path, metadata={}, splits=[], steps=log.steps, topics={}, complete=True)
    assert indexed_spans(tmp_path) == log.steps
    assert indexed_spans(tmp_path / 'nothing') == []
    (tmp_path / 'recording.yaml').write_text('steps: [{run_id: r1, bogus: 1}]\n')
    assert indexed_spans(tmp_path) == []
