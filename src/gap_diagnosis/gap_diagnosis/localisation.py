"""Where the gap lies: the gap over pressure, speed, temperature and frequency band, per mode, and its trends.

Counts are mapped over each operating variable and 1 kHz frequency bands; each predicted mode gets its
false-alarm rate and each unpredicted tone its misses; the signed frequency error is regressed on
pressure, speed and temperature together.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field

import numpy as np

from bench_config.text import plural
from gap_diagnosis.comparison.metrics import FN, FP, STATS, TP, Pair, Unmatched, metrics_of_sums
from gap_diagnosis.inputs import MeasuredCampaign
from gap_diagnosis.jsonsafe import json_safe

VARIABLES = {'pressure_bar': 'bar', 'speed_rpm': 'rpm', 'disc_temperature_c': 'degC'}
BAND_HZ = 1000.0
_LEVEL_STEP = {'pressure_bar': 0.25, 'speed_rpm': 5.0, 'disc_temperature_c': 5.0}
_MAX_LEVELS = 10


@dataclass(frozen=True)
class Bin:
    """The gap over one range of an operating variable (or of frequency)."""

    variable: str
    low: float
    high: float
    n_runs: int
    true_hits: int
    false_alarms: int
    misses: int
    f1: float
    mean_error_hz: float
    score: float


@dataclass(frozen=True)
class Trend:
    """Slope of the signed frequency error (measured - predicted) of one mode with one operating variable."""

    mode: str  # 'disc 5ND near 3514 Hz', or 'all modes'
    variable: str
    unit: str
    slope_hz_per_unit: float
    stderr_hz_per_unit: float
    n_pairs: int
    significant: bool


@dataclass(frozen=True)
class ModeGap:
    """How one predicted mode (label near a frequency) or one unpredicted tone fares over the campaign."""

    kind: str  # 'predicted' (a model mode) or 'unpredicted' (tones nothing predicts)
    label: str
    frequency_hz: float
    n_predicted: int  # unstable predictions (a run may hold several modes of one label near it)
    n_hits: int
    n_false_alarms: int
    n_misses: int
    mean_error_hz: float
    pressure_range_bar: tuple[float, float]
    n_runs: int  # runs in which it is predicted unstable (predicted) or heard (unpredicted)


@dataclass
class Localisation:
    """The gap mapped over the operating space, per mode, and its trends; `findings` says it in words."""

    bins: dict[str, list[Bin]]
    bands: list[Bin]
    trends: list[Trend]
    modes: list[ModeGap]
    findings: list[str] = field(default_factory=list)

    def to_dict(self) -> dict[str, object]:
        """Plain dict for gap.json (NaN becomes None)."""
        return json_safe(
            {
                'bins': {k: [asdict(b) for b in v] for k, v in self.bins.items()},
                'frequency_bands': [asdict(b) for b in self.bands],
                'trends': [asdict(t) for t in self.trends],
                'modes': [asdict(m) for m in self.modes],
                'findings': self.findings,
            }
        )


def _edges(values: np.ndarray, variable: str) -> np.ndarray:
    step = _LEVEL_STEP[variable]
    levels = np.unique(np.round(values / step) * step)
    if levels.size <= _MAX_LEVELS:
        mids = (levels[:-1] + levels[1:]) / 2
        return np.concatenate([[levels[0] - step / 2], mids, [levels[-1] + step / 2]])
    q = np.unique(np.quantile(values, np.linspace(0, 1, 6)))
    q[-1] += 1e-9
    return q


def _bin(variable: str, low: float, high: float, stats: np.ndarray, pairs_err: np.ndarray) -> Bin:
    m = metrics_of_sums(stats.sum(axis=0), stats.shape[0])
    return Bin(
        variable,
        float(low),
        float(high),
        int(stats.shape[0]),
        m.true_hits,
        m.false_alarms,
        m.misses,
        m.f1,
        float(pairs_err.mean()) if pairs_err.size else math.nan,
        m.score,
    )


def trends(campaign: MeasuredCampaign, pairs: Sequence[Pair], tolerance_rel: float) -> list[Trend]:
    """Error trends per matched mode (label, clustered frequency) with at least 6 pairs, and over all modes.

    When a single mode holds every pair, its trend is the only one, under its own name.
    """
    groups = []
    for label in sorted({p.label for p in pairs}):
        items = [p for p in pairs if p.label == label]
        cl = _cluster(np.array([p.predicted_hz for p in items]), tolerance_rel)
        for c in np.unique(cl):
            grp = [p for p, k in zip(items, cl, strict=True) if k == c]
            groups.append((f'{label} near {np.median([p.predicted_hz for p in grp]):.0f} Hz', grp))
    if len(groups) == 1:
        return _trend(campaign, pairs, groups[0][0])  # one matched mode: all modes are that mode
    out = _trend(campaign, pairs, 'all modes')
    for name, grp in groups:
        if len(grp) >= 6:
            out.extend(_trend(campaign, grp, name))
    return out


def _trend(campaign: MeasuredCampaign, pairs: Sequence[Pair], mode: str) -> list[Trend]:
    """Multiple linear regression of the signed error on pressure, speed and temperature (OLS slopes, s.e.)."""
    out: list[Trend] = []
    if len(pairs) < 6:
        return out
    err = np.array([p.measured_hz - p.predicted_hz for p in pairs])
    cols, names = [np.ones(err.size)], []
    for var in VARIABLES:
        x = np.array([getattr(campaign.runs[p.run], var) for p in pairs], dtype=float)
        if np.ptp(x) > 1e-9:
            cols.append(x - x.mean())
            names.append(var)
    X = np.stack(cols, axis=1)
    dof = err.size - X.shape[1]
    if dof < 3:
        return out
    coef, *_ = np.linalg.lstsq(X, err, rcond=None)
    resid = err - X @ coef
    s2 = float(resid @ resid) / dof
    cov = s2 * np.linalg.pinv(X.T @ X)
    for k, var in enumerate(names, start=1):
        se = float(math.sqrt(max(cov[k, k], 0.0)))
        slope = float(coef[k])
        significant = bool(abs(slope) > 3.0 * se) if se > 0 else abs(slope) > 0
        out.append(Trend(mode, var, VARIABLES[var], slope, se, int(err.size), significant))
    return out


def _cluster(freqs: np.ndarray, tolerance_rel: float) -> np.ndarray:
    order = np.argsort(freqs)
    labels = np.empty(freqs.size, dtype=int)
    c, prev = -1, -math.inf
    for i in order:
        if freqs[i] - prev > tolerance_rel * freqs[i]:
            c += 1
        labels[i] = c
        prev = freqs[i]
    return labels


def modes(
    campaign: MeasuredCampaign, pairs: Sequence[Pair], unmatched: Sequence[Unmatched], tolerance_rel: float
) -> list[ModeGap]:
    """Per predicted mode (label, clustered frequency) its hits and false alarms; per unpredicted tone its misses."""
    pressure = campaign.column('pressure_bar')
    out: list[ModeGap] = []
    predicted = [(p.label, p.predicted_hz, p.run, p.measured_hz - p.predicted_hz) for p in pairs]
    predicted += [(u.label, u.frequency_hz, u.run, math.nan) for u in unmatched if u.kind == 'false_alarm']
    for label in sorted({x[0] for x in predicted}):
        items = [x for x in predicted if x[0] == label]
        cl = _cluster(np.array([x[1] for x in items]), tolerance_rel)
        for c in np.unique(cl):
            grp = [x for x, k in zip(items, cl, strict=True) if k == c]
            errs = np.array([x[3] for x in grp if math.isfinite(x[3])])
            runs = np.array([x[2] for x in grp])
            out.append(
                ModeGap(
                    'predicted',
                    label,
                    float(np.median([x[1] for x in grp])),
                    len(grp),
                    int(errs.size),
                    len(grp) - int(errs.size),
                    0,
                    float(errs.mean()) if errs.size else math.nan,
                    (float(pressure[runs].min()), float(pressure[runs].max())),
                    len(set(runs.tolist())),
                )
            )
    missed = [u for u in unmatched if u.kind == 'miss']
    if missed:
        cl = _cluster(np.array([u.frequency_hz for u in missed]), tolerance_rel)
        for c in np.unique(cl):
            grp = [u for u, k in zip(missed, cl, strict=True) if k == c]
            runs = np.array([u.run for u in grp])
            out.append(
                ModeGap(
                    'unpredicted',
                    '',
                    float(np.median([u.frequency_hz for u in grp])),
                    0,
                    0,
                    0,
                    len(grp),
                    math.nan,
                    (float(pressure[runs].min()), float(pressure[runs].max())),
                    len(set(runs.tolist())),
                )
            )
    out.sort(key=lambda m: -(m.n_false_alarms + m.n_misses))
    return out


def localise(
    campaign: MeasuredCampaign,
    stats: np.ndarray,
    pairs: Sequence[Pair],
    unmatched: Sequence[Unmatched],
    tolerance_rel: float,
) -> Localisation:
    """Map the gap of one model (its per-run `stats`, pairs and unmatched) over the campaign."""
    bins: dict[str, list[Bin]] = {}
    pair_run = np.array([p.run for p in pairs], dtype=int)
    pair_err = np.array([p.measured_hz - p.predicted_hz for p in pairs])
    for var in VARIABLES:
        x = campaign.column(var)
        edges = _edges(x, var)
        rows = []
        for lo, hi in itertools.pairwise(edges):
            inside = np.flatnonzero((x >= lo) & (x < hi))
            if inside.size == 0:
                continue
            in_pairs = np.isin(pair_run, inside)
            rows.append(_bin(var, lo, hi, stats[inside], pair_err[in_pairs]))
        bins[var] = rows
    bands = _bands(pairs, unmatched)
    tr = trends(campaign, pairs, tolerance_rel)
    md = modes(campaign, pairs, unmatched, tolerance_rel)
    loc = Localisation(bins, bands, tr, md)
    loc.findings = findings(loc, stats, pair_err)
    return loc


def _bands(pairs: Sequence[Pair], unmatched: Sequence[Unmatched]) -> list[Bin]:
    freqs = [p.predicted_hz for p in pairs] + [u.frequency_hz for u in unmatched]
    if not freqs:
        return []
    top = math.ceil(max(freqs) / BAND_HZ) * BAND_HZ
    out = []
    for lo in np.arange(0.0, top, BAND_HZ):
        hi = lo + BAND_HZ
        hits = [p for p in pairs if lo <= p.predicted_hz < hi]
        fa = sum(1 for u in unmatched if u.kind == 'false_alarm' and lo <= u.frequency_hz < hi)
        mi = sum(1 for u in unmatched if u.kind == 'miss' and lo <= u.frequency_hz < hi)
        if not hits and not fa and not mi:
            continue
        s = np.zeros(len(STATS))
        s[TP], s[FP], s[FN] = len(hits), fa, mi
        err = np.array([p.measured_hz - p.predicted_hz for p in hits])
        m = metrics_of_sums(s, 0)
        out.append(
            Bin(
                'frequency_hz',
                float(lo),
                float(hi),
                0,
                len(hits),
                fa,
                mi,
                m.f1,
                float(err.mean()) if err.size else math.nan,
                m.score,
            )
        )
    return out


def findings(loc: Localisation, stats: np.ndarray, pair_err: np.ndarray) -> list[str]:
    """The localisation in sentences an NVH engineer reads first."""
    out = []
    overall = metrics_of_sums(stats.sum(axis=0), stats.shape[0])
    if pair_err.size:
        out.append(
            f'matched tones lie {np.mean(pair_err):+.0f} Hz from the predicted modes on average '
            f'(|error| {np.mean(np.abs(pair_err)):.0f} Hz over {pair_err.size} pairs)'
        )
    for m in loc.modes:
        if m.kind == 'predicted' and m.n_predicted >= 3 and m.n_false_alarms / m.n_predicted >= 0.5:
            several = f' ({m.n_predicted} modes)' if m.n_predicted > m.n_runs else ''
            out.append(
                f'{m.label or "mode"} near {m.frequency_hz:.0f} Hz: predicted unstable in {m.n_runs} '
                f'runs{several}, heard {m.n_hits} times (false alarm {m.n_false_alarms / m.n_predicted:.0%})'
            )
        elif m.kind == 'unpredicted' and m.n_misses >= 2:
            lo, hi = m.pressure_range_bar
            out.append(
                f'tones near {m.frequency_hz:.0f} Hz heard in {m.n_runs} runs ({lo:.1f}-{hi:.1f} bar) '
                'with no unstable mode predicted (misses)'
            )
    for t in loc.trends:
        if t.significant:
            out.append(
                f'{t.mode}: frequency error changes {t.slope_hz_per_unit:+.1f} '
                f'+- {t.stderr_hz_per_unit:.1f} Hz per {t.unit} of {t.variable}'
            )
    for var, rows in loc.bins.items():
        if len(rows) < 2:
            continue
        enough = [b for b in rows if b.n_runs >= max(5, 0.05 * stats.shape[0])]
        if not enough:
            continue
        worst = max(enough, key=lambda b: b.score)
        if worst.score > overall.score + 0.15:
            out.append(
                f'the gap concentrates at {var} {worst.low:.3g}-{worst.high:.3g} {VARIABLES[var]} '
                f'(score {worst.score:.2f} vs {overall.score:.2f} overall; '
                f'{plural(worst.false_alarms, "false alarm")}, {plural(worst.misses, "miss", "misses")} in '
                f'{plural(worst.n_runs, "run")})'
            )
    return out
