"""Analysis of one recording: the live Detector run over its chunks, plus what the tables and plots need."""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from squeal_detector.detector import Chunk, Detector
from squeal_detector.events import EventState, SquealEvent
from squeal_detector.levels import ChannelKind
from squeal_detector.offline.spectrogram import ANALYSIS_COLUMNS, ReducedSpectrogram
from squeal_detector.operating_point import OperatingPoint
from squeal_detector.settings import DetectorSettings
from squeal_detector.stft import QUALITY_CLIPPED, QUALITY_NAN

if TYPE_CHECKING:
    from squeal_detector.offline.runs import RecordingRows


@dataclass(frozen=True)
class Step:
    """One brake application (a run step of the controller): (run_id, step_index) and its time span."""

    run_id: str
    step_index: int
    start_s: float
    end_s: float
    """Span [s], in the recording's time base (the chunks' stamps)."""
    pressure_setpoint_bar: float = math.nan
    speed_setpoint_rpm: float = math.nan
    matrix: str = ''
    outcome: str = ''


@dataclass(frozen=True)
class DataDamage:
    """A part of a recording that is lost or unreadable (a damaged split or chunk, a truncated file).

    Its span is a gap in the analysis: nothing in it was heard or missed, it was not there to analyse.
    """

    what: str
    """What is damaged and how, naming the file (e.g. 'split_00002/split_00002_0.mcap: truncated')."""
    start_s: float = math.nan
    """Start of the span lost [s] in the recording's time base (NaN when unknown)."""
    end_s: float = math.nan
    messages_lost: int = 0
    """Messages known to be lost (from the file's index; 0 when unknown)."""
    lost: bool = True
    """False for a note that loses no data (e.g. a split read without its metadata.yaml)."""


@dataclass
class ChannelStats:
    """What a channel held: rate, frames, and the quality problems met."""

    kind: str
    sample_rate_hz: float
    samples: int = 0
    frames: int = 0
    nan_frames: int = 0
    clipped_frames: int = 0
    gaps: int = 0
    dropped_samples: int = 0
    stft_restarts: int = 0


@dataclass
class RecordingAnalysis:
    """Everything analysed in one recording (times are in the recording's own time base)."""

    source: str
    """Name of the recording in the tables (file or folder name)."""
    path: str
    settings: DetectorSettings
    t0_s: float
    """Time of the recording's first sample [s] (0 for audio files; ROS time for bags)."""
    duration_s: float
    events: list[SquealEvent]
    channels: dict[str, ChannelStats]
    spectrograms: dict[str, ReducedSpectrogram]
    pressure: tuple[NDArray[np.float64], NDArray[np.float64]]
    """(times [s], brake-line pressure [bar]) as measured."""
    operating_points: tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]
    """(times [s], pressure [bar], speed [rpm], disc temperature [degC])."""
    steps: list[Step] = field(default_factory=list)
    elapsed_s: float = 0.0
    """Wall time the analysis took [s]."""
    metadata: dict[str, str] = field(default_factory=dict)
    stop_numbers: tuple[NDArray[np.float64], NDArray[np.float64]] = field(
        default_factory=lambda: (np.zeros(0), np.zeros(0))
    )
    """(times [s], the dyno's stop number) when the CAN map has one; empty otherwise."""
    damage: list[DataDamage] = field(default_factory=list)
    """Damaged or missing parts of the recording; their spans were not analysed."""
    rows: RecordingRows | None = field(default=None, repr=False, compare=False)
    """Its rows of events.csv and runs.csv once made (`runs.recording_rows`): a batch worker makes them."""

    @property
    def sound_events(self) -> list[SquealEvent]:
        """Events of microphone channels."""
        return [e for e in self.events if self.channels[e.channel].kind == ChannelKind.SOUND.value]

    @property
    def vibration_events(self) -> list[SquealEvent]:
        """Events of accelerometer channels."""
        return [e for e in self.events if self.channels[e.channel].kind == ChannelKind.VIBRATION.value]


class RecordingAnalyzer:
    """Feeds one recording's chunks, operating points and pressures (in recorded order) through the Detector."""

    def __init__(
        self, source: str, path: str, settings: DetectorSettings | None = None, *, spectrogram: bool = True
    ) -> None:
        self.source = source
        self.path = path
        self.settings = settings if settings is not None else DetectorSettings()
        self.detector = Detector(self.settings, ongoing_period_s=math.inf)
        self.events: list[SquealEvent] = []
        self.stats: dict[str, ChannelStats] = {}
        self.spectrograms: dict[str, ReducedSpectrogram] = {}
        self._spectrogram = spectrogram
        self._t0 = math.inf
        self._t1 = -math.inf
        self._pressure_t: list[float] = []
        self._pressure: list[float] = []
        self._op: list[tuple[float, float, float, float]] = []
        self._line_t: list[float] = []
        self._line: list[float] = []
        self._stops: list[tuple[float, float]] = []
        self._started = time.perf_counter()
        self.metadata: dict[str, str] = {}
        self.damage: list[DataDamage] = []

    def chunk(self, chunk: Chunk) -> None:
        """Analyse one chunk."""
        result = self.detector.feed(chunk)
        n = len(chunk.data)
        if n:
            self._t0 = min(self._t0, chunk.stamp_s)
            self._t1 = max(self._t1, chunk.stamp_s + n / chunk.sample_rate_hz)
        st = self.stats.get(chunk.channel)
        kind = result.reference.kind.value
        if st is None:
            st = ChannelStats(kind, chunk.sample_rate_hz)
            self.stats[chunk.channel] = st
        st.kind = kind
        st.sample_rate_hz = chunk.sample_rate_hz
        st.samples += n
        q = result.frames.quality
        st.frames += len(q)
        st.nan_frames += int(np.count_nonzero(q == QUALITY_NAN))
        st.clipped_frames += int(np.count_nonzero(q == QUALITY_CLIPPED))
        det = self.detector.channels[chunk.channel]
        if det.stream is not None:
            st.gaps = det.stream.gaps
            st.dropped_samples = det.stream.dropped_samples
        st.stft_restarts = det.restarts
        if self._spectrogram and len(q):
            spec = self.spectrograms.get(chunk.channel)
            if spec is None or len(spec.frequencies_hz) * spec.row_group > result.frames.power.shape[1]:
                spec = ReducedSpectrogram.for_band(
                    result.reference, result.plan.frequencies_hz, max_columns=ANALYSIS_COLUMNS
                )
                self.spectrograms[chunk.channel] = spec
            spec.add(result.times_s, result.frames.power)
        self.events.extend(u.event for u in result.updates if u.state is EventState.ENDED)

    def operating_point(self, time_s: float, point: OperatingPoint) -> None:
        """Record the operating point at time_s (events take the one at their peak)."""
        self.detector.add_operating_point(time_s, point)
        self._op.append((time_s, point.pressure_bar, point.speed_rpm, point.disc_temperature_c))
        if math.isfinite(point.pressure_bar):
            self._pressure_t.append(time_s)
            self._pressure.append(point.pressure_bar)

    def pressure_sample(self, time_s: float, pressure_bar: float) -> None:
        """Record a brake-line pressure sample (e.g. /bench/pressure); preferred over the operating point's."""
        self._line_t.append(time_s)
        self._line.append(pressure_bar)

    def stop_number(self, time_s: float, number: float) -> None:
        """Record the dyno's stop number at time_s (applications are cut from it when no steps were recorded)."""
        self._stops.append((time_s, number))

    def finish(self, steps: Sequence[Step] = ()) -> RecordingAnalysis:
        """End the live events and return the analysis."""
        self.events.extend(u.event for u in self.detector.finish() if u.state is EventState.ENDED)
        self.events.sort(key=lambda e: (e.start_s, e.frequency_hz))
        t0 = self._t0 if math.isfinite(self._t0) else 0.0
        duration = self._t1 - t0 if math.isfinite(self._t1) else 0.0
        op = np.asarray(self._op, dtype=np.float64).reshape(-1, 4)
        return RecordingAnalysis(
            source=self.source,
            path=self.path,
            settings=self.settings,
            t0_s=t0,
            duration_s=duration,
            events=self.events,
            channels=self.stats,
            spectrograms=self.spectrograms,
            pressure=(np.asarray(self._line_t), np.asarray(self._line))
            if self._line
            else (np.asarray(self._pressure_t), np.asarray(self._pressure)),
            operating_points=(op[:, 0], op[:, 1], op[:, 2], op[:, 3]),
            steps=list(steps),
            elapsed_s=time.perf_counter() - self._started,
            metadata=dict(self.metadata),
            stop_numbers=(
                np.asarray([t for t, _ in self._stops], dtype=np.float64),
                np.asarray([n for _, n in self._stops], dtype=np.float64),
            ),
            damage=list(self.damage),
        )


def damage_line(damage: DataDamage, t0_s: float = 0.0) -> str:
    """One line on a damage: what, the span lost (seconds from t0_s) when known, the messages lost when known."""
    span = (
        f'; gap {damage.start_s - t0_s:.3f}-{damage.end_s - t0_s:.3f} s ({damage.end_s - damage.start_s:.3f} s)'
        if math.isfinite(damage.start_s) and math.isfinite(damage.end_s)
        else ''
    )
    lost = f', {damage.messages_lost} messages lost' if damage.messages_lost else ''
    return f'{damage.what}{span}{lost}'
