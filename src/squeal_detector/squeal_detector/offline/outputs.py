"""Write an analysis folder: events.csv, vibration_events.csv, runs.csv, summary.json, PNGs and report.md."""

from __future__ import annotations

import re
from collections.abc import Sequence
from pathlib import Path

from squeal_detector.offline.analysis import RecordingAnalysis
from squeal_detector.offline.plots import plot_campaign, plot_spectrogram
from squeal_detector.offline.report import analysis_sections, write_report
from squeal_detector.offline.runs import EventRow, RunRow, event_rows, run_rows
from squeal_detector.offline.tables import write_events_csv, write_runs_csv, write_summary_json


def _safe(name: str) -> str:
    return re.sub(r'[^A-Za-z0-9_.-]+', '_', name).strip('_') or 'recording'


def write_outputs(
    analyses: Sequence[RecordingAnalysis],
    out_dir: Path,
    failures: Sequence[tuple[str, str]] = (),
    *,
    title: str = 'Brake squeal analysis',
    plots: bool = True,
) -> dict[str, Path]:
    """Write every output of the analyses into out_dir (created); returns file label -> path."""
    out_dir.mkdir(parents=True, exist_ok=True)
    events: list[EventRow] = []
    runs: list[RunRow] = []
    for a in analyses:
        events.extend(event_rows(a))
        runs.extend(run_rows(a))
    sound_ids = {id(e) for a in analyses for e in a.sound_events}
    sound = [r for r in events if id(r.event) in sound_ids]
    vibration = [r for r in events if id(r.event) not in sound_ids]
    files: dict[str, Path] = {
        'events.csv': write_events_csv(out_dir / 'events.csv', sound),
        'vibration_events.csv': write_events_csv(out_dir / 'vibration_events.csv', vibration),
        'runs.csv': write_runs_csv(out_dir / 'runs.csv', runs),
    }
    images: dict[str, list[str]] = {'spectrograms': [], 'campaign': []}
    if plots:
        for a in analyses:
            for channel in a.spectrograms:
                png = out_dir / f'spectrogram_{_safe(a.source)}_{_safe(channel)}.png'
                files[png.name] = plot_spectrogram(a, channel, png, [r for r in events if r.source == a.source])
                images['spectrograms'].append(png.name)
        for png in plot_campaign(sound, runs, out_dir):
            files[png.name] = png
            images['campaign'].append(png.name)
    summary_path = out_dir / 'summary.json'
    names = [*files, 'summary.json', 'report.md']
    summary = write_summary_json(summary_path, analyses, runs, failures, names)
    files['summary.json'] = summary_path
    files['report.md'] = write_report(
        out_dir, title, analysis_sections(analyses, sound, runs, summary, images, failures)
    )
    return files
