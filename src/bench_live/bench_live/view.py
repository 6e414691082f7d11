"""The live view model: what a person watching the bench looks at, built from the bench's latest messages.

One model for both live views (the Foxglove bridge's derived topics and the terminal monitor's screen): the
controller's state and step, the operating point beside its setpoints, the current tones with their levels, the
CEA's predicted unstable modes paired with the detected tones, the diagnostics and the last squeal events.
"""

from __future__ import annotations

import math
import threading
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

DIAGNOSTIC_LEVELS = ('OK', 'WARN', 'ERROR', 'STALE')
"""diagnostic_msgs/DiagnosticStatus levels 0..3 by name."""


@dataclass(frozen=True)
class ControllerView:
    """The bench controller's state (from /bench/status)."""

    state_name: str
    matrix_name: str
    run_id: str
    step_index: int
    """0-based index of the current step."""
    step_count: int
    progress: float
    """Share of the matrix done [0..1]."""
    pressure_setpoint_bar: float
    speed_setpoint_rpm: float
    message: str

    @property
    def step_label(self) -> str:
        """The step as "step 2/4" (1-based), or "no step" outside a matrix."""
        return f'step {self.step_index + 1}/{self.step_count}' if self.step_count else 'no step'


@dataclass(frozen=True)
class OperatingPointView:
    """The measured operating point (from /bench/operating_point)."""

    pressure_bar: float
    speed_rpm: float
    disc_temperature_c: float
    stale: bool


@dataclass(frozen=True)
class Tone:
    """One tonal peak of the latest STFT frame."""

    frequency_hz: float
    level_db: float
    """[dB re the channel's reference]."""
    level_dba: float
    """[dB(A)]; NaN for vibration."""
    prominence_db: float


@dataclass(frozen=True)
class LevelsView:
    """Overall levels and tones of one channel's latest STFT frame (from /bench/squeal/peaks)."""

    channel: str
    time_s: float
    overall_db: float
    overall_dba: float
    reference: str
    tones: tuple[Tone, ...]


@dataclass(frozen=True)
class Mode:
    """One predicted unstable mode."""

    frequency_hz: float
    real_part_per_s: float
    label: str
    disc_participation: float


@dataclass(frozen=True)
class PredictionView:
    """The CEA's prediction at the operating point (from /bench/cea/prediction)."""

    pressure_bar: float
    speed_rpm: float
    disc_temperature_c: float
    mu: float
    outside_grid: bool
    table_id: str
    modes: tuple[Mode, ...]


@dataclass(frozen=True)
class EventView:
    """The latest update of one squeal event (from /bench/squeal/events)."""

    event_id: int
    channel: str
    state: str
    """ONSET, ONGOING or ENDED."""
    start_s: float
    duration_s: float
    frequency_hz: float
    peak_spl_dba: float
    peak_spl_db: float
    harmonic_order: int
    confirmed: bool
    pressure_bar: float
    speed_rpm: float


@dataclass(frozen=True)
class DiagnosticView:
    """One diagnostic status (from /diagnostics)."""

    name: str
    level: int
    """0 OK, 1 WARN, 2 ERROR, 3 STALE."""
    message: str

    @property
    def level_name(self) -> str:
        """OK, WARN, ERROR or STALE."""
        return DIAGNOSTIC_LEVELS[self.level] if 0 <= self.level < len(DIAGNOSTIC_LEVELS) else str(self.level)


@dataclass(frozen=True)
class ModeMatch:
    """A predicted unstable mode beside the detected tone nearest to it (None when none lies within tolerance)."""

    mode: Mode
    tone: Tone | None

    @property
    def offset_hz(self) -> float:
        """Detected minus predicted frequency [Hz]; NaN without a tone."""
        return self.tone.frequency_hz - self.mode.frequency_hz if self.tone else math.nan


def match_modes(modes: Sequence[Mode], tones: Sequence[Tone], tolerance: float) -> tuple[ModeMatch, ...]:
    """Pair each mode with the nearest tone within tolerance x its frequency (a tone serves one mode at most)."""
    taken: set[int] = set()
    out: list[ModeMatch] = []
    for mode in sorted(modes, key=lambda m: m.frequency_hz):
        best: int | None = None
        for i, tone in enumerate(tones):
            gap = abs(tone.frequency_hz - mode.frequency_hz)
            if i in taken or gap > tolerance * mode.frequency_hz:
                continue
            if best is None or gap < abs(tones[best].frequency_hz - mode.frequency_hz):
                best = i
        if best is not None:
            taken.add(best)
        out.append(ModeMatch(mode, tones[best] if best is not None else None))
    return tuple(out)


@dataclass(frozen=True)
class BenchView:
    """Everything the live views show, at one moment; None where nothing has arrived yet."""

    controller: ControllerView | None = None
    operating_point: OperatingPointView | None = None
    levels: dict[str, LevelsView] = field(default_factory=dict)
    """Latest frame per channel ("audio", "vibration")."""
    prediction: PredictionView | None = None
    diagnostics: dict[str, DiagnosticView] = field(default_factory=dict)
    events: tuple[EventView, ...] = ()
    """The last squeal events, newest first."""
    match_tolerance: float = 0.05

    @property
    def tones(self) -> tuple[Tone, ...]:
        """The microphone's current tones (the accelerometer's when no microphone frame has arrived)."""
        levels = self.levels.get('audio') or next(iter(self.levels.values()), None)
        return levels.tones if levels else ()

    def matches(self) -> tuple[ModeMatch, ...]:
        """The CEA's predicted unstable modes paired with the current tones."""
        if self.prediction is None:
            return ()
        return match_modes(self.prediction.modes, self.tones, self.match_tolerance)


class BenchState:
    """Thread-safe aggregator: message callbacks update it, views take `snapshot()`s."""

    def __init__(self, max_events: int = 10, match_tolerance: float = 0.05) -> None:
        self._lock = threading.Lock()
        self._view = BenchView(match_tolerance=match_tolerance)
        self._events: deque[EventView] = deque(maxlen=max_events)

    def snapshot(self) -> BenchView:
        """The view as it stands."""
        with self._lock:
            return replace(self._view, levels=dict(self._view.levels), diagnostics=dict(self._view.diagnostics))

    def set_controller(self, controller: ControllerView) -> None:
        """A new /bench/status."""
        with self._lock:
            self._view = replace(self._view, controller=controller)

    def set_operating_point(self, point: OperatingPointView) -> None:
        """A new /bench/operating_point."""
        with self._lock:
            self._view = replace(self._view, operating_point=point)

    def set_levels(self, levels: LevelsView) -> None:
        """A new STFT frame of one channel."""
        with self._lock:
            self._view = replace(self._view, levels={**self._view.levels, levels.channel: levels})

    def set_prediction(self, prediction: PredictionView) -> None:
        """A new CEA prediction."""
        with self._lock:
            self._view = replace(self._view, prediction=prediction)

    def set_diagnostics(self, statuses: Sequence[DiagnosticView]) -> None:
        """A /diagnostics array: each status replaces the one of its name."""
        with self._lock:
            merged = {**self._view.diagnostics, **{d.name: d for d in statuses}}
            self._view = replace(self._view, diagnostics=merged)

    def add_event(self, event: EventView) -> None:
        """A squeal event update: replaces the earlier update of the same event, newest first."""
        with self._lock:
            kept = [e for e in self._events if e.event_id != event.event_id or e.channel != event.channel]
            self._events.clear()
            self._events.append(event)
            self._events.extend(kept[: (self._events.maxlen or 1) - 1])
            self._view = replace(self._view, events=tuple(self._events))
