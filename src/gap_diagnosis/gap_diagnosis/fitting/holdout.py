"""Grouped hold-out splits: whole operating cells left out, and splits that extrapolate.

Runs are grouped by operating cell (pressure to 0.25 bar, speed to 5 rpm, temperature to 10 degC), so
that the repeats of one step never sit on both sides of a split. `kfold` splits give every run one
out-of-fold prediction; `extrapolation` splits train on the low end of one operating variable and test
on its high end, which is where a wrongly shaped effect fails.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from gap_diagnosis.errors import GapError
from gap_diagnosis.inputs import Campaign

CELL_PRESSURE_BAR = 0.25
CELL_SPEED_RPM = 5.0
CELL_TEMPERATURE_C = 10.0


@dataclass(frozen=True)
class Split:
    """One train/test partition of the runs (indices into the campaign)."""

    name: str
    kind: str  # 'kfold' or 'extrapolation'
    train: np.ndarray
    test: np.ndarray


CELL_WIDTHS = {'pressure_bar': CELL_PRESSURE_BAR, 'speed_rpm': CELL_SPEED_RPM, 'disc_temperature_c': CELL_TEMPERATURE_C}
UNITS = {'pressure_bar': 'bar', 'speed_rpm': 'rpm', 'disc_temperature_c': 'degC'}


def cell_levels(campaign: Campaign, variable: str) -> np.ndarray:
    """Each run's cell level along one operating variable (its value in cell widths, rounded)."""
    return np.round(campaign.column(variable) / CELL_WIDTHS[variable])


def cell_groups(campaign: Campaign) -> np.ndarray:
    """Group label of each run: its operating cell."""
    cells = np.stack([cell_levels(campaign, v) for v in CELL_WIDTHS], axis=1)
    _, labels = np.unique(cells, axis=0, return_inverse=True)
    return labels.ravel()


def grouped_kfold(groups: np.ndarray, k: int, rng: np.random.Generator) -> list[Split]:
    """Split whole groups into k folds, as equal in run count as a greedy fill makes them."""
    uniq = np.unique(groups)
    if uniq.size < 2:
        msg = f'grouped hold-out needs at least 2 operating cells, the campaign has {uniq.size}'
        raise GapError(msg)
    k = int(min(k, uniq.size))
    order = rng.permutation(uniq)
    sizes = {g: int(np.sum(groups == g)) for g in uniq}
    folds: list[list[int]] = [[] for _ in range(k)]
    load = np.zeros(k)
    for g in sorted(order, key=lambda g: -sizes[g]):
        j = int(np.argmin(load))
        folds[j].append(int(g))
        load[j] += sizes[g]
    out = []
    for j, fold in enumerate(folds):
        test = np.flatnonzero(np.isin(groups, fold))
        train = np.flatnonzero(~np.isin(groups, fold))
        out.append(Split(f'fold {j + 1}/{k}', 'kfold', train, test))
    return out


def extrapolation_split(campaign: Campaign, variable: str, test_fraction: float = 0.3) -> Split | None:
    """Train on the low levels of `variable`, test on the high ones, cut between two cell levels.

    The cut falls at the boundary of the variable's cell levels whose test share of runs is nearest to
    `test_fraction`, so that no level sits on both sides: with two speeds the split trains on the slow
    runs and tests on the fast ones, rather than cutting the fast level's scatter in two. None when the
    variable has a single level or a side would hold fewer than 3 runs.
    """
    values = campaign.column(variable)
    levels = cell_levels(campaign, variable)
    uniq = np.unique(levels)
    best: tuple[float, np.ndarray, np.ndarray] | None = None
    for lo, hi in itertools.pairwise(uniq):
        test = np.flatnonzero(levels >= hi)
        train = np.flatnonzero(levels <= lo)
        if test.size < 3 or train.size < 3:
            continue
        miss = abs(test.size / values.size - test_fraction)
        if best is None or miss < best[0]:
            best = (miss, train, test)
    if best is None:
        return None
    _, train, test = best
    cut = 0.5 * (float(values[train].max()) + float(values[test].min()))
    return Split(f'extrapolate {variable} > {cut:.3g} {UNITS[variable]}', 'extrapolation', train, test)


def make_splits(campaign: Campaign, k: int = 5, seed: int = 0) -> list[Split]:
    """The diagnosis's splits: grouped k-fold plus extrapolation in temperature, pressure and speed."""
    rng = np.random.default_rng(seed)
    splits = grouped_kfold(cell_groups(campaign), k, rng)
    for variable in ('disc_temperature_c', 'pressure_bar', 'speed_rpm'):
        s = extrapolation_split(campaign, variable)
        if s is not None:
            splits.append(s)
    return splits


def bootstrap_weights(groups: np.ndarray, n: int, rng: np.random.Generator) -> np.ndarray:
    """Run weights (n, n_runs) of n group-bootstrap resamples: whole cells drawn with replacement."""
    uniq, inv = np.unique(groups, return_inverse=True)
    draws = rng.integers(0, uniq.size, size=(n, uniq.size))
    counts = np.zeros((n, uniq.size))
    np.add.at(counts, (np.repeat(np.arange(n), uniq.size), draws.ravel()), 1.0)
    return counts[:, inv.ravel()]
