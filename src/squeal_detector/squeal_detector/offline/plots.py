"""Plots of the analysis: spectrogram with brake pressure (thesis Fig. 5.4) and campaign views (Figs. 5.5-5.7)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from squeal_detector.offline.analysis import RecordingAnalysis
from squeal_detector.offline.runs import EventRow, RunRow


def _pyplot():
    import matplotlib

    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    return plt


def smooth_pressure(
    t: NDArray[np.float64],
    p: NDArray[np.float64],
    window_s: float = 0.5,
) -> NDArray[np.float64]:
    """Savitzky-Golay smoothing of the brake pressure (thesis 5.2.2: caliper vibration makes it fluctuate).

    Window window_s (odd number of samples at the median sample spacing), polynomial order 2; series too short
    for a window of 5 samples are returned as they are.
    """
    from scipy.signal import savgol_filter

    if len(p) < 5:
        return p.copy()
    dt = float(np.median(np.diff(t))) if len(t) > 1 else 0.0
    n = round(window_s / dt) if dt > 0 else 5
    n = max(5, min(n if n % 2 else n + 1, len(p) if len(p) % 2 else len(p) - 1))
    return savgol_filter(p, n, 2)


def plot_spectrogram(
    analysis: RecordingAnalysis,
    channel: str,
    path: Path,
    events: Sequence[EventRow] = (),
) -> Path:
    """Spectrogram of one channel (levels in dB) with the smoothed brake pressure over it and the events marked."""
    plt = _pyplot()
    spec = analysis.spectrograms[channel]
    times, freqs, levels = spec.matrix()
    rel = times - analysis.t0_s
    fig, ax = plt.subplots(figsize=(11, 5.5), constrained_layout=True)
    if levels.size:
        finite = levels[np.isfinite(levels)]
        vmax = float(np.percentile(finite, 99.9)) if finite.size else 0.0
        vmin = vmax - 70.0
        dt = float(np.median(np.diff(rel))) if len(rel) > 1 else analysis.settings.window_length_s
        extent = (float(rel[0]), float(rel[-1] + dt), float(freqs[0]) / 1000.0, float(freqs[-1]) / 1000.0)
        im = ax.imshow(
            levels,
            origin='lower',
            aspect='auto',
            extent=extent,
            cmap='magma',
            vmin=vmin,
            vmax=vmax,
            interpolation='nearest',
        )
        bar = fig.colorbar(im, ax=ax, pad=0.08)
        bar.set_label(
            f'bin level ({1 / analysis.settings.window_length_s:g} Hz bins, max-pooled) [dB re {spec.reference.label}]'
        )
    from matplotlib.patches import Rectangle

    for r in events:
        e = r.event
        if e.channel != channel:
            continue
        pad = 0.004 * e.frequency_hz
        ax.add_patch(
            Rectangle(
                (r.start_s, (e.frequency_min_hz - pad) / 1000.0),
                r.end_s - r.start_s,
                (e.frequency_max_hz - e.frequency_min_hz + 2 * pad) / 1000.0,
                fill=False,
                edgecolor='cyan' if e.is_squeal else 'deepskyblue',
                lw=0.9,
                ls='-' if e.is_squeal else ':',
            )
        )
        label = f'{e.frequency_hz:.0f} Hz' + ('' if e.is_squeal else f' ({e.harmonic_order}x)')
        ax.annotate(label, (r.start_s, e.frequency_max_hz / 1000.0 + 0.05), color='cyan', fontsize=7)
    ax.set_xlabel('time [s]')
    ax.set_ylabel('frequency [kHz]')
    s = analysis.settings
    ax.set_title(f'{analysis.source}: {channel} ({s.window} {s.window_length_s:g} s, {100 * s.overlap:g} % overlap)')
    tp, pp = analysis.pressure
    if len(tp):
        ax2 = ax.twinx()
        ax2.plot(tp - analysis.t0_s, pp, color='white', lw=0.5, alpha=0.35)
        ax2.plot(tp - analysis.t0_s, smooth_pressure(tp, pp), color='lime', lw=1.6, label='pressure (Savitzky-Golay)')
        ax2.set_ylabel('brake-line pressure [bar]')
        ax2.set_ylim(bottom=0.0)
        ax2.legend(loc='upper right', fontsize=8)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _scatter(
    path: Path,
    x: Sequence[float],
    y: Sequence[float],
    c: Sequence[float],
    xlabel: str,
    title: str,
    clabel: str = 'peak level [dB(A)]',
) -> Path:
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 5), constrained_layout=True)
    if len(x):
        sc = ax.scatter(x, np.asarray(y) / 1000.0, c=c, cmap='viridis', s=36, edgecolors='k', linewidths=0.4)
        fig.colorbar(sc, ax=ax).set_label(clabel)
    else:
        ax.text(0.5, 0.5, 'no squeal', ha='center', va='center', transform=ax.transAxes)
    ax.set_xlabel(xlabel)
    ax.set_ylabel('squeal frequency [kHz]')
    ax.set_title(title)
    ax.grid(alpha=0.3)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_campaign(events: Sequence[EventRow], runs: Sequence[RunRow], out_dir: Path) -> list[Path]:
    """Squeal frequency vs pressure and vs speed, and the squeals' levels by frequency (thesis Figs. 5.5-5.7).

    Only squeals are drawn (harmonics are not separate squeals).
    """
    sq = [r.event for r in events if r.event.is_squeal and math.isfinite(r.event.peak_spl_dba)]
    f = [e.frequency_hz for e in sq]
    spl = [e.peak_spl_dba for e in sq]
    p = [e.operating_point.pressure_bar for e in sq]
    v = [e.operating_point.speed_rpm for e in sq]
    paths = [
        _scatter(
            out_dir / 'squeal_frequency_vs_pressure.png',
            p,
            f,
            spl,
            'brake-line pressure [bar]',
            f'Squeal frequency vs pressure ({len(sq)} squeals, thesis Fig. 5.6)',
        ),
        _scatter(
            out_dir / 'squeal_frequency_vs_speed.png',
            v,
            f,
            spl,
            'disc speed [rpm]',
            f'Squeal frequency vs speed ({len(sq)} squeals, thesis Fig. 5.7)',
        ),
    ]
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 5), constrained_layout=True)
    if sq:
        ax.stem(np.asarray(f) / 1000.0, spl, basefmt=' ', bottom=60.0)
    ax.axhline(70.0, color='r', lw=0.8, ls='--', label='SAE J2521 70 dB(A)')
    n_sq = sum(1 for r in runs if r.squeal)
    ax.set_title(f'Measured squeals ({len(sq)} in {n_sq} of {len(runs)} brake applications, thesis Fig. 5.5)')
    ax.set_xlabel('squeal frequency [kHz]')
    ax.set_ylabel('peak level [dB(A)]')
    ax.legend(loc='lower right', fontsize=8)
    ax.grid(alpha=0.3)
    path = out_dir / 'squeal_levels.png'
    fig.savefig(path, dpi=110)
    plt.close(fig)
    paths.append(path)
    return paths
