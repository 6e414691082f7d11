"""What is damaged or missing in a recording, named for the user; its span is a gap in the data."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Damage:
    """One damaged, missing or unchecked part of a recording.

    `lost` is False for a note that loses no data (a split read without its metadata.yaml, chunks written
    without a CRC); otherwise [start_ns, end_ns] (bag time, when known) was not read and is a gap.
    """

    file: str
    """The split file or folder concerned, relative to the recording."""
    what: str
    """What is wrong and what was done about it."""
    start_ns: int | None = None
    end_ns: int | None = None
    messages_lost: int = 0
    """Messages known to be lost (from the file's own index; 0 when it cannot say)."""
    lost: bool = True

    @property
    def span_s(self) -> float:
        """Length of the gap [s] (0 when unknown or no data is lost)."""
        if not self.lost or self.start_ns is None or self.end_ns is None:
            return 0.0
        return max(0, self.end_ns - self.start_ns) * 1e-9

    def line(self) -> str:
        """'file: what (gap of 10.000 s, 29 messages lost)' for one line of output."""
        parts = []
        if self.lost and self.start_ns is not None and self.end_ns is not None:
            parts.append(f'gap of {self.span_s:.3f} s')
        if self.messages_lost:
            parts.append(f'{self.messages_lost} messages lost')
        return f'{self.file}: {self.what}' + (f' ({", ".join(parts)})' if parts else '')
