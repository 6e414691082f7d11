"""The detector: sample chunks of one or more channels in, STFT peaks and squeal events out.

The live node and the offline analysis both drive this class, chunk by chunk, so they report the same
events for the same samples.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from squeal_detector.errors import DetectorError
from squeal_detector.events import EventState, EventTracker, EventUpdate, SquealEvent, Track
from squeal_detector.levels import ChannelKind, LevelReference, reference_for_unit
from squeal_detector.operating_point import OperatingPoint, OperatingPointHistory
from squeal_detector.peaks import PeakFinder, PeakTable
from squeal_detector.settings import DetectorSettings
from squeal_detector.stft import FrameBlock, StftPlan, StreamingStft

_HISTORY_S = 5.0
"""How long each channel's peaks are kept for the microphone/accelerometer confirmation [s]."""


@dataclass(frozen=True)
class Chunk:
    """A block of calibrated samples of one channel (the pure twin of brake_bench_msgs/SignalChunk)."""

    channel: str
    unit: str
    sample_rate_hz: float
    first_sample_index: int
    stamp_s: float
    """Time of data[0] [s]."""
    data: NDArray[np.floating]
    full_scale: float = 0.0
    """|sample| >= full_scale is clipped; 0 = unknown."""


@dataclass
class FrameResult:
    """What one chunk produced: the complete frames, their peaks and the event updates."""

    channel: str
    reference: LevelReference
    plan: StftPlan
    frames: FrameBlock
    times_s: NDArray[np.float64]
    """Centre time of each frame [s]."""
    peaks: PeakTable
    updates: list[EventUpdate] = field(default_factory=list)


class ChannelDetector:
    """STFT, peaks and event tracking of one channel; restarts cleanly on a new sample rate or unit."""

    def __init__(self, channel: str, settings: DetectorSettings, event_ids: itertools.count[int],
                 op_history: OperatingPointHistory) -> None:
        self.channel = channel
        self.settings = settings
        self._ids = event_ids
        self._ops = op_history
        self.sample_rate_hz = math.nan
        self.unit = ''
        self.restarts = 0
        """How many times the STFT restarted for a new sample rate or unit."""
        self.plan: StftPlan | None = None
        self.stream: StreamingStft | None = None
        self.finder: PeakFinder | None = None
        self.tracker: EventTracker | None = None
        self.reference: LevelReference | None = None

    def _start(self, sample_rate_hz: float, unit: str) -> None:
        self.reference = reference_for_unit(unit, self.settings.vibration_reference_m_s2)
        self.plan = StftPlan.build(self.settings, sample_rate_hz)
        self.stream = StreamingStft(self.plan)
        self.finder = PeakFinder(self.plan, self.settings, self.reference)
        self.tracker = EventTracker(self.channel, self.settings, self.plan, self.reference, self._ids,
                                    self._ops.at)
        self.sample_rate_hz = sample_rate_hz
        self.unit = unit

    def feed(self, chunk: Chunk) -> FrameResult:
        """Process one chunk; a changed sample rate or unit ends the live events and restarts the STFT."""
        updates: list[EventUpdate] = []
        if chunk.sample_rate_hz != self.sample_rate_hz or chunk.unit != self.unit:
            if self.tracker is not None:
                updates.extend(self.tracker.finish())
                self.restarts += 1
            self._start(chunk.sample_rate_hz, chunk.unit)
        assert self.plan is not None and self.stream is not None
        assert self.finder is not None and self.tracker is not None and self.reference is not None
        if chunk.first_sample_index < 0:
            msg = f'first_sample_index of channel {self.channel!r} must be >= 0, got {chunk.first_sample_index}'
            raise DetectorError(msg)
        frames = self.stream.feed(chunk.data, chunk.first_sample_index, chunk.full_scale)
        centre = frames.start_index.astype(np.float64) + self.plan.window_samples / 2.0
        times = chunk.stamp_s + (centre - chunk.first_sample_index) / chunk.sample_rate_hz
        peaks = self.finder.find(frames.power)
        updates.extend(self.tracker.process(times, frames.quality, peaks))
        return FrameResult(self.channel, self.reference, self.plan, frames, times, peaks, updates)

    def finish(self) -> list[EventUpdate]:
        """End the live events (end of the stream)."""
        return self.tracker.finish() if self.tracker is not None else []


class Detector:
    """Detector over several channels: shared event ids, operating point and mic/accelerometer confirmation."""

    def __init__(self, settings: DetectorSettings | None = None) -> None:
        self.settings = settings if settings is not None else DetectorSettings()
        self._ids = itertools.count(1)
        self.operating_points = OperatingPointHistory()
        self.channels: dict[str, ChannelDetector] = {}
        self._history: dict[str, tuple[NDArray[np.float64], NDArray[np.float64]]] = {}

    def add_operating_point(self, time_s: float, point: OperatingPoint) -> None:
        """Record the bench's operating point at time_s (events take the one at their peak)."""
        self.operating_points.add(time_s, point)

    def feed(self, chunk: Chunk) -> FrameResult:
        """Process one chunk of any channel."""
        det = self.channels.get(chunk.channel)
        if det is None:
            det = ChannelDetector(chunk.channel, self.settings, self._ids, self.operating_points)
            self.channels[chunk.channel] = det
        result = det.feed(chunk)
        self._confirm(result)
        return result

    def finish(self) -> list[EventUpdate]:
        """End every live event of every channel."""
        updates: list[EventUpdate] = []
        for det in self.channels.values():
            updates.extend(det.finish())
        return updates

    def _kind(self, channel: str) -> ChannelKind | None:
        det = self.channels.get(channel)
        return det.reference.kind if det is not None and det.reference is not None else None

    def _confirm(self, result: FrameResult) -> None:
        """Mark tones on which a microphone and an accelerometer channel agree, both ways."""
        if len(result.frames) == 0:
            return
        peaks = result.peaks
        t_new = result.times_s[peaks.frame]
        f_new = peaks.frequency_hz
        kind = result.reference.kind
        now = float(result.times_s[-1])
        window = result.plan.window_s
        tol = self.settings.confirm_tolerance
        others = [c for c in self.channels if c != result.channel and self._kind(c) not in (None, kind)]
        newly: set[int] = set()
        if others:
            since = float(result.times_s[0]) - window
            det = self.channels[result.channel]
            for tr in det.tracker.tracks if det.tracker is not None else []:
                if tr.confirmed or tr.last_time < since:
                    continue
                for other in others:
                    t_o, f_o = self._history.get(other, (np.empty(0), np.empty(0)))
                    if _agree(tr, since, t_o, f_o, window, tol):
                        tr.confirmed = True
                        newly.add(id(tr))
                        break
            for other in others:
                odet = self.channels[other]
                for tr in odet.tracker.tracks if odet.tracker is not None else []:
                    if not tr.confirmed and _agree(tr, float(result.times_s[0]) - window, t_new, f_new, window, tol):
                        tr.confirmed = True
        t_old, f_old = self._history.get(result.channel, (np.empty(0), np.empty(0)))
        keep = t_old >= now - _HISTORY_S
        self._history[result.channel] = (np.concatenate((t_old[keep], t_new)), np.concatenate((f_old[keep], f_new)))
        if newly and result.updates:
            det = self.channels[result.channel]
            confirmed_ids = {tr.event_id for tr in det.tracker.tracks if id(tr) in newly} if det.tracker else set()
            result.updates = [
                dataclasses.replace(u, event=dataclasses.replace(u.event, confirmed=True))
                if u.event.event_id in confirmed_ids else u for u in result.updates]


def _agree(track: Track, since_s: float, t_other: NDArray[np.float64], f_other: NDArray[np.float64],
           window_s: float, tolerance: float) -> bool:
    """Whether another channel had a peak within a window and a relative tolerance of the track's recent frames."""
    if len(t_other) == 0:
        return False
    order = np.argsort(t_other, kind='stable')
    t_sorted, f_sorted = t_other[order], f_other[order]
    for tm, fr in zip(reversed(track.times), reversed(track.freqs), strict=True):
        if tm < since_s:
            break
        lo = np.searchsorted(t_sorted, tm - window_s, side='left')
        hi = np.searchsorted(t_sorted, tm + window_s, side='right')
        if hi > lo and np.any(np.abs(f_sorted[lo:hi] - fr) <= tolerance * fr):
            return True
    return False


@dataclass
class Detection:
    """Offline detection of arrays: final events (ENDED snapshots) of every channel."""

    events: list[SquealEvent]
    frames: int


def detect(chunks: list[Chunk], settings: DetectorSettings | None = None,
           operating_points: list[tuple[float, OperatingPoint]] | None = None) -> Detection:
    """Run the detector over chunks in the given order and return the final events sorted by start."""
    det = Detector(settings)
    for t, op in operating_points or []:
        det.add_operating_point(t, op)
    events: list[SquealEvent] = []
    n_frames = 0
    for chunk in chunks:
        res = det.feed(chunk)
        n_frames += len(res.frames)
        events.extend(u.event for u in res.updates if u.state is EventState.ENDED)
    events.extend(u.event for u in det.finish() if u.state is EventState.ENDED)
    events.sort(key=lambda e: (e.start_s, e.frequency_hz))
    return Detection(events, n_frames)


def detect_samples(samples: NDArray[np.floating], sample_rate_hz: float, *, channel: str = 'audio',
                   unit: str = 'Pa', settings: DetectorSettings | None = None, full_scale: float = 0.0,
                   start_s: float = 0.0) -> Detection:
    """Detect the squeal events of one channel's samples (t = start_s at samples[0])."""
    chunk = Chunk(channel, unit, sample_rate_hz, 0, start_s, np.asarray(samples), full_scale)
    return detect([chunk], settings)
