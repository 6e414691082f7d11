"""Write an analysis folder: events.csv, vibration_events.csv, runs.csv, summary.json, PNGs, report.md, report.html."""

from __future__ import annotations

import re
from collections.abc import Sequence
from pathlib import Path

from squeal_detector.offline.analysis import RecordingAnalysis, Step
from squeal_detector.offline.header import TestHeader
from squeal_detector.offline.html_report import HTML_FILE, write_html_report
from squeal_detector.offline.plots import plot_campaign
from squeal_detector.offline.report import analysis_sections, write_report
from squeal_detector.offline.runs import EventRow, RunRow, recording_rows
from squeal_detector.offline.spectrogram_plots import (
    APPLICATION_FOLDER,
    SpectrogramSettings,
    application_figure,
    overview_figure,
    save,
)
from squeal_detector.offline.tables import write_events_csv, write_runs_csv, write_summary_json


def safe_name(name: str) -> str:
    """A file-name-safe form of a recording, run or channel name."""
    return re.sub(r'[^A-Za-z0-9_.-]+', '_', name).strip('_') or 'recording'


def _spectrograms(
    a: RecordingAnalysis, events: Sequence[EventRow], out_dir: Path, settings: SpectrogramSettings
) -> tuple[list[Path], list[Path]]:
    """(overview per channel, one per application and channel) of one recording."""
    overviews, apps = [], []
    mine = [r for r in events if r.source == a.source]
    steps = a.steps or [Step('', 0, a.t0_s, a.t0_s + a.duration_s)]
    for channel in a.spectrograms:
        png = out_dir / f'spectrogram_{safe_name(a.source)}_{safe_name(channel)}.png'
        overviews.append(save(overview_figure(a, channel, mine, settings), png))
        for s in steps:
            run = f'{safe_name(s.run_id)}_' if s.run_id else ''
            png = out_dir / APPLICATION_FOLDER / f'{safe_name(a.source)}_{run}step{s.step_index:03d}_{channel}.png'
            apps.append(save(application_figure(a, channel, s, mine, settings), png, dpi=100))
    return overviews, apps


def write_outputs(
    analyses: Sequence[RecordingAnalysis],
    out_dir: Path,
    failures: Sequence[tuple[str, str]] = (),
    *,
    title: str = 'Brake squeal analysis',
    plots: bool = True,
    header: TestHeader | None = None,
    spectrogram: SpectrogramSettings | None = None,
) -> dict[str, Path]:
    """Write every output of the analyses into out_dir (created); returns file label -> path."""
    out_dir.mkdir(parents=True, exist_ok=True)
    spectrogram = spectrogram or SpectrogramSettings()
    events: list[EventRow] = []
    runs: list[RunRow] = []
    for a in analyses:
        made = recording_rows(a)
        events.extend(made.events)
        runs.extend(made.runs)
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
        (out_dir / APPLICATION_FOLDER).mkdir(exist_ok=True)
        for a in analyses:
            overviews, apps = _spectrograms(a, events, out_dir, spectrogram)
            for png in overviews:
                files[png.name] = png
                images['spectrograms'].append(png.name)
            for png in apps:
                files[f'{APPLICATION_FOLDER}/{png.name}'] = png
        for png in plot_campaign(sound, runs, out_dir):
            files[png.name] = png
            images['campaign'].append(png.name)
    summary_path = out_dir / 'summary.json'
    names = [*files, 'summary.json', 'report.md', HTML_FILE]
    summary = write_summary_json(
        summary_path, analyses, runs, failures, names, header=header, spectrogram_db_range=spectrogram.db_range
    )
    files['summary.json'] = summary_path
    files['report.md'] = write_report(
        out_dir, title, analysis_sections(analyses, sound, runs, summary, images, failures)
    )
    files[HTML_FILE] = write_html_report(out_dir, title)
    return files
