"""One EMA from input files to modes: read, estimate FRFs (time data), join points, identify modes."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from modal_analysis import uff, wav
from modal_analysis.errors import EmaError
from modal_analysis.frf import FrfSettings, estimate
from modal_analysis.poles import ModalResult, StabilitySettings, identify
from modal_analysis.records import FrfSet, HammerRecording

SUFFIXES = {'.uff': 'uff', '.unv': 'uff', '.wav': 'audio', '.flac': 'audio', '.csv': 'csv'}


def read_input(path: Path) -> HammerRecording | FrfSet:
    """Read one input file by its suffix (UFF/UNV 58, WAV/FLAC with role file, CSV)."""
    kind = SUFFIXES.get(path.suffix.lower())
    if not path.is_file():
        msg = f'{path}: no such file'
        raise EmaError(msg)
    if kind == 'uff':
        return uff.read(path)
    if kind == 'audio':
        return wav.read_audio(path)
    if kind == 'csv':
        return wav.read_csv(path)
    msg = f'{path}: unknown input type {path.suffix!r} (expected {", ".join(sorted(SUFFIXES))})'
    raise EmaError(msg)


def join(sets: Sequence[FrfSet]) -> FrfSet:
    """FRF sets of one driving point (e.g. roving accelerometers in several files) as one set."""
    first = sets[0]
    for s in sets[1:]:
        if s.frequency_hz.shape != first.frequency_hz.shape or not np.allclose(s.frequency_hz, first.frequency_hz):
            msg = f'{s.source}: frequency axis differs from {first.source}'
            raise EmaError(msg)
        if s.driving_point != first.driving_point:
            msg = f'{s.source}: driving point {s.driving_point} differs from {first.driving_point} in {first.source}'
            raise EmaError(msg)
    if len(sets) == 1:
        return first
    coh = [s.coherence for s in sets if s.coherence is not None]
    return FrfSet(
        frequency_hz=first.frequency_hz,
        frf=np.concatenate([s.frf for s in sets]),
        points=tuple(p for s in sets for p in s.points),
        driving_point=first.driving_point,
        coherence=np.concatenate(coh) if len(coh) == len(sets) else None,
        estimator=first.estimator,
        hits_used=tuple(h for s in sets for h in s.hits_used),
        rejected=tuple(r for s in sets for r in s.rejected),
        window_decay_per_s=first.window_decay_per_s,
        source=', '.join(s.source for s in sets),
    )


@dataclass(frozen=True)
class Analysis:
    """What `ema analyze` computes: the FRFs and the modes identified in them."""

    frfs: FrfSet
    modal: ModalResult


def analyze(
    inputs: Sequence[Path | HammerRecording | FrfSet],
    frf_settings: FrfSettings | None = None,
    stability: StabilitySettings | None = None,
) -> Analysis:
    """Read every input (a file, or data already read), estimate FRFs from time data, join them, identify modes."""
    if not inputs:
        msg = 'no input file given'
        raise EmaError(msg)
    sets = []
    for p in inputs:
        data = p if isinstance(p, HammerRecording | FrfSet) else read_input(Path(p))
        sets.append(estimate(data, frf_settings) if isinstance(data, HammerRecording) else data)
    frfs = join(sets)
    return Analysis(frfs, identify(frfs, stability))
