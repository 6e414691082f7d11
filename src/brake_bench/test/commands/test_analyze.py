"""`brake-bench analyze` on a campaign bag and on audio files: the tables, plots and report it writes."""

from __future__ import annotations

import array
import csv
import json
from pathlib import Path

import numpy as np
import pytest
from rclpy.serialization import serialize_message

from brake_bench.bag import BagWriter
from brake_bench.cli import main
from brake_bench_msgs.msg import BenchStatus, OperatingPoint, SignalChunk
from squeal_detector.offline.audiofile import write_audio_file
from squeal_detector.synthetic import Tone, synthesize

FS = 20000.0
T0 = 500.0
# Three brake applications of run 'r1': 3400 Hz squeal at 3.8 bar, silent at 2.0 bar, 2450 Hz at 4.2 bar.
STEPS = [(0.0, 3.0, 3.8, 45.0), (3.0, 6.0, 2.0, 45.0), (6.0, 9.0, 4.2, 80.0)]


def _stamp(msg: object, t: float) -> None:
    msg.header.stamp.sec = int(t)
    msg.header.stamp.nanosec = round((t - int(t)) * 1e9)


def _write_campaign(path: Path) -> None:
    audio = synthesize(9.5, FS, [Tone(3400.0, 85.0, 0.8, 2.6), Tone(2450.0, 80.0, 6.7, 8.5)], noise_spl_db=45.0)
    with BagWriter(path) as bag:
        bag.add_topic('/bench/audio', 'brake_bench_msgs/msg/SignalChunk')
        bag.add_topic('/bench/operating_point', 'brake_bench_msgs/msg/OperatingPoint')
        bag.add_topic('/bench/status', 'brake_bench_msgs/msg/BenchStatus')
        records = []
        n = 1000
        for i in range(0, len(audio), n):
            t = T0 + i / FS
            msg = SignalChunk(channel='audio', unit='Pa', sample_rate_hz=FS, first_sample_index=i, full_scale=0.0)
            _stamp(msg, t)
            msg.data = array.array('f', audio[i : i + n].astype(np.float32).tobytes())
            records.append((t + n / FS, '/bench/audio', msg))
        for t in np.arange(0.0, 9.5, 0.05):
            k = min(int(t // 3.0), 2)
            ramp = min(1.0, (t - STEPS[k][0]) / 0.5)  # pressure builds up over 0.5 s at each step
            op = OperatingPoint(pressure_bar=STEPS[k][2] * ramp, speed_rpm=STEPS[k][3], disc_temperature_c=35.0 + t)
            _stamp(op, T0 + t)
            records.append((T0 + t, '/bench/operating_point', op))
        for t in np.arange(0.0, 9.5, 0.25):
            k = min(int(t // 3.0), 2)
            done = t >= 9.0
            st = BenchStatus(
                state=BenchStatus.STATE_DONE if done else BenchStatus.STATE_HOLDING,
                state_name='DONE' if done else 'HOLDING',
                matrix_name='m',
                run_id='r1',
                step_index=k,
                step_count=3,
                pressure_setpoint_bar=STEPS[k][2],
                speed_setpoint_rpm=STEPS[k][3],
            )
            _stamp(st, T0 + t)
            records.append((T0 + t, '/bench/status', st))
        for t, topic, msg in sorted(records, key=lambda r: r[0]):
            bag.write(topic, round(t * 1e9), serialize_message(msg))


def _rows(path: Path) -> list[dict[str, str]]:
    with path.open(newline='') as f:
        return list(csv.DictReader(f))


def test_campaign_bag_is_split_into_brake_applications(tmp_path: Path) -> None:
    """runs.csv has one row per step, the silent one included; events carry run, step and operating point."""
    bag = tmp_path / 'campaign'
    _write_campaign(bag)
    out = tmp_path / 'analysis'
    assert main(['analyze', str(bag), '--out', str(out), '--quiet']) == 0
    runs = _rows(out / 'runs.csv')
    assert [(r['run_id'], r['step_index'], r['squeal']) for r in runs] == [
        ('r1', '0', '1'),
        ('r1', '1', '0'),
        ('r1', '2', '1'),
    ]
    assert [float(r['pressure_bar']) for r in runs] == pytest.approx([3.8, 2.0, 4.2])
    assert [float(r['speed_rpm']) for r in runs] == [45.0, 45.0, 80.0]
    assert runs[1]['max_spl_dba'] == ''
    assert float(runs[0]['start_s']) == pytest.approx(0.0, abs=0.01)
    events = _rows(out / 'events.csv')
    assert [(e['run_id'], e['step_index']) for e in events] == [('r1', '0'), ('r1', '2')]
    e0, e2 = events
    assert float(e0['frequency_hz']) == pytest.approx(3400.0, rel=1e-3)
    assert float(e0['start_s']) == pytest.approx(0.8, abs=0.03)
    assert float(e0['pressure_bar']) == pytest.approx(3.8)
    assert float(e2['speed_rpm']) == 80.0
    assert float(e2['peak_spl_dba']) == pytest.approx(80.0 + 1.2, abs=0.5)
    summary = json.loads((out / 'summary.json').read_text())
    assert summary['occurrence']['applications'] == 3
    assert summary['occurrence']['applications_with_squeal'] == 2
    assert summary['recordings'][0]['t0_s'] == pytest.approx(T0)
    by_pressure = {c['setpoint']: (c['applications'], c['share']) for c in summary['occurrence']['by_pressure']}
    assert by_pressure == {2.0: (1, 0.0), 3.8: (1, 1.0), 4.2: (1, 1.0)}
    assert [float(r['pressure_setpoint_bar']) for r in runs] == [3.8, 2.0, 4.2]
    for name in (
        'spectrogram_campaign_audio.png',
        'squeal_frequency_vs_pressure.png',
        'squeal_frequency_vs_speed.png',
        'squeal_levels.png',
        'report.md',
    ):
        assert (out / name).stat().st_size > 1000
    report = (out / 'report.md').read_text()
    assert '2 of 3 brake applications squealed' in report


def test_unreadable_input_is_named_and_the_rest_analysed(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A broken file and a missing one are reported by name; the good WAV is analysed; exit code 1."""
    good = tmp_path / 'good.wav'
    write_audio_file(good, synthesize(2.0, FS, [Tone(3400.0, 85.0, 0.5, 1.5)]) * 0.05, FS)
    broken = tmp_path / 'broken.flac'
    broken.write_bytes(b'\x00' * 100)
    out = tmp_path / 'out'
    code = main(
        [
            'analyze',
            str(broken),
            str(good),
            str(tmp_path / 'missing.wav'),
            '--out',
            str(out),
            '--sensitivity-mv-per-pa',
            '50',
            '--no-plots',
        ]
    )
    err = capsys.readouterr().err
    assert code == 1
    assert 'broken.flac' in err
    assert 'missing.wav: no such file' in err
    (event,) = _rows(out / 'events.csv')
    assert event['source'] == 'good.wav'
    assert float(event['peak_spl_db']) == pytest.approx(85.0, abs=0.5)
    assert event['pressure_bar'] == ''
    summary = json.loads((out / 'summary.json').read_text())
    assert {f['input'] for f in summary['failed']} == {str(broken), str(tmp_path / 'missing.wav')}


def test_nothing_readable_exits_2(tmp_path: Path) -> None:
    """Only bad inputs: exit code 2 and no analysis folder."""
    assert main(['analyze', str(tmp_path / 'nope.wav'), '--out', str(tmp_path / 'out'), '--quiet']) == 2
    assert not (tmp_path / 'out').exists()
