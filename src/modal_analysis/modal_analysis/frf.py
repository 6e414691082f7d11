"""FRF estimation from hammer hits: trigger and pre-trigger, rejection per hit, windows, H1/H2 and coherence.

Cross and auto spectra come from pyFRF (the same scaling as scipy.signal.csd); this module decides which samples
form a hit, which hits are averaged and which windows apply.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from modal_analysis.errors import EmaError
from modal_analysis.records import Array, FrfSet, HammerRecording, Rejection


@dataclass(frozen=True)
class FrfSettings:
    """How hits are cut, judged and windowed."""

    trigger_level: float = 0.05  # share of the take's largest force that starts a hit
    trigger_n: float | None = None  # absolute force that starts a hit [N] (the live mode's rule); None: the share
    pretrigger_s: float = 0.005  # samples kept before the trigger [s]
    record_s: float | None = None  # hit length [s]; None: as long as every hit allows
    force_window_s: float = 0.002  # force kept after the trigger (rectangular force window) [s]
    exponential_end: float = 0.01  # exponential window value at the end of the record (1 = no window)
    double_hit_level: float = 0.1  # a second force peak above this share of the first is a double hit
    overload_samples: int = 3  # samples at the channel's extreme value that make a flat top (clipping)
    estimator: str = 'H1'  # 'H1' or 'H2'


@dataclass(frozen=True)
class Hit:
    """One cut hit: force (n,), responses (channels, n), the trigger sample and its name."""

    force: Array
    responses: Array
    trigger: int
    name: str


def triggers(force_abs: Array, level: float, hold: int, after: int = -(10**18)) -> list[int]:
    """Samples where a hit starts: the force reaches the level at least `hold` samples after the previous start.

    `after` is the start of a hit before these samples (the live mode carries it from one block to the next).
    """
    starts: list[int] = []
    last = after
    for i in np.flatnonzero(force_abs >= level):
        if i - last >= hold:
            starts.append(int(i))
            last = int(i)
    return starts


def cut_hits(rec: HammerRecording, s: FrfSettings) -> list[Hit]:
    """Find the triggers in every take and cut hits of one common length with the pre-trigger."""
    fs = rec.sample_rate_hz
    pre = round(s.pretrigger_s * fs)
    found: list[tuple[int, int, int]] = []  # (take, start, available samples)
    for k, take in enumerate(rec.takes):
        f = np.abs(take.force)
        peak = float(f.max()) if f.size else 0.0
        if peak <= 0.0:
            continue
        level = s.trigger_n if s.trigger_n is not None else s.trigger_level * peak
        starts = triggers(f, level, round((s.record_s or 0.2) * fs))
        for j, t in enumerate(starts):
            end = starts[j + 1] - pre if j + 1 < len(starts) else f.size
            found.append((k, t, end - max(t - pre, 0)))
    if not found:
        what = f'{s.trigger_n:g} N' if s.trigger_n is not None else f'{s.trigger_level:.0%} of the peak'
        msg = f'{rec.source}: no hit found (no force sample above {what})'
        raise EmaError(msg)
    n = round(s.record_s * fs) if s.record_s else min(a for _, _, a in found)
    hits = []
    for k, t, avail in found:
        take = rec.takes[k]
        start = max(t - pre, 0)
        name = f'{take.name} hit at t = {t / fs:.3f} s'
        if avail < n:
            continue
        hits.append(Hit(take.force[start : start + n], take.responses[:, start : start + n], t - start, name))
    return hits


def judge(hit: Hit, rec: HammerRecording, s: FrfSettings, fs: float) -> str | None:
    """Why the hit must be left out (overload or double hit), or None when it is usable."""
    channels = [('force', hit.force, rec.force_full_scale, 'N')]
    for i, p in enumerate(rec.points):
        fsc = rec.response_full_scale[i] if rec.response_full_scale else None
        channels.append((f'response {p}', hit.responses[i], fsc, 'm/s^2'))
    for label, x, full_scale, unit in channels:
        bad = int(np.count_nonzero(~np.isfinite(x)))
        if bad:
            return f'damaged: {label} has {bad} non-finite samples'
        a = np.abs(x)
        top = float(a.max())
        if full_scale is not None and top >= 0.999 * full_scale:
            return f'overload: {label} reaches the input range {full_scale:g} {unit}'
        if top > 0 and int(np.count_nonzero(a >= top * (1.0 - 1e-9))) >= s.overload_samples:
            return f'overload: {label} is clipped (flat top at {top:g} {unit} over {s.overload_samples}+ samples)'
    f = hit.force
    i_peak = int(np.argmax(np.abs(f)))
    peak = abs(float(f[i_peak]))
    below = np.flatnonzero(np.abs(f[i_peak:]) < 0.05 * peak)
    if below.size:
        after = i_peak + int(below[0])
        second = np.abs(f[after:])
        if second.size and float(second.max()) > s.double_hit_level * peak:
            j = after + int(np.argmax(second))
            return (
                f'double hit: second impact {float(second.max()) / peak:.0%} of the peak, '
                f'{(j - i_peak) / fs * 1e3:.1f} ms after the first'
            )
    return None


def windows(n: int, trigger: int, s: FrfSettings, fs: float) -> tuple[Array, Array, float]:
    """Force window, exponential window (both start at the trigger) and the exponential's decay rate [1/s]."""
    force_w = np.zeros(n)
    force_w[: min(n, trigger + max(round(s.force_window_s * fs), 1))] = 1.0
    expo = np.ones(n)
    decay = 0.0
    if s.exponential_end < 1.0:
        span = (n - 1 - trigger) / fs
        decay = -math.log(s.exponential_end) / span
        t = (np.arange(n) - trigger) / fs
        expo = np.where(t > 0, np.exp(-decay * np.clip(t, 0.0, None)), 1.0)
    return force_w, expo, decay


def estimate(rec: HammerRecording, s: FrfSettings | None = None) -> FrfSet:
    """Average the usable hits of a recording into FRFs (H1 or H2) with coherence; name each rejected hit."""
    s = s or FrfSettings()
    if s.estimator not in ('H1', 'H2'):
        msg = f'estimator = {s.estimator!r} is not H1 or H2'
        raise EmaError(msg)
    fs = rec.sample_rate_hz
    if abs(fs - round(fs)) > 1e-6 * fs:
        msg = f'{rec.source}: sample rate {fs} Hz is not a whole number of Hz (the spectra need one)'
        raise EmaError(msg)
    hits = cut_hits(rec, s)
    used, rejected = [], []
    for h in hits:
        why = judge(h, rec, s, fs)
        if why:
            rejected.append(Rejection(h.name, why))
        else:
            used.append(h)
    if not used:
        reasons = '; '.join(f'{r.hit}: {r.reason}' for r in rejected)
        msg = f'{rec.source}: every hit is rejected ({reasons})'
        raise EmaError(msg)
    return average(used, rec, s, tuple(rejected))


def average(used: list[Hit], rec: HammerRecording, s: FrfSettings, rejected: tuple[Rejection, ...] = ()) -> FrfSet:
    """H1 (or H2) and coherence of usable hits of one length, windowed (pyFRF's cross and auto spectra)."""
    import pyFRF

    fs = rec.sample_rate_hz
    n = used[0].force.size
    exc = np.empty((len(used), 1, n))
    resp = np.empty((len(used), len(rec.points), n))
    decay = 0.0
    for k, h in enumerate(used):
        fw, ew, decay = windows(n, h.trigger, s, fs)
        exc[k, 0] = h.force * fw * ew
        resp[k] = h.responses * ew
    # resp_type 'd' keeps pyFRF from converting: the FRF stays response/force as measured (accelerance)
    frf = pyFRF.FRF(round(fs), exc=exc, resp=resp, exc_type='f', resp_type='d', window='none')
    H = frf.get_H1() if s.estimator == 'H1' else frf.get_H2()
    coh = np.real(frf.get_coherence())
    return FrfSet(
        frequency_hz=frf.get_f_axis(),
        frf=H[:, 0, :],
        points=rec.points,
        driving_point=rec.driving_point,
        coherence=np.clip(coh, 0.0, 1.0),
        estimator=s.estimator,
        hits_used=tuple(h.name for h in used),
        rejected=rejected,
        window_decay_per_s=decay,
        source=rec.source,
    )
