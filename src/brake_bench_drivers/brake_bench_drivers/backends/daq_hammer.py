"""Simulated impact-hammer test through the DAQ: a force channel and response channels of a brake's modes.

The test is described by a YAML file (format brake-bench-hammer-test): the brake model file, the component
(disc, pad, caliper, carrier, or the clamped assembly at a pressure), the response points, the hits. The time
data is the modal synthesis of modal_analysis.sim (exact convolution of the force with the modes' accelerance,
noise on every channel, a double hit and an overload among the hits), scaled so that the hammer's normal hits
peak at half the force channel's full scale and the overload reaches it. DAQ column 0 is the force, columns
1.. the points in the file's order; each is turned into volts through its channel's calibration and clipped at
the DAQ input range, as a real DAQ records them.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from brake_bench_drivers.backends.daq import wait_until_due
from brake_bench_drivers.calibration import ChannelCalibration
from brake_bench_drivers.daq import DaqBlock
from brake_bench_drivers.errors import DriverError

HAMMER_FORMAT = 'brake-bench-hammer-test'
COMPONENTS = ('disc', 'pad', 'caliper', 'carrier', 'assembly')


@dataclass(frozen=True)
class HammerTest:
    """A simulated hammer test: which brake and component, which points, how many hits and which go wrong."""

    model: str = ''  # brake model file ('' = the thesis brake); relative paths from the test file's folder
    component: str = 'pad'
    pressure_bar: float = 2.0  # assembly test only: the clamping pressure [bar]
    points: tuple[str, ...] = ()  # response points in DAQ column order 1.. (() = every point of the component)
    hits: int = 8
    hit_interval_s: float = 1.0  # time from one hit to the next [s]
    lead_in_s: float = 1.0  # noise before the first hit [s]
    double_hit: int | None = 2  # index of the hit with a second impact (None: none)
    overload: int | None = 5  # index of the hit struck 3x too hard (None: none)
    noise: float = 3e-4  # noise standard deviation relative to each channel's peak
    seed: int = 1

    @classmethod
    def load(cls, path: Path) -> HammerTest:
        """Read a hammer test file; DriverError names the file, the field and the value."""
        try:
            data = yaml.safe_load(path.read_text())
        except (OSError, UnicodeDecodeError, yaml.YAMLError) as exc:
            msg = f'hammer test {path}: cannot read ({exc.__class__.__name__}: {exc})'
            raise DriverError(msg) from exc
        if not isinstance(data, Mapping) or data.get('format') != HAMMER_FORMAT:
            msg = f'hammer test {path}: format must be {HAMMER_FORMAT!r}'
            raise DriverError(msg)
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(data) - known - {'format', 'version'})
        if unknown:
            msg = f'hammer test {path}: unknown fields {unknown} (known: {sorted(known)})'
            raise DriverError(msg)
        values: dict[str, Any] = {k: v for k, v in data.items() if k in known}
        try:
            if 'points' in values:
                values['points'] = tuple(str(p) for p in values['points'])
            test = cls(**values)
            counts = (int(test.hits), float(test.hit_interval_s), float(test.lead_in_s), float(test.noise))
        except (TypeError, ValueError) as exc:
            msg = f'hammer test {path}: {exc}'
            raise DriverError(msg) from exc
        if test.component not in COMPONENTS:
            msg = f'hammer test {path}: component = {test.component!r} is not one of {", ".join(COMPONENTS)}'
            raise DriverError(msg)
        hits, interval, lead_in, noise = counts
        for name, value, ok in (
            ('hits', hits, hits >= 1),
            ('hit_interval_s', interval, math.isfinite(interval) and interval > 0.05),
            ('lead_in_s', lead_in, math.isfinite(lead_in) and lead_in >= 0.0),
            ('noise', noise, math.isfinite(noise) and noise >= 0.0),
        ):
            if not ok:
                msg = f'hammer test {path}: {name} = {value!r} is out of range'
                raise DriverError(msg)
        if test.model and not Path(test.model).is_absolute():
            test = HammerTest(**{**values, 'model': str(path.parent / test.model)})
        return test


def synthesize(test: HammerTest, sample_rate_hz: float) -> tuple[np.ndarray, tuple[str, ...], float]:
    """Force and responses (1 + points, n) in N and m/s^2, the points, and the force's clip level [N]."""
    from cea_predictor.hammer_campaign import assembly_system, component_system
    from cea_predictor.model import BrakeModel
    from modal_analysis.sim import HammerSettings, hammer_test

    try:
        model = BrakeModel.load(test.model or None)
    except Exception as exc:  # the model's own error names the file and field
        msg = f'hammer test model {test.model or "(thesis)"}: {exc}'
        raise DriverError(msg) from exc
    if test.component == 'assembly':
        system = assembly_system(model, test.pressure_bar)
    else:
        system = component_system(model.params, test.component)
    points = test.points or system.points
    missing = [p for p in points if p not in system.points]
    if missing:
        msg = f'hammer test: points {missing} are not points of the {test.component} test {list(system.points)}'
        raise DriverError(msg)
    settings = HammerSettings(
        sample_rate_hz=sample_rate_hz,
        record_s=test.hit_interval_s,
        hits=test.hits,
        noise=test.noise,
        double_hit=test.double_hit,
        overload=test.overload,
        seed=test.seed,
    )
    rec = hammer_test(system, settings, name=test.component)
    rows = [system.points.index(p) for p in points]
    force = np.concatenate([t.force for t in rec.takes])
    responses = np.concatenate([t.responses[rows] for t in rec.takes], axis=1)
    rng = np.random.default_rng(test.seed + 1)
    lead = round(test.lead_in_s * sample_rate_hz)
    quiet = (
        rng.normal(0.0, 1.0, (1 + len(rows), lead))
        * (test.noise * np.abs(np.vstack([force, responses])).max(axis=1))[:, None]
    )
    data = np.concatenate([quiet, np.vstack([force, responses])], axis=1)
    assert rec.force_full_scale is not None  # hammer_test always sets it
    return data, tuple(points), float(rec.force_full_scale)


class SimHammerBackend:
    """Delivers a simulated hammer test as DAQ blocks (volts), paced at real time or as fast as possible."""

    def __init__(
        self,
        path: str,
        sample_rate_hz: float,
        n_channels: int,
        chunk_samples: int,
        calibrations: Sequence[ChannelCalibration],
        realtime: bool = True,
    ) -> None:
        """Configure; the test is read and synthesised at start()."""
        self.path = Path(path)
        self.sample_rate_hz = float(sample_rate_hz)
        self.n_channels = n_channels
        self.chunk_samples = chunk_samples
        self.calibrations = tuple(calibrations)
        self.realtime = realtime
        self._volts = np.empty((0, n_channels))
        self._index = 0
        self._t0_wall = 0.0
        self._done = False

    def start(self) -> None:
        """Read the test file, synthesise the hits and convert them to volts through each channel's calibration."""
        if not self.path.name:
            msg = 'backend = hammer needs replay_path: the hammer test file (format brake-bench-hammer-test)'
            raise DriverError(msg)
        test = HammerTest.load(self.path)
        data, points, force_clip_n = synthesize(test, self.sample_rate_hz)
        if len(self.calibrations) != data.shape[0]:
            msg = (
                f'hammer test {self.path}: the DAQ has {len(self.calibrations)} channels, the test needs '
                f'{data.shape[0]} (the force and the points {list(points)})'
            )
            raise DriverError(msg)
        force_cal = self.calibrations[0]
        if force_cal.unit != 'N':
            msg = f'hammer test: DAQ channel 0 {force_cal.channel!r} must be the force in N, not {force_cal.unit!r}'
            raise DriverError(msg)
        gain = force_cal.full_scale / force_clip_n  # the overload's clip level is the force channel's range
        volts = np.empty((data.shape[1], self.n_channels))
        volts[:] = 0.0
        for k, cal in enumerate(self.calibrations):
            volts[:, k] = np.clip(cal.to_volts(gain * data[k]), -cal.input_range_v, cal.input_range_v)
        self._volts = volts
        self._index = 0
        self._t0_wall = time.monotonic()

    def read(self, timeout_s: float) -> DaqBlock | None:
        """The next block; None when the test has played out (then `finished`)."""
        if self._index >= self._volts.shape[0]:
            self._done = True
            return None
        if self.realtime and not wait_until_due(
            self._t0_wall, self._index, self.chunk_samples, self.sample_rate_hz, timeout_s
        ):
            return None
        block = self._volts[self._index : self._index + self.chunk_samples]
        out = DaqBlock(self._index, self._index / self.sample_rate_hz, self.sample_rate_hz, block)
        self._index += block.shape[0]
        return out

    def close(self) -> None:
        """Nothing to release."""
        self._done = True

    @property
    def finished(self) -> bool:
        """True once every hit has been delivered."""
        return self._done
