"""One MCAP file of a recording read chunk by chunk with the `mcap` library: every chunk's CRC is checked.

A chunk that fails its CRC, or cannot be parsed, is dropped and named with its time span and the messages it
held (from the file's index): it is never decoded into samples. A file with an intact summary section is read
through its chunk index, so damage in one chunk loses only that chunk; a file without one (cut short, its
writer killed) is read from the start up to the first record that cannot be read, and the rest is named.
"""

from __future__ import annotations

import heapq
import io
import zlib
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import BinaryIO

from mcap.data_stream import ReadDataStream
from mcap.exceptions import EndOfFile, McapError, RecordLengthLimitExceeded
from mcap.reader import SeekingReader
from mcap.records import Channel, Chunk, ChunkIndex, Message, MessageIndex, Schema
from mcap.stream_reader import StreamReader, breakup_chunk
from mcap.summary import Summary

from brake_bench.bag.damage import Damage

CHUNK_OPCODE = 0x06
MESSAGE_INDEX_OPCODE = 0x07
_RECORD_HEADER = 9  # opcode (1 byte) and record length (8 bytes)
_CRC_OFFSET = _RECORD_HEADER + 24  # after message start time, end time and uncompressed size (8 bytes each)


@dataclass(frozen=True)
class RawMessage:
    """One recorded message as CDR bytes: topic, type name, receive time [ns]."""

    topic: str
    msgtype: str
    timestamp_ns: int
    data: bytes


def _reason(exc: BaseException) -> str:
    return str(exc) or type(exc).__name__


class McapSplit:
    """Reads one MCAP file; damage found is appended to `damage` (and passed to `on_damage`) as it is met."""

    def __init__(self, path: Path, name: str, on_damage: Callable[[Damage], None] | None = None) -> None:
        self.path = path
        self.name = name
        self.damage: list[Damage] = []
        self.on_damage = on_damage
        self.summary: Summary | None = None
        self.channels: dict[int, tuple[str, str]] = {}
        """Channel id -> (topic, message type)."""
        self.start_ns: int | None = None
        self.end_ns: int | None = None
        self.end_hint_ns: int | None = None
        """Where the file should end [ns] (its listing, or the next split): the end of a gap when it is cut."""
        self.chunks_read = 0
        self.chunks_dropped = 0
        self.chunks_unchecked = 0
        self.messages_read = 0

    def _damaged(self, damage: Damage) -> None:
        self.damage.append(damage)
        if self.on_damage is not None:
            self.on_damage(damage)

    # ----------------------------------------------------------------- opening
    def open(self) -> None:
        """Read the summary section (channels, chunk index, time span); without one, scan the file for channels."""
        size = self.path.stat().st_size
        if size == 0:
            msg = 'empty file'
            raise McapError(msg)
        with self.path.open('rb') as f:
            self.summary = _summary(f, size)
            if self.summary is not None:
                for channel in self.summary.channels.values():
                    self._add_channel(channel, self.summary.schemas)
                stats = self.summary.statistics
                if stats is not None and stats.message_count:
                    self.start_ns, self.end_ns = stats.message_start_time, stats.message_end_time
                elif self.summary.chunk_indexes:
                    self.start_ns = min(c.message_start_time for c in self.summary.chunk_indexes)
                    self.end_ns = max(c.message_end_time for c in self.summary.chunk_indexes)
                return
            # No summary: the channels are defined inside the chunks (rosbags writes them there).
            for _ in self._linear(f, size, scan_only=True):
                pass

    def _add_channel(self, channel: Channel, schemas: dict[int, Schema]) -> None:
        schema = schemas.get(channel.schema_id)
        msgtype = schema.name if schema is not None else ''
        self.channels[channel.id] = (channel.topic, msgtype)

    # ----------------------------------------------------------------- reading
    def messages(self, topics: set[str] | None = None) -> Iterator[RawMessage]:
        """The file's intact messages in time order (of `topics` only, if given)."""
        size = self.path.stat().st_size
        with self.path.open('rb') as f:
            if self.summary is not None and self.summary.chunk_indexes:
                yield from self._indexed(f, size, topics)
            else:
                yield from self._linear(f, size, topics=topics)

    def _indexed(self, f: BinaryIO, size: int, topics: set[str] | None) -> Iterator[RawMessage]:
        assert self.summary is not None
        indexes = sorted(self.summary.chunk_indexes, key=lambda c: (c.message_start_time, c.chunk_start_offset))
        heap: list[tuple[int, int, RawMessage]] = []
        seq = 0
        pending = iter(enumerate(indexes))
        nxt = next(pending, None)
        while heap or nxt is not None:
            while nxt is not None and (not heap or nxt[1].message_start_time <= heap[0][0]):
                number, index = nxt
                for m in self._read_indexed_chunk(f, size, number, len(indexes), index, topics):
                    heapq.heappush(heap, (m.timestamp_ns, seq, m))
                    seq += 1
                nxt = next(pending, None)
            if heap:
                yield heapq.heappop(heap)[2]

    def _read_indexed_chunk(
        self, f: BinaryIO, size: int, number: int, count: int, index: ChunkIndex, topics: set[str] | None
    ) -> list[RawMessage]:
        try:
            if index.chunk_start_offset + index.chunk_length > size:
                msg = f'it ends at byte {index.chunk_start_offset + index.chunk_length}, past the end of the file'
                raise McapError(msg)
            f.seek(index.chunk_start_offset)
            blob = f.read(index.chunk_length)
            if blob[0] != CHUNK_OPCODE or int.from_bytes(blob[1:9], 'little') != index.chunk_length - _RECORD_HEADER:
                msg = 'no chunk record where the index puts it'
                raise McapError(msg)
            chunk = Chunk.read(ReadDataStream(io.BytesIO(blob[_RECORD_HEADER:])))
            if (chunk.message_start_time, chunk.message_end_time) != (index.message_start_time, index.message_end_time):
                msg = 'its header disagrees with the index'
                raise McapError(msg)
            out = self._chunk_messages(chunk, topics, self.summary.schemas if self.summary else {})
        except Exception as exc:  # any damage of one chunk loses that chunk only
            self.chunks_dropped += 1
            self._damaged(
                Damage(
                    self.name,
                    f'chunk {number + 1} of {count} (byte {index.chunk_start_offset}) dropped: {_reason(exc)}',
                    index.message_start_time,
                    index.message_end_time,
                    _indexed_message_count(f, index),
                )
            )
            return []
        return out

    def _chunk_messages(self, chunk: Chunk, topics: set[str] | None, schemas: dict[int, Schema]) -> list[RawMessage]:
        """The messages of one chunk, CRC checked first (a chunk without a CRC is counted unchecked)."""
        records = breakup_chunk(chunk, validate_crc=True)
        self.chunks_read += 1
        if chunk.uncompressed_crc == 0:
            self.chunks_unchecked += 1
        schemas = dict(schemas)
        out: list[RawMessage] = []
        unknown = 0
        for record in records:
            if isinstance(record, Schema):
                schemas[record.id] = record
            elif isinstance(record, Channel):
                self._add_channel(record, schemas)
            elif isinstance(record, Message):
                known = self.channels.get(record.channel_id)
                if known is None:
                    unknown += 1
                elif topics is None or known[0] in topics:
                    out.append(RawMessage(known[0], known[1], record.log_time, bytes(record.data)))
        if unknown:
            self._damaged(
                Damage(
                    self.name,
                    f'{unknown} messages of a chunk name a channel that is defined nowhere readable; dropped',
                    chunk.message_start_time,
                    chunk.message_end_time,
                    unknown,
                )
            )
        self.messages_read += len(out)
        out.sort(key=lambda m: m.timestamp_ns)
        return out

    def _linear(
        self, f: BinaryIO, size: int, topics: set[str] | None = None, *, scan_only: bool = False
    ) -> Iterator[RawMessage]:
        """Read records from the start; stop at the first that cannot be read and name the rest as lost."""
        f.seek(0)
        stream = StreamReader(f, emit_chunks=True, record_size_limit=size)
        last_ns: int | None = None
        schemas: dict[int, Schema] = {}
        records = stream.records
        number = 0
        while True:
            try:
                record = next(records)
            except StopIteration:
                return
            except Exception as exc:  # the file is cut or garbled here: nothing after it can be found
                offset = f.tell()
                where = (
                    f'cut short: the file ends at byte {size}, inside a record'
                    if offset >= size or isinstance(exc, EndOfFile | RecordLengthLimitExceeded)
                    else f'unreadable from byte {offset} of {size} ({_reason(exc)})'
                )
                if scan_only and number == 0 and not self.channels:
                    raise McapError(where) from exc  # nothing readable at all: the split cannot be opened
                if not scan_only:
                    self._damaged(
                        Damage(
                            self.name,
                            f'{where}: {number} chunks before it read, the rest of the file lost',
                            last_ns if last_ns is not None else self.start_ns,
                            self.end_hint_ns,
                        )
                    )
                return
            if isinstance(record, Schema):
                schemas[record.id] = record
            elif isinstance(record, Channel):
                self._add_channel(record, schemas)
            elif isinstance(record, Chunk):
                number += 1
                if scan_only:
                    self.start_ns = min(self.start_ns or record.message_start_time, record.message_start_time)
                    self.end_ns = max(self.end_ns or record.message_end_time, record.message_end_time)
                    try:
                        for inner in breakup_chunk(record, validate_crc=True):
                            if isinstance(inner, Schema):
                                schemas[inner.id] = inner
                            elif isinstance(inner, Channel):
                                self._add_channel(inner, schemas)
                    except Exception:  # named when the messages are read
                        pass
                    continue
                try:
                    messages = self._chunk_messages(record, topics, schemas)
                except Exception as exc:
                    self.chunks_dropped += 1
                    self._damaged(
                        Damage(
                            self.name,
                            f'chunk {number} dropped: {_reason(exc)}',
                            record.message_start_time,
                            record.message_end_time,
                        )
                    )
                    continue
                if messages:
                    last_ns = max(last_ns or 0, messages[-1].timestamp_ns)
                yield from messages
            elif isinstance(record, Message) and not scan_only:
                known = self.channels.get(record.channel_id)
                if known is not None and (topics is None or known[0] in topics):
                    self.messages_read += 1
                    last_ns = max(last_ns or 0, record.log_time)
                    yield RawMessage(known[0], known[1], record.log_time, bytes(record.data))


def _summary(f: BinaryIO, size: int) -> Summary | None:
    """The file's summary section, or None when it has none or it cannot be read (the file is then scanned)."""
    try:
        f.seek(0)
        summary = SeekingReader(f, record_size_limit=size).get_summary()
    except Exception:
        return None
    return summary


def _indexed_message_count(f: BinaryIO, index: ChunkIndex) -> int:
    """How many messages the message index records after a chunk list for it (0 when they cannot be read)."""
    total = 0
    try:
        for offset in index.message_index_offsets.values():
            f.seek(offset)
            head = f.read(_RECORD_HEADER)
            if len(head) < _RECORD_HEADER or head[0] != MESSAGE_INDEX_OPCODE:
                return 0
            record = MessageIndex.read(ReadDataStream(io.BytesIO(f.read(int.from_bytes(head[1:], 'little')))))
            total += len(record.records)
    except Exception:
        return 0
    return total


def seal_chunk_crcs(path: Path) -> int:
    """Write the CRC of every uncompressed chunk into an MCAP file whose writer left it 0 (rosbags does).

    Readers then catch a chunk whose bytes changed on disk. Returns how many chunks were sealed.
    """
    sealed = 0
    with path.open('r+b') as f:
        summary = SeekingReader(f).get_summary()
        if summary is None:
            return 0
        for index in summary.chunk_indexes:
            f.seek(index.chunk_start_offset)
            blob = f.read(index.chunk_length)
            chunk = Chunk.read(ReadDataStream(io.BytesIO(blob[_RECORD_HEADER:])))
            if chunk.compression or chunk.uncompressed_crc:
                continue
            f.seek(index.chunk_start_offset + _CRC_OFFSET)
            f.write(zlib.crc32(chunk.data).to_bytes(4, 'little'))
            sealed += 1
    return sealed
