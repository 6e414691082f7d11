"""Plots of CEA results as the thesis draws them (Figs. 5.8, 5.9, 6.1, 6.2, 6.4), with matplotlib's Agg backend."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from cea_predictor.conditions import OperatingConditions
from cea_predictor.engine import CeaResult, solve_many
from cea_predictor.model import BrakeModel

SQUEAL_WINDOW_HZ = (3300.0, 3800.0)


def _pyplot():
    import matplotlib

    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    return plt


def _is_squeal(mode) -> bool:
    return mode.label.startswith('disc') and SQUEAL_WINDOW_HZ[0] <= mode.frequency_hz <= SQUEAL_WINDOW_HZ[1]


def complex_plane(result: CeaResult, path: Path) -> Path:
    """Fig. 5.8: every mode in the complex plane (real part vs frequency), unstable modes in red."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7, 4.5))
    stable = [m for m in result.modes if not m.unstable]
    unstable = list(result.unstable)
    ax.scatter([m.frequency_hz for m in stable], [m.real_part_per_s for m in stable], s=12, c='0.4', label='stable')
    ax.scatter(
        [m.frequency_hz for m in unstable], [m.real_part_per_s for m in unstable], s=30, c='red', label='unstable'
    )
    for m in unstable:
        ax.annotate(
            f'{m.frequency_hz:.0f} Hz\n{m.label}',
            (m.frequency_hz, m.real_part_per_s),
            fontsize=7,
            xytext=(3, 3),
            textcoords='offset points',
        )
    ax.axhline(0.0, color='k', lw=0.6)
    ax.margins(y=0.2)
    c = result.conditions
    ax.set(
        xlabel='frequency (imaginary part / 2 pi) [Hz]',
        ylabel='real part [1/s]',
        title=f'CEA {c.pressure_bar:g} bar, {c.speed_rpm:g} rpm, mu {c.mu:g}: {len(unstable)} unstable',
    )
    ax.legend(loc='lower left', fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def unstable_vs(results: Sequence[CeaResult], values: Sequence[float], xlabel: str, title: str, path: Path) -> Path:
    """Figs. 5.9 / 6.1: frequency of each unstable mode against a swept parameter; the disc squeal mode marked."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for x, r in zip(values, results, strict=True):
        others = [m for m in r.unstable if not _is_squeal(m)]
        disc = [m for m in r.unstable if _is_squeal(m)]
        ax.scatter(
            [x] * len(others),
            [m.frequency_hz for m in others],
            c='tab:blue',
            s=18,
            label='unstable' if x == values[0] else None,
        )
        ax.scatter(
            [x] * len(disc),
            [m.frequency_hz for m in disc],
            c='red',
            marker='*',
            s=90,
            label='disc-dominated (squeal) mode' if x == values[0] else None,
        )
    ax.set(xlabel=xlabel, ylabel='frequency of unstable mode [Hz]', title=title)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def comparison(results: Sequence[CeaResult], names: Sequence[str], title: str, path: Path) -> Path:
    """Figs. 6.2 / 6.4: real part of the unstable modes per design (pad sets or slots), squeal mode marked."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7, 4.5))
    markers = 'osD^v'
    for k, (name, r) in enumerate(zip(names, results, strict=True)):
        ax.scatter(
            [m.frequency_hz for m in r.unstable],
            [m.real_part_per_s for m in r.unstable],
            marker=markers[k % len(markers)],
            s=28,
            label=f'{name} ({len(r.unstable)} unstable)',
        )
        for m in r.unstable:
            if _is_squeal(m):
                ax.annotate(f'{name}: {m.frequency_hz:.0f} Hz', (m.frequency_hz, m.real_part_per_s), fontsize=7)
    ax.axhline(0.0, color='k', lw=0.6)
    ax.set(xlabel='frequency [Hz]', ylabel='real part [1/s]', title=title)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def thesis_figures(out: Path, model: BrakeModel | None = None) -> list[Path]:
    """The five thesis figures from the engine (on model, default the thesis brake), written as PNG files into out."""
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    base = solve_many([OperatingConditions(4.0, 45.0, 0.4)], model=model)[0]
    paths.append(complex_plane(base, out / 'fig5_8_complex_plane.png'))
    mus = [0.2, 0.3, 0.4, 0.5, 0.6]
    paths.append(
        unstable_vs(
            solve_many([OperatingConditions(4.0, 45.0, u) for u in mus], model=model),
            mus,
            'friction coefficient mu',
            'Unstable modes vs mu (4 bar, 45 rpm)',
            out / 'fig5_9_unstable_vs_mu.png',
        )
    )
    ps = [2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 5.5, 6.0]
    paths.append(
        unstable_vs(
            solve_many([OperatingConditions(p, 45.0, 0.4) for p in ps], model=model),
            ps,
            'brake-line pressure [bar]',
            'Unstable modes vs pressure (mu 0.4, 45 rpm)',
            out / 'fig6_1_unstable_vs_pressure.png',
        )
    )
    sets = ['A', 'B', 'C', 'D']
    paths.append(
        comparison(
            solve_many([OperatingConditions(4.0, 45.0, 0.4, pad_set=s) for s in sets], model=model),
            [f'set {s}' for s in sets],
            'Friction-material parameter sets (4 bar, 45 rpm, mu 0.4)',
            out / 'fig6_2_pad_sets.png',
        )
    )
    slots = ['none', 'center', 'double']
    paths.append(
        comparison(
            solve_many([OperatingConditions(4.0, 80.0, 0.6, slot=s) for s in slots], model=model),
            ['baseline', 'centre slot', 'double slot'],
            'Pad slots (4 bar, 80 rpm, mu 0.6)',
            out / 'fig6_4_slots.png',
        )
    )
    return paths
