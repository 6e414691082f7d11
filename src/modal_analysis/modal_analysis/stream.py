"""Hammer-test time data as the DAQ streams it: calibrated chunks of a force channel and response channels.

The live ema node and `ema analyze` of a recording both turn chunks into samples here, so both see the same
samples: channels joined on the DAQ's running sample index, a gap (dropped chunks) ending one take and starting
the next.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from modal_analysis.errors import EmaError
from modal_analysis.records import Array, HammerRecording, Take

FORCE_UNIT = 'N'
RESPONSE_UNIT = 'm/s^2'


@dataclass(frozen=True)
class Chunk:
    """One DAQ channel's calibrated samples (a SignalChunk's content)."""

    channel: str  # channel name: the response point ('3+Z') or the hammer's name
    unit: str  # 'N' for the force, 'm/s^2' for responses
    first_sample_index: int
    sample_rate_hz: float
    full_scale: float  # [unit]; 0 = unknown
    data: Array  # (n,) [unit]


@dataclass(frozen=True)
class Block:
    """Samples of every channel over one stretch without a gap, aligned on the sample index."""

    first_sample_index: int
    force: Array  # (n,) [N]
    responses: Array  # (channels, n) [m/s^2]


class ChunkJoiner:
    """Joins the chunks of a force channel and response channels into aligned blocks (one per sample index).

    A block is handed out when every channel has delivered it; a channel whose next chunk does not start where
    its last one ended has lost chunks, and the blocks before the gap are flushed as a take of their own.
    """

    def __init__(self, force_channel: str, points: Sequence[str]) -> None:
        """Channels by name: the force channel and the response points, in order."""
        self.force_channel = force_channel
        self.points = tuple(points)
        self.names = (force_channel, *self.points)
        self._pending: dict[int, dict[str, Chunk]] = {}
        self._next: dict[str, int] = {}
        self.sample_rate_hz = 0.0
        self.full_scale: dict[str, float] = {}
        self.gaps: list[str] = []

    def add(self, chunk: Chunk) -> list[Block]:
        """Take one chunk; returns the blocks it completes, in sample order (chunks of other channels ignored)."""
        if chunk.channel not in self.names:
            return []
        want = FORCE_UNIT if chunk.channel == self.force_channel else RESPONSE_UNIT
        if chunk.unit != want:
            msg = f'channel {chunk.channel!r} is in {chunk.unit!r}, expected {want!r}'
            raise EmaError(msg)
        if not (math.isfinite(chunk.sample_rate_hz) and chunk.sample_rate_hz >= 1.0):
            msg = f'channel {chunk.channel!r}: sample rate {chunk.sample_rate_hz!r} Hz is not a positive rate'
            raise EmaError(msg)
        if self.sample_rate_hz and chunk.sample_rate_hz != self.sample_rate_hz:
            msg = f'channel {chunk.channel!r} at {chunk.sample_rate_hz:g} Hz, the others at {self.sample_rate_hz:g} Hz'
            raise EmaError(msg)
        self.sample_rate_hz = chunk.sample_rate_hz
        if chunk.full_scale > 0.0:
            self.full_scale[chunk.channel] = chunk.full_scale
        expected = self._next.get(chunk.channel)
        if expected is not None and chunk.first_sample_index != expected:
            self.gaps.append(f'{chunk.channel}: samples {expected}-{chunk.first_sample_index - 1} missing')
        self._next[chunk.channel] = chunk.first_sample_index + chunk.data.size
        self._pending.setdefault(chunk.first_sample_index, {})[chunk.channel] = chunk
        out = []
        for index in sorted(self._pending):
            group = self._pending[index]
            if len(group) < len(self.names):
                missing = [n for n in self.names if n not in group]
                if not all(self._next.get(n, -1) > index for n in missing):
                    break  # a missing chunk may still come (the topics arrive apart)
                # every missing channel has already streamed past this block: its chunk was lost, or sent before
                # this joiner listened (a node started after the DAQ), so the block can never be completed
                del self._pending[index]
                self.gaps.append(f'sample {index}: no chunk of {", ".join(missing)}')
                continue
            del self._pending[index]
            sizes = {c.data.size for c in group.values()}
            if len(sizes) != 1:
                self.gaps.append(f'sample {index}: chunks of {sorted(sizes)} samples')
                continue
            out.append(
                Block(
                    index,
                    np.asarray(group[self.force_channel].data, dtype=np.float64),
                    np.array([np.asarray(group[p].data, dtype=np.float64) for p in self.points]),
                )
            )
        if len(self._pending) > 1000:  # a channel that stopped: drop what can no longer be completed
            for index in sorted(self._pending)[:-1000]:
                del self._pending[index]
        return out


def _takes(blocks: Sequence[Block], name: str) -> list[Take]:
    takes: list[Take] = []
    run: list[Block] = []

    def flush() -> None:
        if run:
            takes.append(
                Take(
                    np.concatenate([b.force for b in run]),
                    np.concatenate([b.responses for b in run], axis=1),
                    f'{name} from sample {run[0].first_sample_index}',
                )
            )
            run.clear()

    for b in blocks:
        if run and b.first_sample_index != run[-1].first_sample_index + run[-1].force.size:
            flush()
        run.append(b)
    flush()
    return takes


def recording_from_chunks(
    chunks: Iterable[Chunk], force_channel: str, points: Sequence[str], driving_point: str, source: str
) -> HammerRecording:
    """A hammer recording from streamed chunks: one take per gap-free stretch, the DAQ's full scales kept."""
    joiner = ChunkJoiner(force_channel, points)
    blocks: list[Block] = []
    for c in chunks:
        blocks.extend(joiner.add(c))
    if not blocks:
        msg = f'{source}: no samples of the force channel {force_channel!r} and points {list(points)} together'
        raise EmaError(msg)
    fsc = joiner.full_scale
    return HammerRecording(
        sample_rate_hz=joiner.sample_rate_hz,
        takes=tuple(_takes(blocks, source)),
        points=tuple(points),
        driving_point=driving_point,
        force_full_scale=fsc.get(force_channel),
        response_full_scale=tuple(fsc[p] for p in points) if all(p in fsc for p in points) else None,
        source=source,
    )
