"""Spectrograms people can compare: a fixed dB range, one per brake application and a campaign overview.

Thesis Fig. 5.4: the spectrogram with the (Savitzky-Golay smoothed) brake pressure over it. The colour range is
a setting, not the data's, so two runs read alike; event labels are spread so that they never overlap.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from squeal_detector.offline.analysis import RecordingAnalysis, Step
from squeal_detector.offline.plots import _pyplot, smooth_pressure
from squeal_detector.offline.runs import EventRow
from squeal_detector.offline.spectrogram import downsample, window

DEFAULT_DB_RANGE = (0.0, 100.0)
"""Colour range of microphone spectrograms [dB per bin re 20 uPa]: the background of a quiet bench (~10-20 dB per
5 Hz bin) to a 100 dB(A) squeal."""
VIBRATION_DB_OFFSET = -40.0
"""Accelerometer spectrograms use the same span shifted by this [dB re the vibration reference]."""
APPLICATION_FOLDER = 'applications'
"""Sub-folder of the analysis holding one spectrogram per brake application."""
_LABEL_GAP = 0.075
"""Smallest vertical distance between two event labels [axes fraction] (a 7 pt line on a 3 in figure)."""
_MARGIN_S = 1.0


@dataclass(frozen=True)
class SpectrogramSettings:
    """How spectrograms are drawn."""

    db_range: tuple[float, float] = DEFAULT_DB_RANGE
    """Colour range of microphone spectrograms [dB per bin re 20 uPa]."""

    def range_for(self, kind: str) -> tuple[float, float]:
        """The colour range of a channel kind ('sound' or 'vibration')."""
        lo, hi = self.db_range
        return (lo, hi) if kind == 'sound' else (lo + VIBRATION_DB_OFFSET, hi + VIBRATION_DB_OFFSET)


def spread_labels(positions: Sequence[float], gap: float, lo: float = 0.0, hi: float = 1.0) -> list[float]:
    """Label positions as near the given ones as they can be, at least gap apart, inside [lo, hi].

    The caller keeps at most (hi - lo) / gap + 1 labels; more cannot fit without overlapping.
    """
    order = sorted(range(len(positions)), key=lambda i: positions[i])
    placed = [min(max(positions[i], lo), hi) for i in order]
    for k in range(1, len(placed)):  # push up
        placed[k] = max(placed[k], placed[k - 1] + gap)
    if placed and placed[-1] > hi:  # then down from the top
        placed[-1] = hi
        for k in range(len(placed) - 2, -1, -1):
            placed[k] = min(placed[k], placed[k + 1] - gap)
    out = [0.0] * len(positions)
    for k, i in enumerate(order):
        out[i] = placed[k]
    return out


def _image(ax: Any, matrix: tuple[Any, Any, Any], t0: float, dt: float, vmin: float, vmax: float) -> Any:
    times, freqs, levels = matrix
    rel = times - t0
    extent = (float(rel[0]), float(rel[-1] + dt), float(freqs[0]) / 1000.0, float(freqs[-1]) / 1000.0)
    return ax.imshow(
        levels,
        origin='lower',
        aspect='auto',
        extent=extent,
        cmap='magma',
        vmin=vmin,
        vmax=vmax,
        interpolation='nearest',
    )


def _pressure(ax: Any, analysis: RecordingAnalysis, start: float, end: float, legend: bool, size: float = 10) -> None:
    tp, pp = analysis.pressure
    sel = (tp >= start) & (tp <= end)
    if not np.any(sel):
        return
    ax2 = ax.twinx()
    ax2.plot(tp[sel] - analysis.t0_s, pp[sel], color='white', lw=0.5, alpha=0.35)
    ax2.plot(tp[sel] - analysis.t0_s, smooth_pressure(tp[sel], pp[sel]), color='lime', lw=1.4, label='pressure')
    ax2.set_ylabel('pressure [bar]', fontsize=size)
    ax2.tick_params(labelsize=size)
    ax2.set_ylim(bottom=0.0)
    if legend:
        ax2.legend(loc='upper right', fontsize=7)


def application_figure(
    analysis: RecordingAnalysis,
    channel: str,
    step: Step,
    events: Sequence[EventRow],
    settings: SpectrogramSettings | None = None,
) -> Any:
    """The spectrogram of one brake application with its events boxed and labelled in the right margin."""
    from matplotlib.patches import Rectangle

    plt = _pyplot()
    settings = settings or SpectrogramSettings()
    spec = analysis.spectrograms[channel]
    vmin, vmax = settings.range_for(spec.reference.kind.value)
    fig, ax = plt.subplots(figsize=(5.6, 3.0), constrained_layout=True)
    start, end = step.start_s - _MARGIN_S, step.end_s + _MARGIN_S
    part = window(spec.matrix(), start, end)
    freqs = part[1]
    if len(part[0]):
        dt = float(np.median(np.diff(part[0]))) if len(part[0]) > 1 else analysis.settings.window_length_s
        im = _image(ax, part, analysis.t0_s, dt, vmin, vmax)
        bar = fig.colorbar(im, ax=ax, pad=0.1)
        bar.set_label(f'dB re {spec.reference.label}', fontsize=7)
        bar.ax.tick_params(labelsize=6.5)
    mine = [r for r in events if r.event.channel == channel and step.start_s <= r.event.peak_time_s <= step.end_s]
    f_lo, f_hi = float(freqs[0]), float(freqs[-1])
    capacity = int(1.0 / _LABEL_GAP) + 1
    labelled = sorted(mine, key=lambda r: -r.event.peak_spl_db)[:capacity]
    for r in mine:
        e = r.event
        ax.add_patch(
            Rectangle(
                (r.start_s, e.frequency_min_hz / 1000.0 - 0.03),
                r.end_s - r.start_s,
                (e.frequency_max_hz - e.frequency_min_hz) / 1000.0 + 0.06,
                fill=False,
                edgecolor='cyan' if e.is_squeal else 'deepskyblue',
                lw=0.9,
                ls='-' if e.is_squeal else ':',
            )
        )
    true_y = [(r.event.frequency_hz - f_lo) / (f_hi - f_lo) if f_hi > f_lo else 0.5 for r in labelled]
    for r, y0, y in zip(labelled, true_y, spread_labels(true_y, _LABEL_GAP), strict=True):
        e = r.event
        text = f'{e.frequency_hz:.0f} Hz' + (
            f' {e.peak_spl_dba:.0f} dB(A)' if e.is_squeal else f' ({e.harmonic_order}x)'
        )
        ax.annotate(
            text,
            xy=(1.0, y0),
            xycoords='axes fraction',
            xytext=(0.985, y),
            textcoords='axes fraction',
            fontsize=6.5,
            va='center',
            ha='right',
            color='white',
            gid='event-label',
            bbox={'boxstyle': 'square,pad=0.15', 'fc': 'black', 'ec': 'none', 'alpha': 0.55},
            arrowprops={'arrowstyle': '-', 'lw': 0.5, 'color': 'white'},
        )
    if len(mine) > len(labelled):
        ax.set_xlabel(f'time [s]   ({len(mine) - len(labelled)} more events in events.csv)', fontsize=7)
    else:
        ax.set_xlabel('time [s]', fontsize=7)
    ax.set_ylabel('frequency [kHz]', fontsize=7)
    ax.tick_params(labelsize=6.5)
    name = f'step {step.step_index}' if step.run_id else analysis.source
    op = ''
    if math.isfinite(step.pressure_setpoint_bar):
        op = f': {step.pressure_setpoint_bar:g} bar, {step.speed_setpoint_rpm:g} rpm'
    ax.set_title(f'{name}{op} ({channel})', fontsize=8)
    _pressure(ax, analysis, start, end, legend=False, size=6.5)
    return fig


def overview_figure(
    analysis: RecordingAnalysis,
    channel: str,
    events: Sequence[EventRow],
    settings: SpectrogramSettings | None = None,
) -> Any:
    """The whole recording pooled to at most 1600 columns, the applications' steps named where they fit."""
    plt = _pyplot()
    settings = settings or SpectrogramSettings()
    spec = analysis.spectrograms[channel]
    vmin, vmax = settings.range_for(spec.reference.kind.value)
    fig, ax = plt.subplots(figsize=(11, 5.0), constrained_layout=True)
    matrix = downsample(spec.matrix())
    if len(matrix[0]):
        dt = float(np.median(np.diff(matrix[0]))) if len(matrix[0]) > 1 else analysis.settings.window_length_s
        im = _image(ax, matrix, analysis.t0_s, dt, vmin, vmax)
        fig.colorbar(im, ax=ax, pad=0.08).set_label(
            f'bin level ({1 / analysis.settings.window_length_s:g} Hz bins, max-pooled) [dB re {spec.reference.label}]'
        )
    for r in events:
        if r.event.channel == channel and r.event.is_squeal:
            ax.plot([r.start_s, r.end_s], [r.event.frequency_hz / 1000.0] * 2, color='cyan', lw=1.2)
    duration = max(analysis.duration_s, 1e-9)
    width = 0.045  # a label of 'step 12' at 7 pt on an 11 in axes [axes fraction], with room
    last = -math.inf
    for s in analysis.steps:
        x = (s.start_s - analysis.t0_s) / duration
        ax.axvspan(s.start_s - analysis.t0_s, s.end_s - analysis.t0_s, ymin=0.97, ymax=1.0, color='white', alpha=0.6)
        if x - last >= width:
            ax.text(x, 1.01, str(s.step_index), transform=ax.transAxes, fontsize=7, gid='step-label')
            last = x
    ax.set_xlabel('time [s]')
    ax.set_ylabel('frequency [kHz]')
    st = analysis.settings
    ax.set_title(
        f'{analysis.source}: {channel}, whole recording (numbers: brake applications; {st.window} '
        f'{st.window_length_s:g} s, {100 * st.overlap:g} % overlap)',
        pad=14,
    )
    _pressure(ax, analysis, -math.inf, math.inf, legend=True)
    return fig


def save(fig: Any, path: Path, dpi: int = 110) -> Path:
    """Write a figure and free it."""
    plt = _pyplot()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path
