"""`brake-bench analyze` as a batch: one task per input (a bag or a WAV/FLAC file), in input order.

What a task runs is imported at the top: the process that imports this module forks its local workers with it.

A task never raises for a bad input: it returns the error line naming the input, so one damaged recording
does not stop an archive's analysis (its intact neighbours are kept).
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from brake_bench.batch.cluster import Batch
from brake_bench.errors import BenchError
from brake_bench.recording.bag_analysis import analyze_bag, is_bag
from squeal_detector.offline.audiofile import analyze_audio_file, is_audio_file
from squeal_detector.offline.mdf4file import analyze_mdf4, is_mdf4_file
from squeal_detector.offline.runs import recording_rows

if TYPE_CHECKING:
    from squeal_detector.offline.analysis import RecordingAnalysis
    from squeal_detector.settings import DetectorSettings


@dataclass(frozen=True)
class AnalysisJob:
    """What one task analyses and how (the analyze options that reach the detector)."""

    path: Path
    settings: DetectorSettings
    channels: tuple[str, ...] = ('audio', 'vibration')
    sensitivity_mv_per_pa: float | None = None
    sensitivity_mv_per_g: float | None = None
    quiet: bool = False
    """No damage lines on stderr (they are in the analysis either way)."""
    spectrograms: bool = True
    """Send the spectrograms back (only plots draw them; without, a result is a fraction of the bytes)."""

    def detector_options(self) -> dict[str, object]:
        """Everything that decides the analysis's result (what a dataset keys its re-run check on)."""
        return {
            'settings': self.settings.to_mapping(),
            'channels': list(self.channels),
            'sensitivity_mv_per_pa': self.sensitivity_mv_per_pa,
            'sensitivity_mv_per_g': self.sensitivity_mv_per_g,
        }


@dataclass
class AnalysisOutcome:
    """The analysis of one input, or the one line saying why it could not be analysed."""

    path: Path
    analysis: RecordingAnalysis | None = None
    error: str = ''


def analyse_input(job: AnalysisJob, progress: Callable[[float], None] | None = None) -> AnalysisOutcome:
    """Analyse one input (the batch task); progress(share) within it when run in this process."""
    path = job.path
    try:
        if not path.exists():
            msg = f'{path}: no such file or folder'
            raise BenchError(msg)
        if is_audio_file(path):
            analysis = analyze_audio_file(
                path,
                job.settings,
                channels=job.channels,
                sensitivity_mv_per_pa=job.sensitivity_mv_per_pa,
                sensitivity_mv_per_g=job.sensitivity_mv_per_g,
                progress=progress,
            )
        elif is_mdf4_file(path):
            analysis = analyze_mdf4(path, job.settings, progress)
        elif is_bag(path):
            analysis = analyze_bag(path, job.settings, progress, quiet=job.quiet)
        else:
            msg = f'{path}: not a rosbag2 recording nor a WAV/FLAC file'
            raise BenchError(msg)
    except (BenchError, OSError) as exc:
        text = str(exc) if str(path) in str(exc) else f'{path}: {exc}'
        return AnalysisOutcome(path, error=text)
    if not job.spectrograms:
        analysis.spectrograms = {}
    recording_rows(analysis)  # the tables' rows, made here on the worker rather than by the writing process
    return AnalysisOutcome(path, analysis)


def analyse_all(
    jobs: Sequence[AnalysisJob],
    batch: Batch,
    on_result: Callable[[int, AnalysisOutcome], None] | None = None,
    on_share: Callable[[int, float], None] | None = None,
) -> list[AnalysisOutcome]:
    """Every job's outcome in the jobs' order; on_share(index, share) within an input only in this process."""
    if batch.options.in_process and on_share is not None:
        outcomes = []
        for i, job in enumerate(jobs):
            outcomes.append(analyse_input(job, functools.partial(on_share, i)))
            if on_result is not None:
                on_result(i, outcomes[-1])
        return outcomes
    return batch.map(analyse_input, jobs, on_result)
