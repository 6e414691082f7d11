"""Reading bench recordings split by split: one MCAP, a bag folder, or a recording folder of split bags.

Each split (one MCAP file) is opened and read on its own, so a split that cannot be opened or indexed is named
with its time span as a gap and the others are read. Splits are found from the MCAP files themselves; the
bag's metadata.yaml and the recorder's recording.yaml only add what they list (a split listed but missing
is named), so a split whose metadata.yaml is gone is still read. Either layout is read: one bag folder per
split, or one bag folder whose metadata.yaml lists every split file.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from brake_bench.bag.damage import Damage
from brake_bench.bag.mcap_split import McapSplit, RawMessage
from brake_bench.errors import BenchError
from brake_bench_ros.message_types import bench_typestore

METADATA = 'metadata.yaml'
RECORDING_INDEX = 'recording.yaml'


@dataclass(frozen=True)
class BagMessage:
    """One recorded message: topic, type name, receive time [ns] and the deserialized message."""

    topic: str
    msgtype: str
    timestamp_ns: int
    msg: Any


@dataclass
class SplitFile:
    """One split of a recording: its MCAP file and the time span [ns] its listing gives (None when unlisted)."""

    path: Path
    name: str
    """Path relative to the recording, as the user sees it in messages."""
    listed_start_ns: int | None = None
    listed_end_ns: int | None = None
    has_metadata: bool = False


@dataclass
class SplitListing:
    """What the recording's folder holds: the split files, and what its listings name that is not there."""

    splits: list[SplitFile] = field(default_factory=list)
    damage: list[Damage] = field(default_factory=list)


def bag_paths(path: Path) -> list[Path]:
    """The bag folders of a recording that have a metadata.yaml (or the path itself if it is one MCAP file).

    A recording in rosbag2's split layout is one bag (its metadata.yaml lists every split file); the earlier
    layout (a bag per `split_NNNNN/` folder) is the bags below. Hidden folders (a split being written) are no bags.
    """
    if (path / METADATA).is_file() or path.suffix in {'.mcap', '.db3'}:
        return [path]
    if path.is_dir():
        found = sorted(
            p.parent
            for p in path.rglob(METADATA)
            if not any(part.startswith('.') for part in p.relative_to(path).parts)
        )
        if found:
            return found
    msg = f'{path}: not a rosbag2 recording (no metadata.yaml in it or below it)'
    raise BenchError(msg)


def _rel(path: Path, root: Path) -> str:
    try:
        return str(path.relative_to(root)) or path.name
    except ValueError:
        return str(path)


def _yaml(path: Path) -> Any:
    return yaml.safe_load(path.read_bytes().decode('utf-8'))


def list_splits(path: Path) -> SplitListing:
    """The split files of a recording with their listed spans; listed files that are missing become damage."""
    if path.is_file():
        if path.suffix != '.mcap':
            msg = f'{path}: not an MCAP file nor a recording folder'
            raise BenchError(msg)
        return SplitListing([SplitFile(path, path.name)])
    if not path.is_dir():
        msg = f'{path}: no such recording (file or folder)'
        raise BenchError(msg)
    root = path
    listing = SplitListing()
    by_path: dict[Path, SplitFile] = {}
    for mcap in sorted(root.rglob('*.mcap')):
        by_path[mcap.resolve()] = SplitFile(mcap, _rel(mcap, root), has_metadata=(mcap.parent / METADATA).is_file())
    if not by_path and not any(root.rglob(METADATA)) and not (root / RECORDING_INDEX).is_file():
        msg = f'{path}: not a rosbag2 recording (no .mcap file nor metadata.yaml in it or below it)'
        raise BenchError(msg)
    listed: dict[Path, tuple[int | None, int | None]] = {}
    for meta in sorted(root.rglob(METADATA)):
        try:
            info = _yaml(meta)['rosbag2_bagfile_information']
            files = info.get('files') or [{'path': p} for p in info.get('relative_file_paths', [])]
            for entry in files:
                start = entry.get('starting_time', {}).get('nanoseconds_since_epoch')
                duration = entry.get('duration', {}).get('nanoseconds')
                end = start + duration if start is not None and duration is not None else None
                listed[(meta.parent / entry['path']).resolve()] = (start, end)
        except Exception as exc:  # a damaged metadata.yaml: its split is read from the MCAP itself
            listing.damage.append(
                Damage(_rel(meta, root), f'unreadable ({exc}); its split is read from the MCAP itself', lost=False)
            )
    index = root / RECORDING_INDEX
    if index.is_file():
        try:
            for s in _yaml(index).get('splits', []):
                folder = (root / s['path']).resolve()
                files = [p for p in by_path if folder in (p.parent, p)]
                span = (s.get('first_ns'), s.get('last_ns'))
                for p in files or [folder]:
                    listed.setdefault(p, span)
                    if listed[p] == (None, None):
                        listed[p] = span
        except Exception as exc:
            listing.damage.append(Damage(RECORDING_INDEX, f'unreadable ({exc}); the splits are found by their files'))
    for p, (start, end) in listed.items():
        if p in by_path:
            by_path[p].listed_start_ns, by_path[p].listed_end_ns = start, end
        else:
            listing.damage.append(Damage(_rel(p, root.resolve()), 'missing: listed, but no such file', start, end))
    listing.splits = sorted(by_path.values(), key=lambda s: s.name)
    for split in listing.splits:
        if not split.has_metadata:
            listing.damage.append(Damage(split.name, f'no {METADATA} beside it: read from the MCAP itself', lost=False))
    return listing


class RecordingReader:
    """A recording read split by split; `damage` names every split or chunk that could not be read."""

    def __init__(self, path: Path, on_damage: Callable[[Damage], None] | None = None) -> None:
        self.path = path
        self.on_damage = on_damage
        self.damage: list[Damage] = []
        self.store = bench_typestore()
        listing = list_splits(path)
        for d in listing.damage:
            self.note_damage(d)
        self.splits: list[McapSplit] = []
        self._files: dict[int, SplitFile] = {}
        for f in listing.splits:
            split = McapSplit(f.path, f.name, on_damage=self.note_damage)
            try:
                split.open()
            except Exception as exc:
                what = f'cannot be opened ({exc}); skipped'
                self.note_damage(Damage(f.name, what, f.listed_start_ns, f.listed_end_ns))
                continue
            if split.start_ns is None:
                split.start_ns = f.listed_start_ns
            self._files[id(split)] = f
            self.splits.append(split)
        self.splits.sort(key=lambda s: (s.start_ns if s.start_ns is not None else 2**63, s.name))
        for i, split in enumerate(self.splits):
            # A split cut short loses from its last readable message to its end: listed, or the next split's start.
            following = self.splits[i + 1].start_ns if i + 1 < len(self.splits) else None
            split.end_hint_ns = self._files[id(split)].listed_end_ns or following
        if not self.splits:
            lines = (
                f'{len(self.damage)} damaged part(s), each named above'
                if self.on_damage is not None and self.damage
                else '; '.join(d.line() for d in self.damage) or 'no split found'
            )
            msg = f'{path}: no readable split in this recording ({lines})'
            raise BenchError(msg)

    def note_damage(self, damage: Damage) -> None:
        """Add a damage (also one that a user of the messages found) and pass it to on_damage."""
        self.damage.append(damage)
        if self.on_damage is not None:
            self.on_damage(damage)

    @property
    def topics(self) -> dict[str, str]:
        """Topic -> message type over all readable splits."""
        return {topic: msgtype for s in self.splits for topic, msgtype in s.channels.values()}

    @property
    def start_ns(self) -> int:
        """Receive time of the first message [ns]."""
        return min((s.start_ns for s in self.splits if s.start_ns is not None), default=0)

    @property
    def end_ns(self) -> int:
        """Receive time of the last message [ns]."""
        return max((s.end_ns for s in self.splits if s.end_ns is not None), default=0)

    @property
    def chunks_dropped(self) -> int:
        """Chunks that failed their CRC or could not be parsed."""
        return sum(s.chunks_dropped for s in self.splits)

    @property
    def chunks_unchecked(self) -> int:
        """Chunks read that carry no CRC (written before CRCs were sealed, or by a writer killed mid-split)."""
        return sum(s.chunks_unchecked for s in self.splits)

    @property
    def gap_s(self) -> float:
        """Seconds of bench time lost to damage (where the span is known)."""
        return sum(d.span_s for d in self.damage)

    @property
    def messages_lost(self) -> int:
        """Messages known lost (from the files' indexes)."""
        return sum(d.messages_lost for d in self.damage)

    def messages(self, topics: Iterable[str] | None = None) -> Iterator[RawMessage]:
        """The intact messages in time order, split after split; damage is named as it is met."""
        wanted = set(topics) if topics is not None else None
        for split in self.splits:
            yield from split.messages(wanted)

    def deserialize(self, message: RawMessage) -> Any:
        """The message decoded with the bench typestore."""
        return self.store.deserialize_cdr(message.data, message.msgtype)


def topics_in(path: Path) -> dict[str, str]:
    """Topic -> message type of a recording."""
    return RecordingReader(path).topics


def read_messages(path: Path, topics: Iterable[str] | None = None) -> Iterator[BagMessage]:
    """Messages of a recording in time order, optionally only those of some topics (damaged parts skipped)."""
    reader = RecordingReader(path)
    for m in reader.messages(topics):
        yield BagMessage(m.topic, m.msgtype, m.timestamp_ns, reader.deserialize(m))
