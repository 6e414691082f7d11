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
"""How long each channel's peaks are kept at least for the microphone/accelerometer confirmation [s]."""
_RELEASE_TIMEOUT_S = 2.0
"""An ENDED update waits at most this long (data time) for the other kind of channel to catch up and for the
operating point of its peak to be known [s]."""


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

    def __init__(
        self,
        channel: str,
        settings: DetectorSettings,
        event_ids: itertools.count[int],
        op_history: OperatingPointHistory,
        ongoing_period_s: float = 0.0,
    ) -> None:
        self.channel = channel
        self.ongoing_period_s = ongoing_period_s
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
        self.tracker = EventTracker(
            self.channel, self.settings, self.plan, self.reference, self._ids, self._ops.at, self.ongoing_period_s
        )
        self.sample_rate_hz = sample_rate_hz
        self.unit = unit

    def feed(self, chunk: Chunk) -> FrameResult:
        """Process one chunk; a changed sample rate or unit ends the live events and restarts the STFT."""
        # Refuse a bad chunk before touching any state: it changes nothing.
        reference_for_unit(chunk.unit, self.settings.vibration_reference_m_s2)
        if not (math.isfinite(chunk.sample_rate_hz) and chunk.sample_rate_hz > 0.0):
            msg = f'sample_rate_hz of channel {self.channel!r} must be a positive number, got {chunk.sample_rate_hz!r}'
            raise DetectorError(msg)
        if chunk.first_sample_index < 0:
            msg = f'first_sample_index of channel {self.channel!r} must be >= 0, got {chunk.first_sample_index}'
            raise DetectorError(msg)
        if chunk.sample_rate_hz != self.sample_rate_hz or chunk.unit != self.unit:
            StftPlan.build(self.settings, chunk.sample_rate_hz)  # raises if the rate does not suit the settings
        updates: list[EventUpdate] = []
        if chunk.sample_rate_hz != self.sample_rate_hz or chunk.unit != self.unit:
            if self.tracker is not None:
                updates.extend(self.tracker.finish())
                self.restarts += 1
            self._start(chunk.sample_rate_hz, chunk.unit)
        assert self.plan is not None and self.stream is not None
        assert self.finder is not None and self.tracker is not None and self.reference is not None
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

    def __init__(self, settings: DetectorSettings | None = None, *, ongoing_period_s: float = 0.0) -> None:
        """ongoing_period_s: ONGOING updates of an event at most this often [s] (0: every frame, inf: never)."""
        self.settings = settings if settings is not None else DetectorSettings()
        self.ongoing_period_s = ongoing_period_s
        self._ids = itertools.count(1)
        self.operating_points = OperatingPointHistory()
        self.channels: dict[str, ChannelDetector] = {}
        self._history: dict[str, tuple[NDArray[np.float64], NDArray[np.float64]]] = {}
        self._latest: dict[str, float] = {}
        self._held: list[tuple[str, EventUpdate]] = []

    def add_operating_point(self, time_s: float, point: OperatingPoint) -> None:
        """Record the bench's operating point at time_s (events take the one at their peak)."""
        self.operating_points.add(time_s, point)

    def feed(self, chunk: Chunk) -> FrameResult:
        """Process one chunk of any channel.

        ENDED updates wait until the channels of the other kind (microphone vs accelerometer) have been
        analysed past the event's end, so its confirmation does not depend on the order chunks arrive in;
        they may therefore come out of a later chunk, of any channel.
        """
        det = self.channels.get(chunk.channel)
        if det is None:
            det = ChannelDetector(chunk.channel, self.settings, self._ids, self.operating_points, self.ongoing_period_s)
            self.channels[chunk.channel] = det
        result = det.feed(chunk)
        if len(result.frames):
            self._latest[chunk.channel] = float(result.times_s[-1])
        self._confirm(result)
        held = [u for u in result.updates if u.state is EventState.ENDED]
        result.updates = [u for u in result.updates if u.state is not EventState.ENDED]
        self._held.extend((chunk.channel, u) for u in held)
        result.updates.extend(self._release(final=False))
        return result

    @property
    def open_events(self) -> int:
        """Events started and not yet reported ENDED (live ones and ENDED updates still held)."""
        live = sum(1 for d in self.channels.values() if d.tracker is not None for tr in d.tracker.tracks if tr.is_event)
        return live + len(self._held)

    def finish(self) -> list[EventUpdate]:
        """End every live event of every channel."""
        for name, det in self.channels.items():
            self._held.extend((name, u) for u in det.finish())
        return self._release(final=True)

    def _kind(self, channel: str) -> ChannelKind | None:
        det = self.channels.get(channel)
        return det.reference.kind if det is not None and det.reference is not None else None

    def _others(self, channel: str) -> list[str]:
        kind = self._kind(channel)
        return [c for c in self.channels if c != channel and self._kind(c) not in (None, kind)]

    def _release(self, *, final: bool) -> list[EventUpdate]:
        """ENDED updates whose other-kind channels have passed their end (or all, when final)."""
        out: list[EventUpdate] = []
        keep: list[tuple[str, EventUpdate]] = []
        for channel, u in self._held:
            e = u.event
            det = self.channels[channel]
            window = det.plan.window_s if det.plan is not None else 0.0
            others = self._others(channel)
            own = self._latest.get(channel, e.end_s)
            ready = (
                final
                or (
                    all(self._latest.get(o, -math.inf) >= e.end_s + window for o in others)
                    and self._operating_point_known(e.peak_time_s)
                )
                or own >= e.end_s + _RELEASE_TIMEOUT_S
            )
            if not ready:
                keep.append((channel, u))
                continue
            track = det.tracker.ended.pop(e.event_id, None) if det.tracker is not None else None
            if track is not None and not track.confirmed:
                for other in others:
                    t_o, f_o = self._history.get(other, (np.empty(0), np.empty(0)))
                    if _agree(track, track.first_time, t_o, f_o, window, self.settings.confirm_tolerance):
                        track.confirmed = True
                        break
            confirmed = (track is not None and track.confirmed) or e.confirmed
            op = self.operating_points.at(e.peak_time_s)
            out.append(dataclasses.replace(u, event=dataclasses.replace(e, confirmed=confirmed, operating_point=op)))
        self._held = keep
        return out

    def _operating_point_known(self, time_s: float) -> bool:
        """Whether the operating point at time_s is final: one stamped later has arrived (or none ever will).

        Live, the operating point comes on its own topic and may lag the audio; an ENDED event waits for it,
        so that live and offline analysis give an event the same operating point.
        """
        return len(self.operating_points) == 0 or self.operating_points.known_at(time_s)

    def _confirm(self, result: FrameResult) -> None:
        """Mark tones on which a microphone and an accelerometer channel agree, both ways."""
        if len(result.frames) == 0:
            return
        peaks = result.peaks
        strong = peaks.prominence_db >= self.settings.event_min_prominence_db  # noise peaks never confirm
        t_new = result.times_s[peaks.frame[strong]]
        f_new = peaks.frequency_hz[strong]
        window = result.plan.window_s
        tol = self.settings.confirm_tolerance
        others = self._others(result.channel)
        newly: set[int] = set()
        since = float(result.times_s[0]) - window
        if others:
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
                if odet.tracker is None:
                    continue
                for tr in [*odet.tracker.tracks, *odet.tracker.ended.values()]:
                    if not tr.confirmed and _agree(tr, since, t_new, f_new, window, tol):
                        tr.confirmed = True
        # Keep each channel's peaks for as long as any live or held track of another channel may need them.
        horizon = min(
            [float(result.times_s[-1]) - _HISTORY_S]
            + [
                tr.first_time
                for o in others
                if (tracker := self.channels[o].tracker) is not None
                for tr in [*tracker.tracks, *tracker.ended.values()]
            ]
        )
        t_old, f_old = self._history.get(result.channel, (np.empty(0), np.empty(0)))
        keep = t_old >= horizon - window
        self._history[result.channel] = (np.concatenate((t_old[keep], t_new)), np.concatenate((f_old[keep], f_new)))
        if newly and result.updates:
            det = self.channels[result.channel]
            confirmed_ids = {tr.event_id for tr in det.tracker.tracks if id(tr) in newly} if det.tracker else set()
            result.updates = [
                dataclasses.replace(u, event=dataclasses.replace(u.event, confirmed=True))
                if u.event.event_id in confirmed_ids
                else u
                for u in result.updates
            ]


def _agree(
    track: Track,
    since_s: float,
    t_other: NDArray[np.float64],
    f_other: NDArray[np.float64],
    window_s: float,
    tolerance: float,
) -> bool:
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


def detect(
    chunks: list[Chunk],
    settings: DetectorSettings | None = None,
    operating_points: list[tuple[float, OperatingPoint]] | None = None,
) -> Detection:
    """Run the detector over chunks in the given order and return the final events sorted by start."""
    det = Detector(settings, ongoing_period_s=math.inf)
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


def detect_samples(
    samples: NDArray[np.floating],
    sample_rate_hz: float,
    *,
    channel: str = 'audio',
    unit: str = 'Pa',
    settings: DetectorSettings | None = None,
    full_scale: float = 0.0,
    start_s: float = 0.0,
) -> Detection:
    """Detect the squeal events of one channel's samples (t = start_s at samples[0])."""
    chunk = Chunk(channel, unit, sample_rate_hz, 0, start_s, np.asarray(samples), full_scale)
    return detect([chunk], settings)
