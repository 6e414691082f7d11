"""Progress bars with an ETA on stderr for long work (tqdm), the one progress display of every command.

A bar shows only when stderr is a terminal and the user did not ask for quiet; log lines (`say`) go to stderr
unless quiet, printed above a live bar so they do not break it. Cores report progress through plain callbacks
and never import this module.
"""

from __future__ import annotations

import sys
from types import TracebackType
from typing import TextIO

from tqdm import tqdm


class Progress:
    """One task's progress: `total` units of work, advanced as they finish, with elapsed time and ETA."""

    def __init__(
        self, what: str, total: float, unit: str = 'it', *, quiet: bool = False, stream: TextIO | None = None
    ) -> None:
        self.stream = stream if stream is not None else sys.stderr
        self.quiet = quiet
        self.enabled = not quiet and _is_terminal(self.stream)
        self._bar = tqdm(
            total=total,
            desc=what,
            unit=unit,
            file=self.stream,
            disable=not self.enabled,
            dynamic_ncols=True,
            smoothing=0.1,
        )
        # counted here too: a disabled tqdm bar (quiet, or not a terminal) counts nothing
        self._done: float = 0
        self._total: float = total

    @property
    def done(self) -> float:
        """Units of work finished so far."""
        return self._done

    @property
    def total(self) -> float:
        """Units of work expected."""
        return self._total

    def advance(self, n: float = 1.0) -> None:
        """Count n more units as finished."""
        self._done += n
        self._bar.update(n)

    def set(self, done: float, total: float | None = None) -> None:
        """Absolute progress: `done` of `total` units (total unchanged when None)."""
        if total is not None and total != self._total:
            self._total = total
            self._bar.total = total
        self._bar.update(done - self._done)
        self._done = done

    def say(self, line: str) -> None:
        """A log line on stderr (unless quiet), above the bar."""
        if self.quiet:
            return
        if self.enabled:
            self._bar.write(line, file=self.stream)
        else:
            print(line, file=self.stream, flush=True)

    def warn(self, line: str) -> None:
        """A warning or refusal on stderr, even when quiet (quiet silences progress, never what went wrong)."""
        if self.enabled:
            self._bar.write(line, file=self.stream)
        else:
            print(line, file=self.stream, flush=True)

    def close(self) -> None:
        """End the bar (it stays on screen with its final count and time)."""
        self._bar.close()

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, kind: type[BaseException] | None, value: BaseException | None, tb: TracebackType | None) -> None:
        self.close()


def _is_terminal(stream: TextIO) -> bool:
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):
        return False
