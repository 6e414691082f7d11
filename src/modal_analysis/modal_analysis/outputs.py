"""The files of `ema analyze`: modes.csv, frf.npz, plots and report.md; and reading modes.csv back."""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from modal_analysis.analysis import Analysis
from modal_analysis.errors import EmaError
from modal_analysis.mac import mac_matrix
from modal_analysis.records import ComplexArray


@dataclass(frozen=True)
class ModeRow:
    """One row of modes.csv."""

    frequency_hz: float
    damping_ratio: float
    complexity: float
    shape: ComplexArray  # (points,), empty when the file has no shape columns


@dataclass(frozen=True)
class ModeTable:
    """modes.csv as read back: the modes and the points their shapes are given at."""

    modes: tuple[ModeRow, ...]
    points: tuple[str, ...]
    source: str

    @property
    def frequencies_hz(self) -> np.ndarray:
        """Natural frequencies [Hz]."""
        return np.array([m.frequency_hz for m in self.modes])

    @property
    def shapes(self) -> ComplexArray:
        """(points, modes) shapes."""
        return np.array([m.shape for m in self.modes]).T


def write_modes_csv(a: Analysis, path: Path) -> None:
    """frequency_hz, damping_ratio, complexity, stable_orders, then shape_<point>_re/_im per point."""
    with path.open('w', newline='') as fh:
        w = csv.writer(fh)
        cols = ['frequency_hz', 'damping_ratio', 'complexity', 'stable_orders']
        for p in a.modal.points:
            cols += [f'shape_{p}_re', f'shape_{p}_im']
        w.writerow(cols)
        for m in a.modal.modes:
            row = [f'{m.frequency_hz:.4f}', f'{m.damping_ratio:.6g}', f'{m.complexity:.4g}', str(m.stable_orders)]
            for v in m.shape:
                row += [f'{v.real:.6g}', f'{v.imag:.6g}']
            w.writerow(row)


def read_modes_csv(path: Path) -> ModeTable:
    """A modes.csv (from `ema analyze`, or the same columns from another tool) as a ModeTable."""
    try:
        with path.open(newline='') as fh:
            rows = list(csv.reader(fh))
    except OSError as exc:
        msg = f'{path}: cannot read ({exc})'
        raise EmaError(msg) from exc
    if not rows or rows[0][:2] != ['frequency_hz', 'damping_ratio']:
        msg = f'{path}: header must start with frequency_hz,damping_ratio'
        raise EmaError(msg)
    head = rows[0]
    re_cols = [i for i, c in enumerate(head) if c.startswith('shape_') and c.endswith('_re')]
    points = tuple(head[i][len('shape_') : -len('_re')] for i in re_cols)
    modes = []
    for n, r in enumerate(rows[1:], start=2):
        try:
            f, z = float(r[0]), float(r[1])
            c = float(r[2]) if len(head) > 2 and head[2] == 'complexity' else 0.0
            shape = np.array([complex(float(r[i]), float(r[i + 1])) for i in re_cols])
        except (ValueError, IndexError):
            msg = f'{path}: line {n} is not numbers in every column'
            raise EmaError(msg) from None
        if not f > 0:
            msg = f'{path}: line {n} frequency_hz = {r[0]} is not positive'
            raise EmaError(msg)
        modes.append(ModeRow(f, z, c, shape))
    return ModeTable(tuple(sorted(modes, key=lambda m: m.frequency_hz)), points, str(path))


def write_npz(a: Analysis, path: Path) -> None:
    """frequency_hz, frf (points, f) complex accelerance [m/s^2/N], coherence, points, driving point."""
    f = a.frfs
    np.savez_compressed(
        path,
        frequency_hz=f.frequency_hz,
        frf=f.frf,
        coherence=f.coherence if f.coherence is not None else np.full(f.frf.shape, np.nan),
        points=np.array(f.points),
        driving_point=np.array(f.driving_point),
    )


def plot_frfs(a: Analysis, path: Path) -> None:
    """FRF magnitudes (log) with the identified frequencies, and the coherence below."""
    import matplotlib

    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    f = a.frfs
    lo, hi = a.modal.settings.lower_hz, a.modal.settings.upper_hz
    sel = (f.frequency_hz >= lo) & (f.frequency_hz <= hi)
    fig, (ax, ac) = plt.subplots(2, 1, figsize=(9, 6), sharex=True, gridspec_kw={'height_ratios': [3, 1]})
    for i, p in enumerate(f.points):
        ax.semilogy(f.frequency_hz[sel], np.abs(f.frf[i, sel]), lw=0.7, label=p if i < 8 else None)
    for m in a.modal.modes:
        ax.axvline(m.frequency_hz, color='k', lw=0.4, ls=':')
    ax.set_ylabel('|accelerance| [m/s²/N]')
    ax.set_title(f'FRFs ({f.estimator}, {len(f.hits_used)} hits, driving point {f.driving_point})')
    ax.legend(fontsize=6, ncol=4)
    if f.coherence is not None:
        for i in range(len(f.points)):
            ac.plot(f.frequency_hz[sel], f.coherence[i, sel], lw=0.5)
    ac.set_ylim(0, 1.05)
    ac.set_ylabel('coherence [-]')
    ac.set_xlabel('frequency [Hz]')
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_stabilisation(a: Analysis, path: Path) -> None:
    """Stabilisation diagram: poles per model order, stable ones filled, selected modes marked, sum FRF behind."""
    import matplotlib

    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    d = a.modal.diagram
    fig, ax = plt.subplots(figsize=(9, 5))
    st = [p for p in d if p.stable]
    un = [p for p in d if not p.stable]
    ax.plot([p.frequency_hz for p in un], [p.order for p in un], 'o', ms=2, mfc='none', color='0.6', label='pole')
    ax.plot([p.frequency_hz for p in st], [p.order for p in st], 'o', ms=3, color='tab:blue', label='stable')
    for m in a.modal.modes:
        ax.axvline(m.frequency_hz, color='tab:red', lw=0.6)
    ax.set_xlabel('frequency [Hz]')
    ax.set_ylabel('model order [-]')
    f = a.frfs
    lo, hi = a.modal.settings.lower_hz, a.modal.settings.upper_hz
    sel = (f.frequency_hz >= lo) & (f.frequency_hz <= hi)
    tw = ax.twinx()
    tw.semilogy(f.frequency_hz[sel], np.sum(np.abs(f.frf[:, sel]), axis=0), color='k', lw=0.5)
    tw.set_ylabel('sum of |FRF| [m/s²/N]')
    ax.set_xlim(lo, hi)
    ax.legend(loc='upper left', fontsize=7)
    ax.set_title('Stabilisation diagram (LSCF), selected modes in red')
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_mac(mac: np.ndarray, path: Path, rows: list[str], cols: list[str], title: str) -> None:
    """A MAC matrix as a grey-scale image with its values."""
    import matplotlib

    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(1.2 + 0.45 * len(cols), 1.0 + 0.45 * len(rows)))
    ax.imshow(mac, cmap='Greys', vmin=0, vmax=1)
    for i in range(mac.shape[0]):
        for j in range(mac.shape[1]):
            ax.text(j, i, f'{mac[i, j]:.2f}', ha='center', va='center', fontsize=6, color='r')
    ax.set_xticks(range(len(cols)), cols, rotation=90, fontsize=6)
    ax.set_yticks(range(len(rows)), rows, fontsize=6)
    ax.set_title(title, fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write_all(a: Analysis, out: Path) -> list[Path]:
    """Every output of `ema analyze` into out/; returns the files written."""
    out.mkdir(parents=True, exist_ok=True)
    files = [out / 'modes.csv', out / 'frf.npz', out / 'frf.png', out / 'stabilisation.png', out / 'mac.png']
    write_modes_csv(a, files[0])
    write_npz(a, files[1])
    plot_frfs(a, files[2])
    plot_stabilisation(a, files[3])
    labels = [f'{m.frequency_hz:.0f} Hz' for m in a.modal.modes]
    shapes = np.array([m.shape for m in a.modal.modes]).T
    plot_mac(mac_matrix(shapes, shapes), files[4], labels, labels, 'AutoMAC of the identified modes')
    files.append(out / 'report.md')
    files[-1].write_text(report(a))
    return files


def report(a: Analysis) -> str:
    """report.md: inputs, hits used and rejected (with reasons), the mode table."""
    f, m = a.frfs, a.modal
    lines = [
        '# Experimental modal analysis',
        '',
        f'Input: {f.source}. Driving point {f.driving_point}, {len(f.points)} response points, '
        f'estimator {f.estimator}, band {m.settings.lower_hz:g}-{m.settings.upper_hz:g} Hz, '
        f'LSCF up to order {m.settings.max_order}.',
        '',
        f'Hits averaged: {len(f.hits_used)}; rejected: {len(f.rejected)}.',
    ]
    for r in f.rejected:
        lines.append(f'- {r.hit}: {r.reason}')
    if f.window_decay_per_s:
        lines += ['', f'Exponential window decay {f.window_decay_per_s:.3f} 1/s, removed from the damping ratios.']
    lines += [
        '',
        '| mode | frequency [Hz] | damping ratio [%] | complexity [-] | stable orders |',
        '|---:|---:|---:|---:|---:|',
    ]
    for i, md in enumerate(m.modes, start=1):
        lines.append(
            f'| {i} | {md.frequency_hz:.1f} | {100 * md.damping_ratio:.3f} | {md.complexity:.3f} | {md.stable_orders} |'
        )
    lines += ['', 'Plots: frf.png (FRFs and coherence), stabilisation.png, mac.png (AutoMAC).', '']
    return '\n'.join(lines)
