"""Tests of stream health and the once-only fault log."""

from __future__ import annotations

from brake_bench_drivers.diagnostics import FaultLog, Level, StreamHealth


def test_no_input_is_stale_level() -> None:
    """A stream that never received anything reports STALE."""
    assert StreamHealth('audio', 1.0).report(5.0).level is Level.STALE


def test_rate_ok_then_stale() -> None:
    """20 items/s for 6 s is OK at the expected rate; 2 s of silence is an ERROR naming the age."""
    h = StreamHealth('audio', stale_after_s=1.0, expected_rate_hz=20.0, unit='chunks')
    for i in range(120):
        h.received(i * 0.05)
    report = h.report(6.0)
    assert report.level is Level.OK
    assert float(report.values['rate_chunks_per_s']) == 20.0
    stale = h.report(8.0)
    assert stale.level is Level.ERROR
    assert 'no input for 2.05 s' in stale.message


def test_faults_warn_once_per_report() -> None:
    """Faults since the last report give WARN naming them; the next report is OK again, totals kept."""
    h = StreamHealth('audio', 1.0)
    h.received(0.0)
    h.fault('clipped', 10)
    first = h.report(0.1)
    assert first.level is Level.WARN
    assert '10 clipped' in first.message
    h.received(0.2)
    second = h.report(0.3)
    assert second.level is Level.OK
    assert second.values['clipped_total'] == '10'


def test_fault_log_first_occurrence_per_place() -> None:
    """The first fault per (kind, where) is reported; all are counted."""
    log = FaultLog()
    assert log.record('nan', 'audio', 'x')
    assert not log.record('nan', 'audio', 'y', n=4)
    assert log.record('nan', 'vibration', 'z')
    assert log.total('nan') == 6
