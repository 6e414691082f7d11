"""Health of the drivers' input streams (rate, dropped, stale, clipping, out of range) and a once-only fault log."""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field
from enum import IntEnum


class Level(IntEnum):
    """Diagnostic level, numerically equal to diagnostic_msgs/DiagnosticStatus levels."""

    OK = 0
    WARN = 1
    ERROR = 2
    STALE = 3


@dataclass(frozen=True)
class Report:
    """One stream's health at one moment: level, a readable message and key values (with units in the keys)."""

    name: str
    level: Level
    message: str
    values: dict[str, str]


@dataclass
class FaultLog:
    """Counts faults by kind and tells whether an occurrence is the first of its (kind, where).

    Drivers log the first occurrence of each fault with what and where, and only count the rest,
    so a broken sensor never floods the log.
    """

    counts: dict[str, int] = field(default_factory=dict)
    last_detail: dict[str, str] = field(default_factory=dict)
    _seen: set[tuple[str, str]] = field(default_factory=set)

    def record(self, kind: str, where: str, detail: str, n: int = 1) -> bool:
        """Count n faults of a kind; True when this (kind, where) is new and should be reported."""
        self.counts[kind] = self.counts.get(kind, 0) + n
        self.last_detail[kind] = detail
        key = (kind, where)
        if key in self._seen:
            return False
        self._seen.add(key)
        return True

    def total(self, kind: str) -> int:
        """The number of faults of a kind so far."""
        return self.counts.get(kind, 0)


class StreamHealth:
    """Health of one input stream: arrival rate, age of the last input, and fault counters."""

    FAULT_KINDS = ('dropped', 'clipped', 'out_of_range', 'nan', 'malformed')

    def __init__(
        self,
        name: str,
        stale_after_s: float,
        expected_rate_hz: float = 0.0,
        rate_window_s: float = 5.0,
        unit: str = 'items',
    ) -> None:
        """Track a stream named for the diagnostics; stale when nothing arrived for stale_after_s."""
        self.name = name
        self.stale_after_s = stale_after_s
        self.expected_rate_hz = expected_rate_hz
        self.rate_window_s = rate_window_s
        self.unit = unit
        self.total_received = 0
        self.last_time_s: float | None = None
        self.first_time_s: float | None = None
        self.faults: dict[str, int] = dict.fromkeys(self.FAULT_KINDS, 0)
        self._reported_faults: dict[str, int] = dict.fromkeys(self.FAULT_KINDS, 0)
        self._arrivals: deque[tuple[float, int]] = deque()
        self.last_value: str = ''

    def received(self, time_s: float, n: int = 1) -> None:
        """Note n items (frames, chunks) arriving at time_s [s]."""
        self.total_received += n
        if self.first_time_s is None:
            self.first_time_s = time_s
        self.last_time_s = time_s if self.last_time_s is None else max(self.last_time_s, time_s)
        self._arrivals.append((time_s, n))

    def fault(self, kind: str, n: int = 1) -> None:
        """Count n faults of a kind (one of FAULT_KINDS)."""
        self.faults[kind] = self.faults.get(kind, 0) + n

    def rate_hz(self, now_s: float) -> float:
        """Items per second over the last rate window (0 before anything arrived)."""
        while self._arrivals and self._arrivals[0][0] < now_s - self.rate_window_s:
            self._arrivals.popleft()
        if not self._arrivals or self.first_time_s is None:
            return 0.0
        span = min(self.rate_window_s, max(now_s - self.first_time_s, 1e-9))
        return sum(n for _, n in self._arrivals) / span

    def age_s(self, now_s: float) -> float:
        """Seconds since the last input (inf when nothing arrived yet)."""
        return float('inf') if self.last_time_s is None else max(0.0, now_s - self.last_time_s)

    def is_stale(self, now_s: float) -> bool:
        """Whether the stream is older than its staleness limit."""
        return self.age_s(now_s) > self.stale_after_s

    def report(self, now_s: float) -> Report:
        """The stream's health now; faults since the previous report raise WARN, staleness ERROR/STALE."""
        recent = {k: self.faults[k] - self._reported_faults.get(k, 0) for k in self.faults}
        self._reported_faults = dict(self.faults)
        rate = self.rate_hz(now_s)
        age = self.age_s(now_s)
        values = {
            f'rate_{self.unit}_per_s': f'{rate:.2f}',
            'expected_rate_per_s': f'{self.expected_rate_hz:.2f}',
            'age_s': 'never' if age == float('inf') else f'{age:.3f}',
            f'received_{self.unit}': str(self.total_received),
        }
        values.update({f'{k}_total': str(v) for k, v in self.faults.items()})
        if self.last_value:
            values['last_value'] = self.last_value
        if self.last_time_s is None:
            return Report(self.name, Level.STALE, 'no input yet', values)
        if age > self.stale_after_s:
            return Report(self.name, Level.ERROR, f'stale: no input for {age:.2f} s', values)
        problems = [f'{n} {k.replace("_", " ")}' for k, n in recent.items() if n > 0]
        if problems:
            return Report(self.name, Level.WARN, 'since last report: ' + ', '.join(problems), values)
        if (
            self.expected_rate_hz > 0.0
            and self.first_time_s is not None
            and now_s - self.first_time_s > self.rate_window_s
            and rate < 0.8 * self.expected_rate_hz
        ):
            return Report(
                self.name, Level.WARN, f'rate {rate:.1f}/s below expected {self.expected_rate_hz:.1f}/s', values
            )
        return Report(self.name, Level.OK, 'ok', values)
