"""Plots of the analysis: the campaign views (thesis Figs. 5.5-5.7); spectrograms are in spectrogram_plots."""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from bench_config.text import plural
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


def scatter_figure(
    x: Sequence[float],
    y: Sequence[float],
    c: Sequence[float],
    xlabel: str,
    title: str,
    clabel: str = 'peak level [dB(A)]',
    missing: str = 'operating point',
) -> Any:
    """Squeal frequency against x; says so on the axes when there is no squeal or no x was recorded."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 5), constrained_layout=True)
    xs = np.asarray(x, dtype=np.float64)
    known = np.isfinite(xs)
    if np.any(known):
        sc = ax.scatter(
            xs[known],
            np.asarray(y)[known] / 1000.0,
            c=np.asarray(c)[known],
            cmap='viridis',
            s=36,
            edgecolors='k',
            linewidths=0.4,
        )
        fig.colorbar(sc, ax=ax).set_label(clabel)
    else:
        text = 'no squeal' if not len(xs) else f'no {missing} recorded for {plural(len(xs), "squeal")}'
        ax.text(0.5, 0.5, text, ha='center', va='center', transform=ax.transAxes)
    ax.set_xlabel(xlabel)
    ax.set_ylabel('squeal frequency [kHz]')
    ax.set_title(title)
    ax.grid(alpha=0.3)
    return fig


def _save(fig: Any, path: Path) -> Path:
    plt = _pyplot()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


CAMPAIGN_PLOTS = (
    'squeal_frequency_vs_pressure.png',
    'squeal_frequency_vs_speed.png',
    'squeal_frequency_vs_temperature.png',
    'squeal_levels.png',
)


def plot_campaign(events: Sequence[EventRow], runs: Sequence[RunRow], out_dir: Path) -> list[Path]:
    """Squeal frequency vs pressure, speed and disc temperature, and the squeals' levels by frequency.

    Thesis Figs. 5.5-5.7; the operating point of a squeal is the median over its time in the application's hold.
    Only squeals are drawn (harmonics are not separate squeals).
    """
    rows = [r for r in events if r.event.is_squeal and math.isfinite(r.event.peak_spl_dba)]
    f = [r.event.frequency_hz for r in rows]
    spl = [r.event.peak_spl_dba for r in rows]
    n = plural(len(rows), 'squeal')
    views = (
        ('pressure_bar', 'brake-line pressure (median in the hold) [bar]', 'pressure', ', thesis Fig. 5.6'),
        ('speed_rpm', 'disc speed (median in the hold) [rpm]', 'speed', ', thesis Fig. 5.7'),
        ('disc_temperature_c', 'disc temperature (median in the hold) [degC]', 'temperature', ''),
    )
    paths = [
        _save(
            scatter_figure(
                [getattr(r.point, attr) for r in rows],
                f,
                spl,
                label,
                f'Squeal frequency vs {name} ({n}{fig})',
                missing=name,
            ),
            out_dir / f'squeal_frequency_vs_{name}.png',
        )
        for attr, label, name, fig in views
    ]
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 5), constrained_layout=True)
    if rows:
        ax.stem(np.asarray(f) / 1000.0, spl, basefmt=' ', bottom=60.0)
    ax.axhline(70.0, color='r', lw=0.8, ls='--', label='SAE J2521 70 dB(A)')
    n_sq = sum(1 for r in runs if r.squeal)
    ax.set_title(f'Measured squeals ({n} in {n_sq} of {plural(len(runs), "brake application")}, thesis Fig. 5.5)')
    ax.set_xlabel('squeal frequency [kHz]')
    ax.set_ylabel('peak level [dB(A)]')
    ax.legend(loc='lower right', fontsize=8)
    ax.grid(alpha=0.3)
    path = out_dir / 'squeal_levels.png'
    fig.savefig(path, dpi=110)
    plt.close(fig)
    paths.append(path)
    return paths
