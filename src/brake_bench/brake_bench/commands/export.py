"""`brake-bench export`: cut a recording into files other tools read.

`--wav`: each brake application and each squeal event of the microphone as a WAV (float, samples in Pa) or FLAC
(24-bit, full scale 200 Pa) to listen to or analyse again; the file's comment states the unit and the sensitivity
(`brake-bench analyze` reads it back), files are named by recording, run, step and frequency, and export.csv
lists them. Cuts start on the detector's STFT hop grid, so the frames of a cut are those of the recording.
`--mdf4 FILE`: the whole recording as ASAM MDF 4.10 (every channel in its unit) for asammdf, Vector and Dewesoft tools.
Progress bars with an ETA on stderr (brake_bench.progress: the analysis, then the files written); none with
`--quiet` or when stderr is not a terminal.
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

HELP = (
    'Export a recording: per-application and per-event WAV/FLAC files in Pa (--wav --out DIR), '
    'or the whole bag as MDF4 (--mdf4 FILE.mf4)'
)

FLAC_FULL_SCALE_PA = 200.0
"""Full scale of 24-bit FLAC exports [Pa] (140 dB SPL): 24 uPa resolution."""
EVENT_MARGIN_S = 0.5
"""Audio kept before and after an event [s]."""
APPLICATION_MARGIN_S = 0.5


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of `export`."""
    parser.add_argument('input', type=Path, metavar='INPUT', help='rosbag2 recording or WAV/FLAC file')
    parser.add_argument('--out', type=Path, metavar='DIR', help='with --wav: folder to write')
    parser.add_argument('--wav', action='store_true', help='audio cuts of every application and every event')
    parser.add_argument('--mdf4', type=Path, metavar='FILE', help='write the recording as ASAM MDF4 to FILE (.mf4)')
    parser.add_argument('--flac', action='store_true', help='with --wav: FLAC (24-bit) instead of float WAV')
    parser.add_argument('--channel', default='audio', help='microphone channel to cut (default: %(default)s)')
    parser.add_argument(
        '--config',
        type=Path,
        default=None,
        help='parameter file whose squeal_detector section sets the detector (default: config/bench.yaml)',
    )
    parser.add_argument(
        '--sensitivity-mv-per-pa',
        type=float,
        default=None,
        metavar='MV',
        help='a WAV/FLAC input holds volts of this microphone sensitivity',
    )
    parser.add_argument('--quiet', action='store_true', help='no progress output (damage and warnings still show)')


@dataclass(frozen=True)
class Cut:
    """One exported file: what it holds and where in the recording it comes from."""

    path: Path
    kind: str
    """'application' or 'event'."""
    run_id: str
    step_index: int
    start_s: float
    end_s: float
    """Span from the recording's start [s]."""
    frequency_hz: float = math.nan
    peak_spl_dba: float = math.nan


@dataclass(frozen=True)
class Signal:
    """One channel of a recording: its samples [Pa] and the stamp of its first one."""

    samples: Any
    sample_rate_hz: float
    first_stamp_s: float
    """Time of samples[0] from the recording's start [s]."""
    first_index: int
    """Stream sample index of samples[0] (the STFT's frame grid counts from index 0)."""
    missing_samples: int = 0


def bag_signal(path: Path, channel: str) -> Signal:
    """The samples of one SignalChunk channel of a bag, placed by their sample index (gaps filled with zeros)."""
    import numpy as np

    from brake_bench.bag import read_messages
    from brake_bench.errors import BenchError

    parts: list[tuple[int, Any]] = []
    fs, first_stamp, first_index = math.nan, math.nan, None
    for m in read_messages(path):
        if m.msgtype != 'brake_bench_msgs/msg/SignalChunk' or m.msg.channel != channel:
            continue
        index = int(m.msg.first_sample_index)
        if first_index is None:
            fs = float(m.msg.sample_rate_hz)
            first_index = index
            first_stamp = m.msg.header.stamp.sec + m.msg.header.stamp.nanosec * 1e-9
        parts.append((index, np.asarray(m.msg.data, dtype=np.float32)))
    if first_index is None:
        msg = f'{path}: no SignalChunk of channel {channel!r} recorded'
        raise BenchError(msg)
    end = max(i + len(d) for i, d in parts)
    samples = np.zeros(end - first_index, dtype=np.float32)
    covered = 0
    for i, d in parts:
        samples[i - first_index : i - first_index + len(d)] = d
        covered += len(d)
    return Signal(samples, fs, first_stamp, first_index, max(0, len(samples) - covered))


def audio_signal(path: Path, column: int, sensitivity_mv_per_pa: float | None) -> Signal:
    """One column of a WAV/FLAC in Pa (volts of the given or stated sensitivity, else taken as Pa)."""
    import soundfile

    from squeal_detector.offline.audiofile import file_sensitivity_mv_per_pa

    data, fs = soundfile.read(str(path), dtype='float32', always_2d=True)
    sens = sensitivity_mv_per_pa or file_sensitivity_mv_per_pa(path)
    scale = 1.0 if sens is None else 1000.0 / sens
    return Signal(data[:, column] * scale, float(fs), 0.0, 0)


def cut(signal: Signal, start_s: float, end_s: float, hop_samples: int) -> tuple[Any, float, float]:
    """(samples, start, end [s from the recording's start]) of a span, its start on the STFT hop grid."""
    fs = signal.sample_rate_hz
    t_first = signal.first_stamp_s
    first = signal.first_index
    lo = (first + math.floor((start_s - t_first) * fs)) // hop_samples * hop_samples  # frames lie on index k*hop
    lo = max(lo, -(-first // hop_samples) * hop_samples) - first
    hi = min(len(signal.samples), math.ceil((end_s - t_first) * fs))
    return signal.samples[lo:hi], t_first + lo / fs, t_first + hi / fs


def _write(path: Path, samples: Any, fs: float, flac: bool, info: Mapping[str, str | float]) -> Path:
    from squeal_detector.offline.audiofile import write_audio_file

    if flac:
        meta = {'unit': 'Pa', 'sensitivity_mv_per_pa': 1000.0 / FLAC_FULL_SCALE_PA, **info}
        write_audio_file(path, samples / FLAC_FULL_SCALE_PA, fs, subtype='PCM_24', metadata=meta)
    else:
        write_audio_file(
            path, samples, fs, subtype='FLOAT', metadata={'unit': 'Pa', 'sensitivity_mv_per_pa': 1000.0, **info}
        )
    return path


def export_wav(
    analysis: Any,
    signal: Signal,
    out: Path,
    channel: str,
    flac: bool,
    progress: Callable[[int, int], None] | None = None,
) -> list[Cut]:
    """Write every application and every squeal event (fundamentals) of the channel; returns what was written.

    progress(written, total) is called after each file.
    """
    from squeal_detector.offline.outputs import safe_name
    from squeal_detector.offline.runs import recording_rows
    from squeal_detector.stft import StftPlan

    hop = StftPlan.build(analysis.settings, signal.sample_rate_hz).hop_samples
    ext = '.flac' if flac else '.wav'
    source = safe_name(Path(analysis.source).stem)
    cuts: list[Cut] = []
    for folder in ('applications', 'events'):
        (out / folder).mkdir(parents=True, exist_ok=True)
    made = recording_rows(analysis)
    runs = made.runs
    events = [row for row in made.events if row.event.channel == channel and row.event.is_squeal]
    total = len(runs) + len(events)

    def written(cut: Cut) -> None:
        cuts.append(cut)
        if progress is not None:
            progress(len(cuts), total)

    for r in runs:
        run = f'{safe_name(r.run_id)}_' if r.run_id else ''
        name = f'{source}_{run}step{max(r.step_index, 0):03d}{ext}'
        samples, t0, t1 = cut(signal, r.start_s - APPLICATION_MARGIN_S, r.end_s + APPLICATION_MARGIN_S, hop)
        info = {'run_id': r.run_id or '-', 'step_index': str(r.step_index), 'start_s': f'{t0:.4f}'}
        path = _write(out / 'applications' / name, samples, signal.sample_rate_hz, flac, info)
        written(Cut(path, 'application', r.run_id, r.step_index, t0, t1))
    for row in events:
        e = row.event
        run = f'{safe_name(row.run_id)}_' if row.run_id else ''
        name = f'{source}_{run}step{max(row.step_index, 0):03d}_{e.frequency_hz:.0f}Hz_e{e.event_id}{ext}'
        samples, t0, t1 = cut(signal, row.start_s - EVENT_MARGIN_S, row.end_s + EVENT_MARGIN_S, hop)
        info = {'run_id': row.run_id or '-', 'step_index': str(row.step_index), 'start_s': f'{t0:.4f}'}
        path = _write(out / 'events' / name, samples, signal.sample_rate_hz, flac, info)
        written(Cut(path, 'event', row.run_id, row.step_index, t0, t1, e.frequency_hz, e.peak_spl_dba))
    return cuts


def write_index(path: Path, cuts: list[Cut], out: Path) -> Path:
    """export.csv: one row per written file."""
    with path.open('w', newline='') as f:
        w = csv.writer(f)
        w.writerow(['file', 'kind', 'run_id', 'step_index', 'start_s', 'end_s', 'frequency_hz', 'peak_spl_dba'])
        for c in cuts:
            w.writerow(
                [
                    str(c.path.relative_to(out)),
                    c.kind,
                    c.run_id,
                    c.step_index,
                    f'{c.start_s:.4f}',
                    f'{c.end_s:.4f}',
                    '' if math.isnan(c.frequency_hz) else f'{c.frequency_hz:.2f}',
                    '' if math.isnan(c.peak_spl_dba) else f'{c.peak_spl_dba:.2f}',
                ]
            )
    return path


def export_mdf4(args: argparse.Namespace) -> int:
    """--mdf4: every channel, operating point, pressure, stop number and controller steps into one MDF4 file."""
    from brake_bench.errors import BenchError
    from brake_bench.recording.mdf4_export import export_mdf4 as write

    out: Path = args.mdf4
    for parent in out.parents:
        if parent.exists():
            if not parent.is_dir():
                msg = f'--mdf4 {out}: {parent} is a file, not a folder'
                raise BenchError(msg)
            break
    if out.is_dir():
        msg = f'--mdf4 {out}: is a folder; give a file name (.mf4)'
        raise BenchError(msg)
    if not args.input.exists():
        msg = f'{args.input}: no such file or folder'
        raise BenchError(msg)
    path = write(args.input, out)
    print(f'wrote {path} (MDF4)')
    return 0


def run(args: argparse.Namespace) -> int:
    """Export the chosen kind of files; bad input raises BenchError (one line, exit 2)."""
    from brake_bench.commands.analyze import _settings
    from brake_bench.errors import BenchError
    from brake_bench.progress import Progress
    from brake_bench.recording.bag_analysis import analyze_bag, is_bag
    from squeal_detector.offline.audiofile import analyze_audio_file, is_audio_file

    if not args.wav and args.mdf4 is None:
        msg = 'choose what to export: --wav (with --out DIR) or --mdf4 FILE'
        raise BenchError(msg)
    if args.mdf4 is not None:
        export_mdf4(args)
        if not args.wav:
            return 0
    path: Path = args.input
    if not path.exists():
        msg = f'{path}: no such file or folder'
        raise BenchError(msg)
    if args.out is None:
        msg = '--wav needs --out DIR, the folder to write'
        raise BenchError(msg)
    settings = _settings(args.config)
    audio, bag = is_audio_file(path), is_bag(path)
    if not (audio or bag):
        msg = f'{path}: not a rosbag2 recording nor a WAV/FLAC file'
        raise BenchError(msg)
    with Progress(f'export: analysing {path.name}', 1.0, 'recording', quiet=args.quiet) as bar:
        if audio:
            analysis = analyze_audio_file(
                path,
                settings,
                channels=(args.channel,),
                sensitivity_mv_per_pa=args.sensitivity_mv_per_pa,
                progress=bar.set,
            )
            signal = audio_signal(path, 0, args.sensitivity_mv_per_pa)
        else:
            analysis = analyze_bag(path, settings, progress=bar.set, quiet=args.quiet)
            signal = bag_signal(path, args.channel)
        bar.set(1.0)
    signal = dataclasses.replace(signal, first_stamp_s=signal.first_stamp_s - analysis.t0_s)
    with Progress('export: writing', 0, 'file', quiet=args.quiet) as bar:
        cuts = export_wav(analysis, signal, args.out, args.channel, args.flac, bar.set)
    index = write_index(args.out / 'export.csv', cuts, args.out)
    n_app = sum(1 for c in cuts if c.kind == 'application')
    note = f' ({signal.missing_samples} missing samples written as silence)' if signal.missing_samples else ''
    print(f'wrote {n_app} application and {len(cuts) - n_app} event files to {args.out} (index: {index}){note}')
    return 0
