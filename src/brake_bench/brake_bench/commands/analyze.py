"""`brake-bench analyze`: re-run the squeal detector over recordings and write the analysis folder.

Inputs are rosbag2 recordings of the bench (a bag, or a folder of split bags) and WAV/FLAC files. Bags are
split into brake applications by their recorded /bench/status (run_id, step_index); the operating point comes
from /bench/operating_point, the pressure drawn over the spectrograms from /bench/pressure when recorded.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path
from typing import Any

HELP = (
    'Analyse bench recordings (rosbag2) and WAV/FLAC files: events.csv, runs.csv, summary.json, '
    'spectrograms, campaign plots, report.md and a self-contained report.html'
)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of `analyze`."""
    parser.add_argument(
        'inputs',
        nargs='+',
        type=Path,
        metavar='INPUT',
        help='rosbag2 recordings (bag or folder of split bags), MDF4 files (.mf4) and WAV/FLAC files',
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
    parser.add_argument(
        '--spectrogram-db',
        default='0,100',
        metavar='MIN,MAX',
        help='fixed colour range of microphone spectrograms [dB per bin re 20 uPa; accelerometers 40 dB lower] '
        '(default: %(default)s)',
    )
    parser.add_argument(
        '--header',
        action='append',
        default=[],
        metavar='KEY=VALUE',
        help='a test-header value for the report (pad_set, brake_model, ambient_temperature_c, '
        'ambient_humidity_percent, ...); repeatable',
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


def _spectrogram_settings(text: str) -> Any:
    from squeal_detector.offline.spectrogram_plots import SpectrogramSettings

    try:
        lo, hi = (float(x) for x in text.split(','))
    except ValueError:
        msg = f'--spectrogram-db {text!r}: expected MIN,MAX in dB, e.g. 0,100'
        raise ValueError(msg) from None
    if not lo < hi:
        msg = f'--spectrogram-db {text!r}: MIN must be below MAX'
        raise ValueError(msg)
    return SpectrogramSettings((lo, hi))


def _header(analyses: list[Any], args: argparse.Namespace) -> Any:
    """The report's test header: matrix, bench file, dates and revision from the inputs, the rest from --header."""
    from brake_bench.bringup import default_config_path
    from cea_predictor.model import default_model_path
    from squeal_detector.offline.header import (
        TestHeader,
        parse_header_items,
        recording_date,
        software_revision,
        utc_date,
    )

    matrices = sorted({s.matrix for a in analyses for s in a.steps if s.matrix})
    model = default_model_path()
    bench = args.config or default_config_path()
    values = {
        'brake_model': str(model) if model.is_file() else 'not recorded',
        'matrix': ', '.join(matrices) or 'not recorded',
        'bench': str(bench) if Path(bench).is_file() else 'not recorded',
        'recorded': '; '.join(recording_date(a.t0_s, Path(a.path)) for a in analyses),
        'analysed': utc_date(time.time()),
        'software_revision': software_revision(),
    }
    values.update(parse_header_items(args.header))
    return TestHeader(**values)


def check_out_dir(out: Path) -> None:
    """Refuse, before any analysis, a --out that names a file or a place that cannot be written."""
    import os

    from brake_bench.errors import BenchError

    if out.exists() and not out.is_dir():
        msg = f'--out {out}: exists and is not a folder'
        raise BenchError(msg)
    existing = out
    while not existing.exists() and existing != existing.parent:
        existing = existing.parent
    if not existing.is_dir():
        msg = f'--out {out}: cannot be created: {existing} is a file, not a folder'
        raise BenchError(msg)
    if not os.access(existing, os.W_OK | os.X_OK):
        msg = f'--out {out}: cannot write in {existing} (permission denied or read-only)'
        raise BenchError(msg)


def _analyse(jobs: list[Any], options: Any, quiet: bool) -> list[Any]:
    """Every job's outcome in input order, on the batch the options say, with a progress bar."""
    from bench_config.text import plural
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
                bar.warn(f'brake-bench analyze: {outcome.error}')
                return
            speed = a.duration_s / a.elapsed_s if a.elapsed_s > 0 else math.inf
            squeals = sum(1 for e in a.sound_events if e.is_squeal)
            applications = len(a.steps) or 1  # without run steps the recording is one application
            bar.say(
                f'  {outcome.path}: {a.duration_s:.1f} s in {a.elapsed_s:.2f} s ({speed:.0f}x real time): '
                f'{plural(squeals, "squeal")}, {plural(applications, "brake application")}'
            )

        return analyse_all(jobs, batch, done, lambda i, share: bar.set(i + share))


def run(args: argparse.Namespace) -> int:
    """Analyse every input (an unreadable one is named and skipped); 0 if all were analysed whole, 1 if any was not."""
    from brake_bench.batch import batch_options
    from brake_bench.batch.analysis import AnalysisJob
    from brake_bench.errors import BenchError
    from squeal_detector.offline.audiofile import uncalibrated_pcm
    from squeal_detector.offline.outputs import write_outputs

    settings = _settings(args.config)
    for option, value in (
        ('--sensitivity-mv-per-pa', args.sensitivity_mv_per_pa),
        ('--sensitivity-mv-per-g', args.sensitivity_mv_per_g),
    ):
        if value is not None and not (0 < value < math.inf):
            msg = f'{option} = {value!r}: the sensitivity must be a positive, finite number of mV'
            raise BenchError(msg)
    if args.out is None and args.dataset is None:
        msg = 'give --out DIR, --dataset DIR or both'
        raise BenchError(msg)
    if args.out is not None:
        check_out_dir(args.out)
    unscaled = uncalibrated_pcm(args.inputs, args.sensitivity_mv_per_pa)
    if unscaled:
        print(
            f'brake-bench analyze: warning: {", ".join(str(p) for p in unscaled)}: integer samples without a '
            'microphone sensitivity are read as pascals (full scale 1 Pa = 91 dB SPL), so squeals are likely missed; '
            'give --sensitivity-mv-per-pa (`brake-bench calibrate-mic` measures it)',
            file=sys.stderr,
            flush=True,
        )
    channels = tuple(c.strip() for c in args.channels.split(',') if c.strip())
    jobs = [
        AnalysisJob(
            path,
            settings,
            channels,
            args.sensitivity_mv_per_pa,
            args.sensitivity_mv_per_g,
            args.quiet,
            spectrograms=args.out is not None and not args.no_plots,
        )
        for path in args.inputs
    ]
    archive = None
    if args.dataset is not None:
        from brake_bench.dataset.writer import DatasetWriter

        archive = DatasetWriter(args.dataset, campaign=args.campaign, pad_set=args.pad_set, date=args.date)
        jobs, skipped = archive.new_jobs(jobs)
        if skipped and not args.quiet:
            print(f'{skipped} recordings already in {args.dataset} with these settings: skipped', file=sys.stderr)
    outcomes = _analyse(jobs, batch_options(args).for_tasks(len(jobs)), args.quiet) if jobs else []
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
    damaged = [a.source for a in analyses if any(d.lost for d in a.damage)]
    if args.out is not None and (analyses or archive is None or failures):
        if not analyses:
            msg = f'nothing could be analysed ({len(failures)} input(s) refused, each named above)'
            raise BenchError(msg)
        try:
            header = _header(analyses, args)
            spectrogram = _spectrogram_settings(args.spectrogram_db)
        except ValueError as exc:
            raise BenchError(str(exc)) from None
        files = write_outputs(
            analyses, args.out, failures, plots=not args.no_plots, header=header, spectrogram=spectrogram
        )
        print(f'wrote {len(files)} files to {args.out} (report: {files["report.md"]})')
    if damaged:
        print(
            f'brake-bench analyze: data lost in {", ".join(damaged)}: the damage is named above and in the report',
            file=sys.stderr,
        )
    return 1 if failures or damaged else 0
