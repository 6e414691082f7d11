"""The live ema mode's core: hits cut from the DAQ stream as they come, judged, and averaged into FRFs.

A hit starts where the force reaches `trigger_n` newtons, at least one record after the previous start, and is
judged when its whole record has arrived. The rules are those of `ema analyze` (modal_analysis.frf) with an
absolute trigger and a fixed record length, so the live FRFs equal an offline analysis of the same recording.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bench_config.settings import NodeSettings, require_non_negative, require_positive
from modal_analysis.errors import EmaError
from modal_analysis.frf import FrfSettings, Hit, average, judge, triggers
from modal_analysis.records import Array, FrfSet, HammerRecording, Rejection
from modal_analysis.stream import Block, Chunk, ChunkJoiner

FORCE_PREFIX = 'force@'  # a force channel named 'force@POINT' says where the hammer hits (as the CSV input does)


def driving_point_of(force_channel: str) -> str:
    """The driving point a force channel's name gives ('force@1+Z' -> '1+Z'), '' when it names none."""
    return force_channel[len(FORCE_PREFIX) :] if force_channel.startswith(FORCE_PREFIX) else ''


@dataclass(frozen=True)
class LiveSettings(NodeSettings):
    """What the ema node listens to, how it cuts and judges hits, and where it publishes."""

    error = EmaError

    force_channel: str = 'force@1+Z'  # the hammer's channel on force_topic; 'force@POINT' names the driving point
    points: tuple[str, ...] = ()  # response channels on response_topic, in FRF row order (required)
    trigger_n: float = 20.0  # force that starts a hit [N]
    record_s: float = 0.9  # record length of a hit, and the least time between two hits [s]
    pretrigger_s: float = 0.005  # kept before the trigger [s]
    force_window_s: float = 0.002  # rectangular force window after the trigger [s]
    exponential_end: float = 0.01  # exponential window at the record end (1 = off)
    double_hit_level: float = 0.1  # a second impact above this share of the peak rejects the hit
    estimator: str = 'H1'  # H1 or H2
    upper_hz: float = 0.0  # FRFs published up to this frequency [Hz] (0 = up to Nyquist)
    force_topic: str = '/bench/force'
    response_topic: str = '/bench/vibration'
    frf_topic: str = '/bench/ema/frf'

    def __post_init__(self) -> None:
        """Refuse a value no hammer test can use, naming the parameter and the value."""
        if not self.points or not all(self.points):
            msg = f'parameter points = {list(self.points)} must name the response channels (e.g. ["1+Z", "5+Z"])'
            raise EmaError(msg)
        if not driving_point_of(self.force_channel):
            msg = f'parameter force_channel = {self.force_channel!r} must be force@POINT (the driving point)'
            raise EmaError(msg)
        require_positive(self, ('trigger_n', 'record_s'), EmaError)
        if not 0.0 <= self.pretrigger_s < self.record_s:
            msg = f'parameter pretrigger_s = {self.pretrigger_s!r} must be in [0, record_s = {self.record_s})'
            raise EmaError(msg)
        if not 0.0 < self.exponential_end <= 1.0:
            msg = f'parameter exponential_end = {self.exponential_end!r} must be in (0, 1]'
            raise EmaError(msg)
        if self.estimator not in ('H1', 'H2'):
            msg = f'parameter estimator = {self.estimator!r} must be H1 or H2'
            raise EmaError(msg)
        require_non_negative(self, ('upper_hz', 'force_window_s', 'double_hit_level'), EmaError)

    def frf_settings(self) -> FrfSettings:
        """The offline estimator's settings that cut and judge hits as this mode does."""
        return FrfSettings(
            trigger_n=self.trigger_n,
            pretrigger_s=self.pretrigger_s,
            record_s=self.record_s,
            force_window_s=self.force_window_s,
            exponential_end=self.exponential_end,
            double_hit_level=self.double_hit_level,
            estimator=self.estimator,
        )


@dataclass(frozen=True)
class HitVerdict:
    """One hit of the live stream: its name, and why it was rejected ('' when it joined the average)."""

    hit: str
    reason: str

    @property
    def used(self) -> bool:
        """Whether the hit joined the average."""
        return not self.reason


class LiveEma:
    """Feeds on chunks, cuts and judges each hit once its record is complete, keeps the averaged FRFs."""

    def __init__(self, settings: LiveSettings, source: str = 'live') -> None:
        """An empty average; `source` names the hits (as a recording's name does offline)."""
        self.settings = settings
        self.frf_settings = settings.frf_settings()
        self.source = source
        self.joiner = ChunkJoiner(settings.force_channel, settings.points)
        self.used: list[Hit] = []
        self.rejected: list[Rejection] = []
        self.frfs: FrfSet | None = None
        self._take_start = -1  # sample index where the current gap-free stretch began
        self._buffer_start = 0
        self._force: Array = np.empty(0)
        self._responses: Array = np.empty((len(settings.points), 0))
        self._pending: list[int] = []  # trigger sample indices whose record is not complete
        self._last_trigger = -(10**18)

    def _meta(self) -> HammerRecording:
        fsc = self.joiner.full_scale
        points = self.settings.points
        return HammerRecording(
            sample_rate_hz=self.joiner.sample_rate_hz,
            takes=(),
            points=points,
            driving_point=driving_point_of(self.settings.force_channel),
            force_full_scale=fsc.get(self.settings.force_channel),
            response_full_scale=tuple(fsc[p] for p in points) if all(p in fsc for p in points) else None,
            source=self.source,
        )

    def add(self, chunk: Chunk) -> list[HitVerdict]:
        """Take one chunk; returns the verdicts of the hits it completed (the FRFs are updated when one is used)."""
        verdicts: list[HitVerdict] = []
        for block in self.joiner.add(chunk):
            verdicts.extend(self._block(block))
        return verdicts

    def _block(self, b: Block) -> list[HitVerdict]:
        end = self._buffer_start + self._force.size
        if self._take_start < 0 or b.first_sample_index != end:  # start, or a gap: a new take
            self._take_start = self._buffer_start = b.first_sample_index
            self._force, self._responses = b.force, b.responses
            self._pending, self._last_trigger = [], -(10**18)
            first_new = 0
        else:
            first_new = self._force.size
            self._force = np.concatenate([self._force, b.force])
            self._responses = np.concatenate([self._responses, b.responses], axis=1)
        fs = self.joiner.sample_rate_hz
        n = round(self.settings.record_s * fs)
        pre = round(self.settings.pretrigger_s * fs)
        offset = self._buffer_start - self._take_start  # buffer index 0 in take samples
        found = triggers(
            np.abs(self._force[first_new:]), self.settings.trigger_n, n, self._last_trigger - offset - first_new
        )
        for t in found:
            self._last_trigger = offset + first_new + t
            self._pending.append(self._last_trigger)
        verdicts = []
        total = offset + self._force.size
        while self._pending and max(self._pending[0] - pre, 0) + n <= total:
            verdicts.append(self._cut(self._pending.pop(0), n, pre, offset, fs))
        keep = (self._pending[0] if self._pending else total) - pre - offset
        if keep > 0:
            self._force = self._force[keep:]
            self._responses = self._responses[:, keep:]
            self._buffer_start += keep
        return verdicts

    def _cut(self, t: int, n: int, pre: int, offset: int, fs: float) -> HitVerdict:
        start = max(t - pre, 0)
        i = start - offset
        name = f'{self.source} from sample {self._take_start} hit at t = {t / fs:.3f} s'
        hit = Hit(self._force[i : i + n], self._responses[:, i : i + n], t - start, name)
        meta = self._meta()
        why = judge(hit, meta, self.frf_settings, fs)
        if why:
            self.rejected.append(Rejection(name, why))
            return HitVerdict(name, why)
        self.used.append(hit)
        self.frfs = average(self.used, meta, self.frf_settings, tuple(self.rejected))
        return HitVerdict(name, '')
