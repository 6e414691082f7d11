"""Hardware faults the simulated bench can stage at given plant times, for tests of the drivers' diagnostics."""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

from brake_bench_drivers.errors import DriverError


class FaultKind(StrEnum):
    """A fault of the bench hardware, as the drivers would see it."""

    UNKNOWN_FRAME = 'unknown_frame'  # a frame id the DBC does not define
    MALFORMED_FRAME = 'malformed_frame'  # a pressure frame with too few data bytes
    PRESSURE_OUT_OF_RANGE = 'pressure_out_of_range'  # a pressure frame carrying 20 bar (> 16 bar gauge range)
    MUTE_TEMPERATURE = 'mute_temperature'  # the IR thermometer stops sending (stale input)
    DROP_CAN_FRAME = 'drop_can_frame'  # one speed frame lost on the bus (counter jump)
    NAN_AUDIO = 'nan_audio'  # NaN samples in one audio block
    CLIP_AUDIO = 'clip_audio'  # the microphone channel saturates the DAQ range in one block
    DROP_CHUNK = 'drop_chunk'  # one DAQ block lost (sample index jumps)


@dataclass(frozen=True)
class StagedFault:
    """A fault that happens once, at a plant time [s]."""

    kind: FaultKind
    time_s: float


def parse_faults(specs: list[str]) -> list[StagedFault]:
    """Parse 'kind@time_s' entries; raise DriverError naming the entry when malformed."""
    faults = []
    for spec in specs:
        if not spec:
            continue
        name, sep, when = spec.partition('@')
        try:
            kind = FaultKind(name.strip())
        except ValueError as exc:
            msg = f'fault {spec!r}: unknown kind {name!r} (known: {", ".join(k.value for k in FaultKind)})'
            raise DriverError(msg) from exc
        try:
            time_s = float(when) if sep else 0.0
        except ValueError as exc:
            msg = f'fault {spec!r}: time {when!r} is not a number of seconds'
            raise DriverError(msg) from exc
        faults.append(StagedFault(kind, time_s))
    return sorted(faults, key=lambda f: f.time_s)
