"""Spectrograms people can compare: fixed colour range, one per application, labels that never overlap."""

from __future__ import annotations

import dataclasses
import itertools
from pathlib import Path

import pytest

from squeal_detector.offline.analysis import RecordingAnalysis, Step
from squeal_detector.offline.audiofile import analyze_audio_file, write_audio_file
from squeal_detector.offline.runs import event_rows
from squeal_detector.offline.spectrogram_plots import (
    SpectrogramSettings,
    application_figure,
    overview_figure,
    spread_labels,
)
from squeal_detector.synthetic import Tone, synthesize

FS = 20000.0


@pytest.fixture(scope='module')
def crowded(tmp_path_factory: pytest.TempPathFactory) -> RecordingAnalysis:
    """Ten squeals 60 Hz apart at once (3400-3940 Hz), 2-6 s of an 8 s recording."""
    tones = [Tone(3400.0 + 60.0 * k, 80.0 + k, 2.0, 6.0) for k in range(10)]
    path = tmp_path_factory.mktemp('crowded') / 'crowded.wav'
    write_audio_file(path, synthesize(8.0, FS, tones, noise_spl_db=40.0), FS)
    return analyze_audio_file(path, channels=('audio',))


def _boxes(fig: object, gid: str) -> list[object]:
    """Window extents of the texts (their boxes, leader lines left out) with this gid."""
    from matplotlib.text import Text

    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    texts = [t for ax in fig.axes for t in ax.texts if t.get_gid() == gid]
    return [Text.get_window_extent(t, renderer) for t in texts]


def test_spread_labels_keeps_order_gap_and_bounds() -> None:
    """Crowded positions are spread at least gap apart inside [0, 1], in their original order."""
    placed = spread_labels([0.5, 0.51, 0.52, 0.98, 0.99], 0.1)
    assert all(b - a >= 0.1 - 1e-12 for a, b in itertools.pairwise(sorted(placed)))
    assert placed == sorted(placed)
    assert min(placed) >= 0.0 and max(placed) <= 1.0
    assert spread_labels([0.2, 0.7], 0.1) == [0.2, 0.7]


def test_event_labels_of_an_application_never_overlap(crowded: RecordingAnalysis) -> None:
    """Ten simultaneous squeals 60 Hz apart: ten labels, no two of them overlapping on the figure."""
    rows = event_rows(crowded)
    assert sum(1 for r in rows if r.event.is_squeal) == 10
    step = Step('', 0, crowded.t0_s, crowded.t0_s + crowded.duration_s)
    fig = application_figure(crowded, 'audio', step, rows)
    boxes = _boxes(fig, 'event-label')
    assert len(boxes) == 10
    for a, b in itertools.combinations(boxes, 2):
        assert not a.overlaps(b)


def test_step_labels_of_a_long_campaign_never_overlap(crowded: RecordingAnalysis) -> None:
    """63 applications in the overview: the step numbers drawn do not overlap (some are left out)."""
    t0, d = crowded.t0_s, crowded.duration_s
    steps = [Step('r', k, t0 + k * d / 63, t0 + (k + 0.8) * d / 63) for k in range(63)]
    fig = overview_figure(dataclasses.replace(crowded, steps=steps), 'audio', event_rows(crowded))
    boxes = _boxes(fig, 'step-label')
    assert 5 <= len(boxes) < 63
    for a, b in itertools.combinations(boxes, 2):
        assert not a.overlaps(b)


def test_colour_range_is_the_setting_not_the_data(crowded: RecordingAnalysis, tmp_path: Path) -> None:
    """The default range is 0-100 dB for a microphone whatever the levels; a setting changes it."""
    step = Step('', 0, crowded.t0_s, crowded.t0_s + crowded.duration_s)
    fig = application_figure(crowded, 'audio', step, [])
    assert fig.axes[0].images[0].get_clim() == (0.0, 100.0)
    fig = overview_figure(crowded, 'audio', [], SpectrogramSettings((10.0, 90.0)))
    assert fig.axes[0].images[0].get_clim() == (10.0, 90.0)
    assert SpectrogramSettings().range_for('vibration') == (-40.0, 60.0)
