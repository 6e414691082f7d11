"""Damaged recordings: every damaged split or chunk is named with its gap, the intact rest is analysed.

The recording is three split bags of one brake application each (3 s apiece, as the recorder writes them:
split_0000N/ with metadata.yaml and an MCAP, and the recording's recording.yaml): a 3400 Hz squeal in the
first, silence in the second, a 2450 Hz squeal in the third.
"""

from __future__ import annotations

import array
import csv
import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from rclpy.serialization import serialize_message

from brake_bench.bag import BagWriter, RecordingReader, read_messages
from brake_bench.cli import main
from brake_bench.errors import BenchError
from brake_bench.recording.runlog import StepSpan, write_index
from brake_bench.recording.splitter import SplitInfo
from brake_bench_msgs.msg import BenchStatus, OperatingPoint, SignalChunk
from squeal_detector.synthetic import Tone, synthesize

FS = 20000.0
T0 = 500.0
STEP_S = 3.0
CHUNK = 1000  # samples per SignalChunk message (50 ms)
PRESSURES = (3.8, 2.0, 4.2)
MESSAGES_PER_SPLIT = 60 + 12 + 12  # audio chunks, operating points, statuses in 3 s


def _stamp(msg: object, t: float) -> None:
    msg.header.stamp.sec = int(t)
    msg.header.stamp.nanosec = round((t - int(t)) * 1e9)


def _write_recording(root: Path) -> Path:
    audio = synthesize(3 * STEP_S, FS, [Tone(3400.0, 85.0, 0.8, 2.4), Tone(2450.0, 80.0, 6.7, 8.4)], noise_spl_db=45.0)
    root.mkdir()
    splits, steps = [], []
    for k, pressure in enumerate(PRESSURES):
        records = []
        for i in range(round(k * STEP_S * FS), round((k + 1) * STEP_S * FS), CHUNK):
            t = T0 + i / FS
            msg = SignalChunk(channel='audio', unit='Pa', sample_rate_hz=FS, first_sample_index=i, full_scale=0.0)
            _stamp(msg, t)
            msg.data = array.array('f', audio[i : i + CHUNK].astype(np.float32).tobytes())
            records.append((t + CHUNK / FS, '/bench/audio', msg))
        for t in np.arange(k * STEP_S, (k + 1) * STEP_S, 0.25):
            op = OperatingPoint(pressure_bar=pressure, speed_rpm=45.0, disc_temperature_c=35.0)
            _stamp(op, T0 + t + 0.01)
            records.append((T0 + t + 0.01, '/bench/operating_point', op))
            last = k == 2 and t >= 3 * STEP_S - 0.25
            st = BenchStatus(
                state=BenchStatus.STATE_DONE if last else BenchStatus.STATE_HOLDING,
                state_name='DONE' if last else 'HOLDING',
                matrix_name='m',
                run_id='r1',
                step_index=k,
                step_count=3,
                pressure_setpoint_bar=pressure,
                speed_setpoint_rpm=45.0,
            )
            _stamp(st, T0 + t + 0.02)
            records.append((T0 + t + 0.02, '/bench/status', st))
        records.sort(key=lambda r: r[0])
        path = root / f'split_{k:05d}'
        with BagWriter(path) as bag:
            for topic, msgtype in (
                ('/bench/audio', 'brake_bench_msgs/msg/SignalChunk'),
                ('/bench/operating_point', 'brake_bench_msgs/msg/OperatingPoint'),
                ('/bench/status', 'brake_bench_msgs/msg/BenchStatus'),
            ):
                bag.add_topic(topic, msgtype)
            for t, topic, msg in records:
                bag.write(topic, round(t * 1e9), serialize_message(msg))
        first, last_ns = round(records[0][0] * 1e9), round(records[-1][0] * 1e9)
        splits.append(SplitInfo(path, k, first, last_ns, len(records), 0))
        steps.append(StepSpan('r1', 'm', k, round((T0 + k * STEP_S) * 1e9), round((T0 + (k + 1) * STEP_S) * 1e9)))
        steps[-1].pressure_setpoint_bar = pressure
        steps[-1].speed_setpoint_rpm = 45.0
    write_index(root, metadata={}, splits=splits, steps=steps, topics={}, complete=True)
    return root


@pytest.fixture(scope='module')
def pristine(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return _write_recording(tmp_path_factory.mktemp('rec') / 'recording')


@pytest.fixture
def recording(pristine: Path, tmp_path: Path) -> Path:
    copy = tmp_path / 'recording'
    shutil.copytree(pristine, copy)
    return copy


def _mcap(recording: Path, k: int) -> Path:
    (path,) = (recording / f'split_{k:05d}').glob('*.mcap')
    return path


def _rows(path: Path) -> list[dict[str, str]]:
    with path.open(newline='') as f:
        return list(csv.DictReader(f))


def _analyze(recording: Path, out: Path, capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    code = main(['analyze', str(recording), '--out', str(out), '--no-plots'])
    return code, capsys.readouterr().err


def test_intact_recording_is_read_whole_with_every_chunk_crc_sealed(pristine: Path) -> None:
    reader = RecordingReader(pristine)
    messages = list(reader.messages())
    assert len(messages) == 3 * MESSAGES_PER_SPLIT
    assert [m.timestamp_ns for m in messages] == sorted(m.timestamp_ns for m in messages)
    assert reader.damage == []
    assert reader.chunks_dropped == reader.chunks_unchecked == 0


def test_random_bytes_mid_file_drop_the_chunk_named_never_decoded(
    recording: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Found 7: random bytes in the middle of an MCAP used to be decoded into samples (1.7e38) and events."""
    mcap = _mcap(recording, 0)
    blob = bytearray(mcap.read_bytes())
    mid = len(blob) // 2
    blob[mid : mid + 64] = np.random.default_rng(7).bytes(64)
    mcap.write_bytes(bytes(blob))
    reader = RecordingReader(recording)
    audio = [reader.deserialize(m) for m in reader.messages(['/bench/audio'])]
    assert len(audio) == 2 * 60  # the damaged split's one chunk is gone, the other splits whole
    assert max(float(np.max(np.abs(np.asarray(c.data)))) for c in audio) < 10.0  # Pa: no garbage samples
    (damage,) = reader.damage
    assert damage.file == 'split_00000/split_00000.mcap'
    assert 'crc validation failed' in damage.what
    assert damage.messages_lost == MESSAGES_PER_SPLIT
    assert damage.span_s == pytest.approx(STEP_S, abs=0.1)
    assert reader.chunks_dropped == 1

    code, err = _analyze(recording, tmp_path / 'out', capsys)
    assert code == 1  # analysed, but not whole
    assert 'split_00000/split_00000.mcap: chunk 1 of 1 (byte' in err
    assert 'crc validation failed' in err
    assert 'Traceback' not in err
    events = _rows(tmp_path / 'out' / 'events.csv')
    assert [round(float(e['frequency_hz']), -1) for e in events] == [2450.0]  # one squeal, not split, no garbage
    runs = _rows(tmp_path / 'out' / 'runs.csv')
    assert [r['step_index'] for r in runs] == ['0', '1', '2']
    assert [float(r['data_lost_s']) for r in runs] == pytest.approx([STEP_S, 0.0, 0.0], abs=0.1)
    summary = json.loads((tmp_path / 'out' / 'summary.json').read_text())
    assert summary['recordings'][0]['metadata']['chunks_dropped'] == '1'
    (lost,) = summary['recordings'][0]['damage']
    assert lost['messages_lost'] == MESSAGES_PER_SPLIT
    assert lost['end_s'] - lost['start_s'] == pytest.approx(STEP_S, abs=0.1)
    report = (tmp_path / 'out' / 'report.md').read_text()
    assert 'Damaged data' in report
    assert 'split_00000/split_00000.mcap: chunk 1 of 1' in report


def test_deleted_metadata_yaml_split_is_read_from_the_mcap(
    recording: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Found 7: a deleted metadata.yaml used to drop its split silently, a 'silent brake application'."""
    (recording / 'split_00001' / 'metadata.yaml').unlink()
    assert len(list(read_messages(recording))) == 3 * MESSAGES_PER_SPLIT
    code, err = _analyze(recording, tmp_path / 'out', capsys)
    assert code == 0
    assert 'split_00001/split_00001.mcap: no metadata.yaml beside it: read from the MCAP itself' in err
    runs = _rows(tmp_path / 'out' / 'runs.csv')
    assert [(r['step_index'], r['squeal']) for r in runs] == [('0', '1'), ('1', '0'), ('2', '1')]
    assert [float(r['data_lost_s']) for r in runs] == [0.0, 0.0, 0.0]  # the silent step was heard, not lost
    events = _rows(tmp_path / 'out' / 'events.csv')
    assert len(events) == 2


def test_missing_metadata_yaml_without_index_is_named(recording: Path) -> None:
    """No metadata.yaml and no recording.yaml listing it: the split is read and the note names it."""
    (recording / 'recording.yaml').unlink()
    (recording / 'split_00001' / 'metadata.yaml').unlink()
    reader = RecordingReader(recording)
    assert len(list(reader.messages())) == 3 * MESSAGES_PER_SPLIT
    (note,) = reader.damage
    assert note.file == 'split_00001/split_00001.mcap'
    assert not note.lost
    assert 'no metadata.yaml beside it: read from the MCAP itself' in note.what


def test_truncated_split_is_named_and_the_others_analysed(
    recording: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Found 7: one truncated split ('File end magic is invalid') used to make the whole recording unreadable."""
    mcap = _mcap(recording, 1)
    blob = mcap.read_bytes()
    mcap.write_bytes(blob[: len(blob) // 2])
    reader = RecordingReader(recording)
    assert len(list(reader.messages())) == 2 * MESSAGES_PER_SPLIT
    (damage,) = reader.damage
    assert damage.file == 'split_00001/split_00001.mcap'
    assert 'cut short' in damage.what
    assert damage.span_s == pytest.approx(STEP_S, abs=0.1)  # from the split's start to its listed end

    code, err = _analyze(recording, tmp_path / 'out', capsys)
    assert code == 1
    assert 'split_00001/split_00001.mcap: cannot be opened (cut short: the file ends at byte' in err
    events = _rows(tmp_path / 'out' / 'events.csv')
    assert [round(float(e['frequency_hz']), -1) for e in events] == [3400.0, 2450.0]
    runs = _rows(tmp_path / 'out' / 'runs.csv')
    assert [float(r['data_lost_s']) for r in runs] == pytest.approx([0.0, STEP_S, 0.0], abs=0.1)


def test_empty_and_missing_splits_are_named_with_their_gaps(recording: Path) -> None:
    _mcap(recording, 0).write_bytes(b'')
    shutil.rmtree(recording / 'split_00002')
    reader = RecordingReader(recording)
    assert len(list(reader.messages())) == MESSAGES_PER_SPLIT
    by_file = {d.file: d for d in reader.damage}
    assert 'cannot be opened (empty file)' in by_file['split_00000/split_00000.mcap'].what
    assert by_file['split_00000/split_00000.mcap'].span_s == pytest.approx(STEP_S, abs=0.1)
    assert by_file['split_00002'].what == 'missing: listed, but no such file'
    assert by_file['split_00002'].span_s == pytest.approx(STEP_S, abs=0.1)


def test_a_recording_with_no_readable_split_is_refused_in_one_line(recording: Path) -> None:
    for k in range(3):
        _mcap(recording, k).write_bytes(b'garbage')
    with pytest.raises(BenchError, match='no readable split in this recording') as info:
        RecordingReader(recording)
    assert '\n' not in str(info.value)


def _play(recording: Path) -> subprocess.CompletedProcess[str]:
    options = ['--rate', '20', '--no-clock', '--wait-for', '']
    return subprocess.run(
        [sys.executable, '-m', 'brake_bench.cli', 'play', str(recording), *options],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )


@pytest.mark.dds
def test_play_names_each_damage_in_one_line_plays_the_rest_and_says_what_it_skipped(recording: Path) -> None:
    """Found 7: `play` gave tracebacks on cut, empty or bad-metadata bags."""
    _mcap(recording, 0).write_bytes(b'')  # empty
    blob = _mcap(recording, 1).read_bytes()
    _mcap(recording, 1).write_bytes(blob[: len(blob) // 2])  # cut
    (recording / 'split_00002' / 'metadata.yaml').write_bytes(b'\x89\x00 not: [yaml')  # bad metadata
    proc = _play(recording)
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out
    assert 'Traceback' not in out
    lines = out.splitlines()
    assert sum('split_00000/split_00000.mcap: cannot be opened (empty file)' in line for line in lines) == 1
    assert sum('split_00001/split_00001.mcap: cannot be opened (cut short' in line for line in lines) == 1
    assert sum('split_00002/metadata.yaml: unreadable' in line for line in lines) == 1
    (done,) = [line for line in lines if 'playback done' in line]
    assert f'{MESSAGES_PER_SPLIT} messages played' in done
    assert 'skipped 2 damaged part(s)' in done
    assert '6.0 s of bench time' in done


@pytest.mark.dds
def test_play_of_a_recording_with_nothing_readable_is_one_line_and_exit_2(recording: Path) -> None:
    for k in range(3):
        _mcap(recording, k).write_bytes(b'')
    proc = _play(recording)
    assert proc.returncode == 2, proc.stderr
    assert 'Traceback' not in proc.stdout + proc.stderr
    *named, last = proc.stderr.strip().splitlines()
    assert len(named) == 3
    for k, line in enumerate(named):
        assert f'split_0000{k}/split_0000{k}.mcap: cannot be opened (empty file)' in line
    assert last == (
        f'bench_player: {recording}: no readable split in this recording (3 damaged part(s), each named above)'
    )


def test_garbage_samples_in_a_chunk_without_crc_are_dropped_not_analysed(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A chunk a CRC cannot vouch for (written unsealed) may hold garbage: 1.7e38 Pa is dropped and named."""
    audio = synthesize(2.0, FS, [Tone(3400.0, 85.0, 0.5, 1.5)], noise_spl_db=45.0).astype(np.float32)
    audio[20000:21000] = 1.7e38
    path = tmp_path / 'bag'
    with BagWriter(path) as bag:
        bag.add_topic('/bench/audio', 'brake_bench_msgs/msg/SignalChunk')
        for i in range(0, len(audio), CHUNK):
            msg = SignalChunk(channel='audio', unit='Pa', sample_rate_hz=FS, first_sample_index=i, full_scale=0.0)
            _stamp(msg, T0 + i / FS)
            msg.data = array.array('f', audio[i : i + CHUNK].tobytes())
            bag.write('/bench/audio', round((T0 + (i + CHUNK) / FS) * 1e9), serialize_message(msg))
    code = main(['analyze', str(path), '--out', str(tmp_path / 'out'), '--no-plots'])
    err = capsys.readouterr().err
    assert code == 1
    assert 'a /bench/audio chunk holds 1.7e+38 Pa, above 194 dB SPL' in err
    events = _rows(tmp_path / 'out' / 'events.csv')
    assert all(float(e['peak_spl_db']) < 100.0 for e in events)
    assert [round(float(e['frequency_hz']), -1) for e in events] == [3400.0]


def _write_long_bag(path: Path, n: int = 600) -> None:
    """A bag of n 50 ms chunks of 1000 float32 samples (rosbags closes a chunk past 1 MiB: about 256 each)."""
    with BagWriter(path) as bag:
        bag.add_topic('/bench/audio', 'brake_bench_msgs/msg/SignalChunk')
        for i in range(n):
            msg = SignalChunk(channel='audio', unit='Pa', sample_rate_hz=FS, first_sample_index=i * CHUNK)
            msg.data = array.array('f', np.full(CHUNK, 0.5, np.float32).tobytes())
            bag.write('/bench/audio', 10**9 + i * 50_000_000, serialize_message(msg))


def test_damage_in_one_chunk_of_a_long_split_loses_that_chunk_only(tmp_path: Path) -> None:
    path = tmp_path / 'bag'
    _write_long_bag(path)
    (mcap,) = path.glob('*.mcap')
    blob = bytearray(mcap.read_bytes())
    mid = len(blob) // 2
    blob[mid : mid + 64] = np.random.default_rng(13).bytes(64)
    mcap.write_bytes(bytes(blob))
    reader = RecordingReader(path)
    kept = [reader.deserialize(m).first_sample_index // CHUNK for m in reader.messages()]
    (damage,) = reader.damage
    assert damage.what.startswith('chunk 2 of 3 (byte ')
    assert len(kept) + damage.messages_lost == 600
    lost = sorted(set(range(600)) - set(kept))
    assert lost == list(range(lost[0], lost[0] + damage.messages_lost))  # one contiguous chunk's worth
    assert damage.start_ns == 10**9 + lost[0] * 50_000_000
    assert damage.end_ns == 10**9 + lost[-1] * 50_000_000


def test_a_split_cut_before_its_summary_is_read_up_to_the_cut(tmp_path: Path) -> None:
    path = tmp_path / 'bag'
    _write_long_bag(path)
    (mcap,) = path.glob('*.mcap')
    blob = mcap.read_bytes()
    mcap.write_bytes(blob[: len(blob) * 2 // 3])  # inside the second chunk: no summary, no footer
    reader = RecordingReader(path)
    kept = [reader.deserialize(m).first_sample_index // CHUNK for m in reader.messages()]
    assert kept == list(range(len(kept)))  # the first chunk, whole and in order
    assert 200 < len(kept) < 300
    (damage,) = reader.damage
    assert 'cut short: the file ends at byte' in damage.what
    assert '1 chunks before it read, the rest of the file lost' in damage.what
    assert damage.start_ns == 10**9 + (len(kept) - 1) * 50_000_000
    assert damage.end_ns == 10**9 + 599 * 50_000_000  # the split's end as its metadata.yaml lists it
