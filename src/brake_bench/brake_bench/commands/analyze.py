"""`brake-bench analyze`: re-run the squeal detector over recordings and write the analysis folder.

Inputs are rosbag2 recordings of the bench (a bag, or a folder of split bags) and WAV/FLAC files. Bags are
split into brake applications by their recorded /bench/status (run_id, step_index); the operating point comes
from /bench/operating_point, the pressure drawn over the spectrograms from /bench/pressure when recorded.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

HELP = (
    'Analyse bench recordings (rosbag2) and WAV/FLAC files: events.csv, runs.csv, summary.json, '
    'spectrograms, campaign plots and report.md'
)

SIGNAL_CHUNK = 'brake_bench_msgs/msg/SignalChunk'
OPERATING_POINT = 'brake_bench_msgs/msg/OperatingPoint'
BENCH_STATUS = 'brake_bench_msgs/msg/BenchStatus'
FLUID_PRESSURE = 'sensor_msgs/msg/FluidPressure'


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of `analyze`."""
    parser.add_argument(
        'inputs',
        nargs='+',
        type=Path,
        metavar='INPUT',
        help='rosbag2 recordings (bag or folder of split bags) and WAV/FLAC files',
    )
    parser.add_argument('--out', type=Path, default=None, metavar='DIR', help='analysis folder to write')
    parser.add_argument(
        '--config',
        type=Path,
        default=None,
        help='parameter file whose squeal_detector section sets the detector '
        '(default: config/bench.yaml of the workspace, if present)',
    )
    parser.add_argument(
        '--sensitivity-mv-per-pa',
        type=float,
        default=None,
        metavar='MV',
        help='WAV/FLAC microphone samples are volts of this sensitivity (B&K 4189: 50)',
    )
    parser.add_argument(
        '--sensitivity-mv-per-g',
        type=float,
        default=None,
        metavar='MV',
        help='WAV/FLAC accelerometer samples are volts of this sensitivity (B&K 4506: 100)',
    )
    parser.add_argument(
        '--channels',
        default='audio,vibration',
        help='names of the WAV/FLAC channels in order; vibration*/accel* are accelerometers (default: %(default)s)',
    )
    parser.add_argument('--no-plots', action='store_true', help='tables and report only')
    parser.add_argument('--quiet', action='store_true', help='no progress output')
    from brake_bench.batch import add_batch_arguments
    from brake_bench.dataset.options import add_dataset_arguments

    add_batch_arguments(parser)
    add_dataset_arguments(parser)


def _settings(config: Path | None) -> Any:
    from brake_bench.bringup import default_config_path, read_params_file
    from squeal_detector.settings import DetectorSettings

    path = config
    if path is None:
        candidate = default_config_path()
        path = candidate if candidate.is_file() else None
    if path is None:
        return DetectorSettings()
    params = read_params_file(path).get('squeal_detector', {}).get('ros__parameters', {})
    return DetectorSettings.from_parameters(params)


def _stamp_s(stamp: Any) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


class ChunkMerger:
    """Joins consecutive chunks of a channel into blocks of about a second before analysis (much faster).

    Only chunks that continue the previous one exactly (next sample index, same rate, unit and full scale, and a
    stamp within 1 us of the one the sample count predicts) are joined, so frame times and results are those of
    the chunk-by-chunk analysis the live node does; anything else is analysed as it is.
    """

    def __init__(self, sink: Any, block_s: float = 1.0) -> None:
        self.sink = sink
        self.block_s = block_s
        self._parts: dict[str, list[Any]] = {}

    def add(self, chunk: Any) -> None:
        """Take one chunk; blocks are passed on when full or when the stream does not continue."""
        parts = self._parts.get(chunk.channel)
        if parts:
            last = parts[-1]
            first = parts[0]
            n = len(last.data)
            continues = (
                chunk.first_sample_index == last.first_sample_index + n
                and chunk.sample_rate_hz == first.sample_rate_hz
                and chunk.unit == first.unit
                and chunk.full_scale == first.full_scale
                and abs(
                    chunk.stamp_s
                    - (first.stamp_s + (chunk.first_sample_index - first.first_sample_index) / first.sample_rate_hz)
                )
                <= 1e-6
            )
            if not continues:
                self._flush(chunk.channel)
        self._parts.setdefault(chunk.channel, []).append(chunk)
        parts = self._parts[chunk.channel]
        if sum(len(c.data) for c in parts) >= self.block_s * chunk.sample_rate_hz:
            self._flush(chunk.channel)

    def _flush(self, channel: str) -> None:
        import dataclasses

        import numpy as np

        parts = self._parts.pop(channel, [])
        if len(parts) == 1:
            self.sink(parts[0])
        elif parts:
            self.sink(dataclasses.replace(parts[0], data=np.concatenate([c.data for c in parts])))

    def flush(self) -> None:
        """Pass on everything held."""
        for channel in list(self._parts):
            self._flush(channel)


def analyze_bag(path: Path, settings: Any, progress: Callable[[float], None] | None = None) -> Any:
    """Analyse one bench recording: every SignalChunk through the detector in recorded order, split by step."""
    import numpy as np

    from brake_bench.bag import open_recording
    from brake_bench.errors import BenchError
    from brake_bench.recording.runlog import RunLog, read_index
    from squeal_detector.detector import Chunk
    from squeal_detector.offline.analysis import RecordingAnalyzer, Step
    from squeal_detector.operating_point import OperatingPoint

    with open_recording(path) as reader:
        topics = {c.topic: c.msgtype for c in reader.connections}
        if SIGNAL_CHUNK not in topics.values():
            msg = f'{path}: no SignalChunk topic recorded (topics: {sorted(topics)})'
            raise BenchError(msg)
        wanted = (SIGNAL_CHUNK, OPERATING_POINT, BENCH_STATUS, FLUID_PRESSURE)
        conns = [c for c in reader.connections if c.msgtype in wanted]
        start_ns, end_ns = reader.start_time, reader.end_time
        analyzer = RecordingAnalyzer(path.name, str(path), settings)
        analyzer.metadata['topics'] = ', '.join(sorted(c.topic for c in conns))
        runlog = RunLog()
        merger = ChunkMerger(analyzer.chunk)
        for i, (conn, timestamp_ns, raw) in enumerate(reader.messages(connections=conns)):
            msgtype = conn.msgtype
            msg = reader.deserialize(raw, msgtype)
            if msgtype == SIGNAL_CHUNK:
                merger.add(
                    Chunk(
                        msg.channel,
                        msg.unit,
                        float(msg.sample_rate_hz),
                        int(msg.first_sample_index),
                        _stamp_s(msg.header.stamp),
                        np.asarray(msg.data),
                        float(msg.full_scale),
                    )
                )
            elif msgtype == OPERATING_POINT:
                analyzer.operating_point(
                    _stamp_s(msg.header.stamp),
                    OperatingPoint(msg.pressure_bar, msg.speed_rpm, msg.disc_temperature_c, bool(msg.stale)),
                )
            elif msgtype == FLUID_PRESSURE:
                analyzer.pressure_sample(_stamp_s(msg.header.stamp), msg.fluid_pressure / 1e5)
            elif msgtype == BENCH_STATUS:
                stamp_ns = msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec or timestamp_ns
                runlog.update(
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
            if progress is not None and i % 200 == 0 and end_ns > start_ns:
                progress((timestamp_ns - start_ns) / (end_ns - start_ns))
    merger.flush()
    spans = runlog.steps
    if not spans and path.is_dir():
        try:
            from brake_bench.recording.runlog import StepSpan

            spans = [StepSpan(**s) for s in read_index(path).get('steps', [])]
        except Exception:
            spans = []
    steps = [
        Step(
            s.run_id,
            s.step_index,
            s.start_ns * 1e-9,
            s.end_ns * 1e-9,
            s.pressure_setpoint_bar,
            s.speed_setpoint_rpm,
            s.matrix,
            s.outcome,
        )
        for s in spans
    ]
    return analyzer.finish(steps)


def _analyse(jobs: list[Any], options: Any, quiet: bool) -> list[Any]:
    """Every job's outcome in input order, on the batch the options say, with a progress bar."""
    from brake_bench.batch import Batch
    from brake_bench.batch.analysis import analyse_all
    from brake_bench.progress import Progress

    with Progress('analyze', len(jobs), 'recording', quiet=quiet) as bar, Batch(options) as batch:
        bar.say(f'analysing {len(jobs)} inputs in {options.describe()}')

        def done(i: int, outcome: Any) -> None:
            if options.in_process:
                bar.set(i + 1.0)
            else:
                bar.advance()
            a = outcome.analysis
            if a is None:
                bar.say(f'brake-bench analyze: {outcome.error}')
                return
            speed = a.duration_s / a.elapsed_s if a.elapsed_s > 0 else math.inf
            squeals = sum(1 for e in a.sound_events if e.is_squeal)
            bar.say(
                f'  {outcome.path}: {a.duration_s:.1f} s in {a.elapsed_s:.2f} s ({speed:.0f}x real time): '
                f'{squeals} squeals, {len(a.steps)} brake applications'
            )

        return analyse_all(jobs, batch, done, lambda i, share: bar.set(i + share))


def run(args: argparse.Namespace) -> int:
    """Analyse every input (an unreadable one is reported by name and skipped); 0 if all were analysed."""
    from brake_bench.batch import batch_options
    from brake_bench.batch.analysis import AnalysisJob
    from brake_bench.errors import BenchError
    from squeal_detector.errors import DetectorError
    from squeal_detector.offline.outputs import write_outputs

    try:
        settings = _settings(args.config)
    except (BenchError, DetectorError) as exc:
        print(f'brake-bench analyze: bad detector settings: {exc}', file=sys.stderr)
        return 2
    if args.out is None and args.dataset is None:
        print('brake-bench analyze: give --out DIR, --dataset DIR or both', file=sys.stderr)
        return 2
    channels = tuple(c.strip() for c in args.channels.split(',') if c.strip())
    jobs = [
        AnalysisJob(path, settings, channels, args.sensitivity_mv_per_pa, args.sensitivity_mv_per_g)
        for path in args.inputs
    ]
    try:
        archive = None
        if args.dataset is not None:
            from brake_bench.dataset.writer import DatasetWriter

            archive = DatasetWriter(args.dataset, campaign=args.campaign, pad_set=args.pad_set, date=args.date)
            jobs, skipped = archive.new_jobs(jobs)
            if skipped and not args.quiet:
                print(f'{skipped} recordings already in {args.dataset} with these settings: skipped', file=sys.stderr)
        outcomes = _analyse(jobs, batch_options(args).for_tasks(len(jobs)), args.quiet) if jobs else []
    except BenchError as exc:
        print(f'brake-bench analyze: {exc}', file=sys.stderr)
        return 2
    analyses, failures = [], []
    seen: dict[str, int] = {}
    for outcome in outcomes:
        if outcome.analysis is None:
            failures.append((str(outcome.path), outcome.error))
            continue
        analysis = outcome.analysis
        n = seen.get(analysis.source, 0)
        seen[analysis.source] = n + 1
        if n:
            analysis.source = f'{analysis.source}#{n + 1}'
        analyses.append(analysis)
    if archive is not None:
        written = archive.append(outcomes, jobs)
        print(f'added {written} recordings to the dataset {args.dataset}')
    if args.out is None or (archive is not None and not analyses and not failures):
        return 1 if failures else 0
    if not analyses:
        print('brake-bench analyze: nothing could be analysed', file=sys.stderr)
        return 2
    files = write_outputs(analyses, args.out, failures, plots=not args.no_plots)
    print(f'wrote {len(files)} files to {args.out} (report: {files["report.md"]})')
    return 1 if failures else 0
