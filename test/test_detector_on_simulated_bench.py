"""The detector live on the simulated bench reports the events that the offline analysis of its recording finds.

Drivers, controller, recorder and detector run as processes over DDS (slow: a minute or two).
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import pytest

from brake_bench.bag import read_messages
from brake_bench.cli import main as cli_main
from brake_bench.testing.bench import simulated_bench, wait_events_ended_and_recorded
from brake_bench_msgs.msg import SquealEvent

pytestmark = pytest.mark.dds

REPO = Path(__file__).resolve().parents[1]
NODES = ('bench_drivers', 'bench_controller', 'bench_recorder', 'squeal_detector')


def _stamp(t: object) -> float:
    return t.sec + t.nanosec * 1e-9


def test_live_events_equal_the_offline_analysis_of_the_recording(ros, tmp_path: Path) -> None:
    """Demo matrix on the simulated bench: every live ENDED squeal event is in events.csv, same numbers."""
    out = tmp_path / 'bench'
    with simulated_bench(ros, out, NODES, rate=2.0, config=REPO / 'config' / 'bench.yaml') as (_graph, session):
        events = ros.subscribe('/bench/squeal/events', SquealEvent)
        final = session.run_matrix('demo', 'detector_e2e', timeout_s=300.0)
        assert final.state_name == 'DONE', final.message
        wait_events_ended_and_recorded(events, out / 'recording')  # the detector's last ENDED updates recorded
        live_squeal_count = len(session.squeals)  # what the progress line showed as "squeals so far"
    recording = out / 'recording'
    live = [m.msg for m in read_messages(recording, ['/bench/squeal/events'])]
    live = [m for m in live if m.state == m.STATE_ENDED and m.channel == 'audio']
    assert live, 'the demo matrix squeals at 3.8-4.0 bar; no live squeal event was recorded'
    analysis = tmp_path / 'analysis'
    assert cli_main(['analyze', str(recording), '--out', str(analysis), '--quiet', '--no-plots']) == 0
    with (analysis / 'events.csv').open() as f:
        offline = list(csv.DictReader(f))
    with (analysis / 'runs.csv').open() as f:
        runs = list(csv.DictReader(f))
    assert [r['step_index'] for r in runs] == ['0', '1', '2', '3']  # four brake applications, silent ones too
    assert live_squeal_count == sum(r['channel'] == 'audio' and r['harmonic_order'] == '1' for r in offline)
    t0 = float(json.loads((analysis / 'summary.json').read_text())['recordings'][0]['t0_s'])
    live_rows = sorted((round(_stamp(m.start) - t0, 3), round(m.frequency_hz, 1), m.harmonic_order) for m in live)
    off_rows = sorted((float(r['start_s']), float(r['frequency_hz']), int(r['harmonic_order'])) for r in offline)
    assert len(off_rows) == len(live_rows)
    for (ls, lf, lo), (os_, of, oo) in zip(live_rows, off_rows, strict=True):
        assert os_ == pytest.approx(ls, abs=0.0015)
        assert of == pytest.approx(lf, abs=0.06)
        assert oo == lo
    by_start = {round(float(r['start_s']), 2): r for r in offline}
    for m in live:
        r = by_start[round(_stamp(m.start) - t0, 2)]
        assert float(r['end_s']) == pytest.approx(_stamp(m.end) - t0, abs=0.0015)
        assert float(r['peak_spl_dba']) == pytest.approx(m.peak_spl_dba, abs=0.006)
        assert r['confirmed'] == str(int(m.confirmed))
        if math.isfinite(m.operating_point.pressure_bar):  # the live event's point is the one at its peak
            assert float(r['pressure_at_peak_bar']) == pytest.approx(m.operating_point.pressure_bar, abs=0.0006)
