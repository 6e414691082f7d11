"""Benchmark of batch analysis at archive scale: 1 vs 2 Dask workers, the campaign dataset's load, filter, re-run.

Made here: 100 simulated bench recordings (rosbag2, 30 s of 20 kHz audio each, 20 brake applications, so
2,000 applications). Measured in one run, so that the machine's load (printed) weighs on both sides alike:
`brake-bench analyze` over all of them, each run a process of its own as a user runs it (imports included), in
one process (--workers 1) and on a 2-worker LocalCluster (cluster start-up included), alternately, as the best
wall time of each and their ratio; a 2,000-application dataset's load and filtered load (best of 5); an
incremental re-run over the archive with 20 recordings new to the dataset, and one with none.
Not a test: prints numbers.

Usage: python bench/bench_scale.py [--recordings 100] [--seconds 30] [--applications 20] [--repeats 2] [--keep DIR]
"""

from __future__ import annotations

import argparse
import functools
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def _load() -> str:
    one, five, fifteen = os.getloadavg()
    return f'load average {one:.2f} / {five:.2f} / {fifteen:.2f} (1 / 5 / 15 min, {os.cpu_count()} cores)'


def _make(root: Path, n: int, seconds: float, applications: int) -> list[Path]:
    from brake_bench.batch import Batch, BatchOptions

    paths = [root / f'rec{k:03d}' for k in range(n)]
    missing = [(k, p) for k, p in enumerate(paths) if not (p / 'metadata.yaml').is_file()]
    for _, p in missing:
        shutil.rmtree(p, ignore_errors=True)
    with Batch(BatchOptions(workers=2).for_tasks(len(missing))) as batch:
        batch.map(functools.partial(_write, seconds=seconds, applications=applications), missing)
    return paths


def _write(item: tuple[int, Path], seconds: float, applications: int) -> None:
    from brake_bench.testing.simulated_recordings import write_simulated_recording

    seed, path = item
    write_simulated_recording(path, seed, duration_s=seconds, applications=applications, matrix='bench')


def _analyze(argv: list[str]) -> float:
    """Wall time of one `brake-bench analyze` in a process of its own, as a user runs it (imports included)."""
    start = time.perf_counter()
    done = subprocess.run(
        [sys.executable, '-m', 'brake_bench.cli', 'analyze', *argv, '--quiet', '--no-plots'],
        capture_output=True,
        text=True,
        check=False,
    )
    elapsed = time.perf_counter() - start
    if done.returncode != 0:
        msg = f'analyze {argv[-6:]} exited {done.returncode}: {done.stderr.strip()[-500:]}'
        raise SystemExit(msg)
    return elapsed


def _warm(_item: int) -> int:
    import brake_bench.batch.analysis
    import brake_bench.commands.analyze  # noqa: F401

    return os.getpid()


def _analysis_stage(paths: list[Path]) -> tuple[float, float, float]:
    """The batch alone: in process, then on a started 2-worker cluster whose workers have imported the task."""
    from brake_bench.batch import Batch, BatchOptions
    from brake_bench.batch.analysis import AnalysisJob, analyse_all
    from squeal_detector.settings import DetectorSettings

    jobs = [AnalysisJob(p, DetectorSettings(), quiet=True, spectrograms=False) for p in paths]
    start = time.perf_counter()
    with Batch(BatchOptions(workers=1)) as batch:
        analyse_all(jobs, batch)
    in_process = time.perf_counter() - start
    start = time.perf_counter()
    with Batch(BatchOptions(workers=2)) as batch:
        batch.map(_warm, [0, 1])
        startup = time.perf_counter() - start
        start = time.perf_counter()
        analyse_all(jobs, batch)
        on_two = time.perf_counter() - start
    return in_process, on_two, startup


def _best(fn: object, repeats: int = 5) -> tuple[float, object]:
    times, out = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        out = fn()  # type: ignore[operator]
        times.append(time.perf_counter() - start)
    return min(times), out


def main() -> int:
    """Make the archive, time the batch analyses and the dataset, print the numbers."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--recordings', type=int, default=100)
    parser.add_argument('--seconds', type=float, default=30.0)
    parser.add_argument('--applications', type=int, default=20)
    parser.add_argument('--repeats', type=int, default=2, help='alternate runs of each analyze (best of each)')
    parser.add_argument('--keep', type=Path, default=None, help='keep the archive in this folder (reused if there)')
    args = parser.parse_args()
    from brake_bench import dataset

    root = args.keep or Path(tempfile.mkdtemp(prefix='bench_scale_'))
    root.mkdir(parents=True, exist_ok=True)
    try:
        start = time.perf_counter()
        paths = _make(root / 'archive', args.recordings, args.seconds, args.applications)
        print(
            f'archive: {len(paths)} recordings of {args.seconds:g} s, {args.applications} applications each '
            f'({time.perf_counter() - start:.0f} s to make)'
        )
        inputs = [str(p) for p in paths]
        work = root / 'work'
        shutil.rmtree(work, ignore_errors=True)
        print(f'before the analyses: {_load()}')
        t1 = t2 = math.inf
        for k in range(args.repeats):
            one = _analyze([*inputs, '--out', str(work / 'one'), '--workers', '1'])
            print(f'analyze, 1 worker (this process), run {k + 1}: {one:.1f} s; {_load()}')
            two = _analyze([*inputs, '--out', str(work / 'two'), '--workers', '2'])
            print(f'analyze, 2 workers (LocalCluster, start-up included), run {k + 1}: {two:.1f} s; {_load()}')
            t1, t2 = min(t1, one), min(t2, two)
        audio_s = len(paths) * args.seconds
        print(
            f'speed-up 2 vs 1 workers (best of {args.repeats} each): {t1 / t2:.2f}x '
            f'({audio_s / t1:.0f}x / {audio_s / t2:.0f}x real time)'
        )
        stage1, stage2, startup = _analysis_stage(paths)
        print(
            f'analysis stage alone (the batch of {len(paths)} tasks, no start-up, imports nor writing): '
            f'{stage1:.1f} s in process, {stage2:.1f} s on 2 started workers: {stage1 / stage2:.2f}x; '
            f'cluster start-up and worker imports {startup:.1f} s; the rest of the command '
            f'(reading inputs list, tables, summary, reports) {t1 - stage1:.1f} s'
        )
        same = all(
            (work / 'one' / f).read_bytes() == (work / 'two' / f).read_bytes() for f in ('events.csv', 'runs.csv')
        )
        print(f'events.csv and runs.csv identical: {same}')

        data = work / 'dataset'
        n1, n2 = len(paths) // 2, len(paths) * 4 // 5
        _analyze([*inputs[:n1], '--dataset', str(data), '--campaign', 'c1', '--date', '2026-12-14', '--workers', '2'])
        _analyze(
            [
                *inputs[n1:n2],
                '--dataset',
                str(data),
                '--campaign',
                'c2',
                '--date',
                '2026-12-15',
                '--pad-set',
                'B',
                '--workers',
                '2',
            ]
        )
        before = len(dataset.recordings(data))
        t_inc = _analyze(
            [
                *inputs,
                '--dataset',
                str(data),
                '--campaign',
                'c2',
                '--date',
                '2026-12-16',
                '--pad-set',
                'B',
                '--workers',
                '2',
            ]
        )
        added = len(dataset.recordings(data)) - before
        print(f'incremental re-run over {len(paths)} recordings, {added} new: {t_inc:.1f} s; {_load()}')
        t_none = _analyze([*inputs, '--dataset', str(data), '--workers', '2'])
        print(f're-run with nothing new (hashes only): {t_none:.1f} s')
        t_load, apps = _best(lambda: dataset.applications(data))
        t_events, events = _best(lambda: dataset.events(data))
        t_filter, sub = _best(
            lambda: dataset.applications(data, campaign='c2', pad_set='B', date=('2026-12-15', '2026-12-16'))
        )
        print(f'dataset: {len(apps)} applications, {len(events)} events, {len(dataset.recordings(data))} recordings')
        print(f'load applications: {1e3 * t_load:.0f} ms; events: {1e3 * t_events:.0f} ms (best of 5)')
        print(f'filtered load (campaign c2, pad set B, 2 dates): {len(sub)} applications in {1e3 * t_filter:.0f} ms')
    finally:
        if args.keep is None:
            shutil.rmtree(root, ignore_errors=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
