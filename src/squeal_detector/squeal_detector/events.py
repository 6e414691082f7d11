"""Squeal events: tones tracked over frames, with onset/offset hysteresis, minimum duration and drift.

A tone at or above the onset level (SAE J2521: 70 dB(A), 1.25-16 kHz) starts a candidate track; the track
follows the tone from frame to frame within a frequency tolerance (so a drifting tone stays one event) while
it stays above onset minus hysteresis, and survives absences up to max_gap_s. Gaps are measured between the
centres of the frames that saw the tone, less one window: a data gap (dropped chunks) of up to max_gap_s is
bridged exactly, and a tone may vanish from continuous data for about max_gap_s plus one window. It becomes
an event (ONSET) once it has lasted min_duration_s, is updated (ONGOING) every frame it is seen, and ENDED
when it is gone.

The window smears an abrupt onset over one window length; the start is therefore the first frame whose level
is within StftPlan.edge_db of the tone's level in its first window (the level of a frame centred half a hop
before an abrupt onset: 7.7 dB for Hamming at 70 % overlap), and the end the last frame within edge_db of the
level over the tone's last window. Both land on the frame nearest the true onset and offset.
"""

from __future__ import annotations

import enum
import math
from collections import deque
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from squeal_detector.levels import LevelReference
from squeal_detector.operating_point import UNKNOWN, OperatingPoint
from squeal_detector.peaks import PeakTable
from squeal_detector.settings import DetectorSettings
from squeal_detector.stft import QUALITY_CLIPPED, QUALITY_NAN, StftPlan

_EPS_S = 1e-9


class EventState(enum.IntEnum):
    """Life stage of an event update, as SquealEvent.STATE_*."""

    ONSET = 0
    ONGOING = 1
    ENDED = 2


@dataclass(frozen=True)
class SquealEvent:
    """One tone over its life: the numbers a brake NVH engineer reports."""

    event_id: int
    channel: str
    start_s: float
    end_s: float
    frequency_hz: float
    """Frequency at the peak level [Hz]."""
    frequency_min_hz: float
    frequency_max_hz: float
    peak_spl_dba: float
    """Peak A-weighted tone level [dB(A)]; NaN for vibration."""
    peak_spl_db: float
    """Peak tone level [dB re 20 uPa or the vibration reference]."""
    prominence_db: float
    """Tone over its local background at the peak [dB]."""
    harmonic_order: int
    """1 for a squeal (fundamental), n for the n-th harmonic of fundamental_hz."""
    fundamental_hz: float
    confirmed: bool
    """Microphone and accelerometer agree on this tone."""
    operating_point: OperatingPoint
    """Operating point at the peak."""
    peak_time_s: float
    clipped: bool
    """Some of its frames were clipped: levels are then lower bounds."""

    @property
    def duration_s(self) -> float:
        """end_s - start_s [s]."""
        return self.end_s - self.start_s

    @property
    def is_squeal(self) -> bool:
        """A squeal in its own right, not a harmonic of another tone."""
        return self.harmonic_order == 1


@dataclass(frozen=True)
class EventUpdate:
    """An event at one moment of its life."""

    state: EventState
    event: SquealEvent
    time_s: float
    """Time of the frame that produced this update [s]."""


Row = tuple[float, float, float, float, float, int, float]
"""One peak of a frame: (frequency, gate level, level dB, level dB(A), prominence, harmonic order, fundamental)."""


@dataclass
class Track:
    """A tone followed over frames (mutable; internal to the tracker and the cross-channel confirmation)."""

    channel: str
    first_time: float
    times: list[float] = field(default_factory=list)
    freqs: list[float] = field(default_factory=list)
    gates: list[float] = field(default_factory=list)
    dbs: list[float] = field(default_factory=list)
    dbas: list[float] = field(default_factory=list)
    proms: list[float] = field(default_factory=list)
    orders: list[int] = field(default_factory=list)
    fundamentals: list[float] = field(default_factory=list)
    event_id: int = -1
    clipped: bool = False
    confirmed: bool = False
    peak_index: int = 0
    order_counts: dict[int, int] = field(default_factory=dict)
    start_time: float | None = None
    """Refined start, fixed once the first window of the tone is complete."""
    last_emit: float = -math.inf
    """Time of the last ONSET/ONGOING update sent."""

    @property
    def is_event(self) -> bool:
        """Whether the track has become an event (ONSET sent)."""
        return self.event_id >= 0

    @property
    def last_time(self) -> float:
        """Time of the latest frame the tone was seen in [s]."""
        return self.times[-1]

    def add(
        self,
        time_s: float,
        freq: float,
        gate: float,
        db: float,
        dba: float,
        prom: float,
        order: int,
        fundamental: float,
        clipped: bool,
    ) -> None:
        """Append one frame's peak."""
        self.times.append(time_s)
        self.freqs.append(freq)
        self.gates.append(gate)
        self.dbs.append(db)
        self.dbas.append(dba)
        self.proms.append(prom)
        self.orders.append(order)
        self.fundamentals.append(fundamental)
        self.order_counts[order] = self.order_counts.get(order, 0) + 1
        self.clipped |= clipped
        if len(self.gates) == 1 or gate > self.gates[self.peak_index]:
            self.peak_index = len(self.gates) - 1

    def prepend(self, frames: list[tuple[float, Row]], clipped: list[bool]) -> None:
        """Put earlier frames (time, peak row) of the same tone before the first one."""
        if not frames:
            return
        rows = [r for _, r in frames]
        self.times[:0] = [t for t, _ in frames]
        self.freqs[:0] = [r[0] for r in rows]
        self.gates[:0] = [r[1] for r in rows]
        self.dbs[:0] = [r[2] for r in rows]
        self.dbas[:0] = [r[3] for r in rows]
        self.proms[:0] = [r[4] for r in rows]
        self.orders[:0] = [r[5] for r in rows]
        self.fundamentals[:0] = [r[6] for r in rows]
        for r in rows:
            self.order_counts[r[5]] = self.order_counts.get(r[5], 0) + 1
        self.clipped |= any(clipped)
        self.peak_index = max(range(len(self.gates)), key=self.gates.__getitem__)


class EventTracker:
    """Tracks the tones of one channel into squeal events, frame block by frame block."""

    def __init__(
        self,
        channel: str,
        settings: DetectorSettings,
        plan: StftPlan,
        reference: LevelReference,
        event_ids: Iterator[int],
        op_at: Callable[[float], OperatingPoint] | None = None,
        ongoing_period_s: float = 0.0,
    ) -> None:
        self.channel = channel
        self.settings = settings
        self.reference = reference
        self.window_s = plan.window_s
        self.hop_s = plan.hop_s
        self.delta_f = plan.delta_f
        self.edge_db = plan.edge_db
        nyquist = plan.sample_rate_hz / 2.0
        self.f_lo = settings.squeal_f_min_hz
        self.f_hi = min(settings.squeal_f_max_hz, nyquist)
        self.on_level = settings.onset_level_dba if reference.a_weighted else settings.vibration_onset_level_db
        self.off_level = self.on_level - settings.hysteresis_db
        self._ids = event_ids
        self._op_at = op_at if op_at is not None else (lambda _t: UNKNOWN)
        self.ongoing_period_s = ongoing_period_s
        """ONGOING updates of an event at most this often (data time) [s]; inf = none."""
        self.tracks: list[Track] = []
        """The live tracks (candidates and events)."""
        self._recent: deque[tuple[float, bool, list[Row]]] = deque(
            maxlen=math.ceil((self.window_s + self.hop_s) / self.hop_s) + 1
        )
        self.ended: dict[int, Track] = {}
        """Tracks of ENDED updates not yet collected (event_id -> track), for the cross-channel confirmation."""

    def tolerance_hz(self, freq: float) -> float:
        """How far a tone may move between frames and stay the same tone [Hz]."""
        return max(self.settings.frequency_tolerance * freq, self.settings.frequency_tolerance_bins * self.delta_f)

    def process(
        self,
        times_s: NDArray[np.float64],
        quality: NDArray[np.uint8],
        peaks: PeakTable,
    ) -> list[EventUpdate]:
        """Feed a block of frames (their centre times, quality and peaks); return the event updates."""
        updates: list[EventUpdate] = []
        n = len(times_s)
        if n == 0:
            return updates
        gate = peaks.gate_level()
        useful = (
            (peaks.frequency_hz >= self.f_lo)
            & (peaks.frequency_hz <= self.f_hi)
            & (gate >= self.off_level)
            & (quality[peaks.frame] != QUALITY_NAN)
        )
        idx = np.nonzero(useful)[0]
        idx = idx[np.lexsort((-gate[idx], peaks.frame[idx]))]  # by frame, loudest first
        # Python lists: the per-frame loop below reads scalars, which numpy makes slow.
        frames = peaks.frame[idx].tolist()
        rows: list[Row] = list(
            zip(
                peaks.frequency_hz[idx].tolist(),
                gate[idx].tolist(),
                peaks.level_db[idx].tolist(),
                peaks.level_dba[idx].tolist(),
                peaks.prominence_db[idx].tolist(),
                peaks.harmonic_order[idx].tolist(),
                peaks.fundamental_hz[idx].tolist(),
                strict=True,
            )
        )
        times = times_s.tolist()
        clipped = (quality == QUALITY_CLIPPED).tolist()
        i = 0
        while i < len(frames):
            fr = frames[i]
            j = i + 1
            while j < len(frames) and frames[j] == fr:
                j += 1
            t = times[fr]
            updates.extend(self._end_stale(t))
            updates.extend(self._frame(t, clipped[fr], rows[i:j]))
            i = j
        updates.extend(self._end_stale(times[-1]))
        return updates

    def finish(self) -> list[EventUpdate]:
        """End every live track (end of stream, sample-rate change, restart)."""
        updates = [self._ended(tr) for tr in self.tracks if tr.is_event]
        self.tracks = []
        return [u for u in updates if u is not None]

    def _frame(self, t: float, clipped: bool, rows: list[Row]) -> list[EventUpdate]:
        matched: set[int] = set()
        born: list[Track] = []
        tol_rel = self.settings.frequency_tolerance
        tol_abs = self.settings.frequency_tolerance_bins * self.delta_f
        min_prom = self.settings.event_min_prominence_db
        for row in rows:
            f = row[0]
            best, best_d = -1, math.inf
            for k, tr in enumerate(self.tracks):
                if k in matched:
                    continue
                last = tr.freqs[-1]
                d = abs(f - last)
                if d <= max(tol_rel * last, tol_abs) and d < best_d:
                    best, best_d = k, d
            if best >= 0:
                matched.add(best)
                self.tracks[best].add(t, *row, clipped)
            elif row[1] >= self.on_level and row[4] >= min_prom:
                tr = Track(self.channel, t)
                tr.add(t, *row, clipped)
                self._look_back(tr)
                born.append(tr)
        self._recent.append((t, clipped, rows))
        updates: list[EventUpdate] = []
        for k in sorted(matched):
            tr = self.tracks[k]
            if tr.is_event:
                if t - tr.last_emit >= self.ongoing_period_s - _EPS_S:
                    tr.last_emit = t
                    updates.append(EventUpdate(EventState.ONGOING, self.snapshot(tr), t))
            elif self._qualifies(tr, t):
                tr.event_id = next(self._ids)
                tr.start_time = self._start_time(tr)
                tr.last_emit = t
                updates.append(EventUpdate(EventState.ONSET, self.snapshot(tr), t))
        self.tracks.extend(born)
        return updates

    def _look_back(self, tr: Track) -> None:
        """Give a new track the frames just before it where the same tone was already above the offset level.

        A tone barely above the onset level crosses it only once most of a window holds it; its rise,
        above onset minus hysteresis, belongs to the event (one window and a hop back at most).
        """
        f = tr.freqs[0]
        t_next = tr.first_time
        earlier: list[tuple[float, Row]] = []
        clipped: list[bool] = []
        for tp, clip, rows in reversed(self._recent):
            if tr.first_time - tp > self.window_s + self.hop_s + _EPS_S or t_next - tp > 1.5 * self.hop_s:
                break
            tol = self.tolerance_hz(f)
            match = next((r for r in rows if abs(r[0] - f) <= tol), None)
            if match is None:
                break
            earlier.append((tp, match))
            clipped.append(clip)
            f, t_next = match[0], tp
        earlier.reverse()
        tr.prepend(earlier, clipped)

    def _end_stale(self, t: float) -> list[EventUpdate]:
        updates: list[EventUpdate] = []
        keep: list[Track] = []
        for tr in self.tracks:
            if t - tr.last_time > self.settings.max_gap_s + self.window_s + _EPS_S:
                if tr.is_event:
                    u = self._ended(tr)
                    if u is not None:
                        updates.append(u)
            else:
                keep.append(tr)
        self.tracks = keep
        return updates

    def _strong_level(self, tr: Track) -> float:
        """Level from which a frame counts as inside the tone (edge_db under its level in its first window)."""
        limit = tr.first_time + self.window_s + _EPS_S
        early = [g for tm, g in zip(tr.times, tr.gates, strict=True) if tm <= limit]
        return max(self.off_level, max(early) - self.edge_db)

    def _start_time(self, tr: Track) -> float:
        strong = self._strong_level(tr)
        return next(tm for tm, g in zip(tr.times, tr.gates, strict=True) if g >= strong)

    def _qualifies(self, tr: Track, t: float) -> bool:
        """Whether a candidate has lasted long enough (and its first window is complete) to be an event."""
        if t < tr.first_time + self.window_s - _EPS_S:
            return False
        strong = self._strong_level(tr)
        start = self._start_time(tr)
        last_strong = max(tm for tm, g in zip(tr.times, tr.gates, strict=True) if g >= strong)
        return last_strong - start >= self.settings.min_duration_s - _EPS_S

    def _end_time(self, tr: Track) -> float:
        t_last = tr.last_time
        since = t_last - self.window_s - self.hop_s - _EPS_S
        late = [g for tm, g in zip(tr.times, tr.gates, strict=True) if tm >= since]
        edge = max(self.off_level, max(late) - self.edge_db)
        return max(tm for tm, g in zip(tr.times, tr.gates, strict=True) if g >= edge)

    def _ended(self, tr: Track) -> EventUpdate | None:
        if not tr.is_event:
            return None
        event = self.snapshot(tr, final=True)
        self.ended[tr.event_id] = tr
        return EventUpdate(EventState.ENDED, event, tr.last_time)

    def snapshot(self, tr: Track, *, final: bool = False) -> SquealEvent:
        """The event of a track as it stands (final: with its refined end time)."""
        start = tr.start_time if tr.start_time is not None else self._start_time(tr)
        end = self._end_time(tr) if final else tr.last_time
        end = max(end, start)
        p = tr.peak_index
        order = min(tr.order_counts, key=lambda o: (-tr.order_counts[o], o))  # most frequent, ties: lower
        if tr.orders[p] == order:
            fundamental = tr.fundamentals[p]
        else:
            orders = np.asarray(tr.orders)
            fundamental = float(np.median(np.asarray(tr.fundamentals)[orders == order]))
        dba = max(tr.dbas) if self.reference.a_weighted else math.nan
        return SquealEvent(
            event_id=tr.event_id,
            channel=self.channel,
            start_s=start,
            end_s=end,
            frequency_hz=tr.freqs[p],
            frequency_min_hz=min(tr.freqs),
            frequency_max_hz=max(tr.freqs),
            peak_spl_dba=dba,
            peak_spl_db=max(tr.dbs),
            prominence_db=tr.proms[p],
            harmonic_order=order,
            fundamental_hz=fundamental,
            confirmed=tr.confirmed,
            # Looked up now, not when the peak was seen: live, the operating point of that moment may arrive
            # on its own topic after the audio does (Detector holds ENDED until it is known, then looks again).
            operating_point=self._op_at(tr.times[p]),
            peak_time_s=tr.times[p],
            clipped=tr.clipped,
        )
