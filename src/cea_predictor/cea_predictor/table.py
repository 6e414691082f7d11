"""CEA tables: modes over a grid of pressure, speed, mu and temperature; file format, sweep and lookup.

File format (version 1): one NumPy .npz archive holding
  meta               JSON text: format 'brake-bench-cea-table', version, created_utc, source ('engine' or
                     'abaqus'), git_revision, pad_set, slot, effects, model (path, sha256, parameters),
                     unstable_tolerance_per_s, axes (names and units, in array order)
  pressure_bar, speed_rpm, mu, disc_temperature_c     the grid axes, 1-D, strictly increasing
  frequency_hz, real_part_per_s, damping_ratio, disc_participation
                     float64 arrays of shape (P, S, U, T, M): mode m (by rising frequency) at each grid point,
                     NaN where a point has fewer than M modes
  label_index        int16 (P, S, U, T, M) into labels, -1 where there is no mode
  labels             the label strings
Lookups interpolate each mode slot multilinearly inside the grid cell of the query; a query outside the grid is
flagged and answered with no modes, never extrapolated.
"""

from __future__ import annotations

import bisect
import datetime as dt
import functools
import hashlib
import io
import itertools
import json
import math
import subprocess
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from cea_predictor.conditions import OperatingConditions
from cea_predictor.engine import UNSTABLE_TOLERANCE_PER_S, CeaResult, Mode, default_model, solve_many
from cea_predictor.errors import CeaError
from cea_predictor.model import BrakeModel

TABLE_FORMAT = 'brake-bench-cea-table'
TABLE_VERSION = 1
AXES: tuple[tuple[str, str], ...] = (
    ('pressure_bar', 'bar'),
    ('speed_rpm', 'rpm'),
    ('mu', '1'),
    ('disc_temperature_c', 'degC'),
)
FIELDS = ('frequency_hz', 'real_part_per_s', 'damping_ratio', 'disc_participation')
SWEEP_CHUNK = 64
"""Points per stacked solve of a sweep (and per task when a batch runs it)."""
GRID_TOLERANCE = 1e-9  # relative slack at the grid edges (a query on the last grid line is inside)


@dataclass(frozen=True)
class Prediction:
    """A table lookup: the query, how far it lies from the grid, and the (interpolated) modes."""

    pressure_bar: float
    speed_rpm: float
    mu: float
    disc_temperature_c: float
    table_id: str
    grid_distance: float  # Euclidean distance to the nearest grid point, in grid steps per axis
    outside_grid: bool  # True: the query lies outside the table; modes are empty
    modes: tuple[Mode, ...]

    @property
    def unstable(self) -> tuple[Mode, ...]:
        """Interpolated modes whose real part exceeds the engine's tolerance."""
        return tuple(m for m in self.modes if m.real_part_per_s > UNSTABLE_TOLERANCE_PER_S)


def git_revision(cwd: Path | None = None) -> str:
    """The repository's git revision (with '+dirty' when the work tree differs), or 'unknown'."""
    cwd = cwd or Path(__file__).resolve().parent
    try:
        rev = subprocess.run(
            ['git', 'rev-parse', 'HEAD'], cwd=cwd, capture_output=True, text=True, check=True, timeout=5
        ).stdout.strip()
        dirty = subprocess.run(
            ['git', 'status', '--porcelain', '--untracked-files=no', '--', '.'],
            cwd=cwd,
            capture_output=True,
            text=True,
            check=True,
            timeout=5,
        ).stdout.strip()
        return rev + ('+dirty' if dirty else '')
    except (OSError, subprocess.SubprocessError):
        return 'unknown'


class CeaTable:
    """Modes on a grid of operating points, with the metadata that says where they came from."""

    def __init__(
        self,
        axes: Mapping[str, Sequence[float]],
        data: Mapping[str, np.ndarray],
        labels: Sequence[str],
        meta: Mapping[str, Any],
        table_id: str = '',
    ) -> None:
        self.axes = {name: np.asarray(axes[name], dtype=float) for name, _ in AXES}
        for name, values in self.axes.items():
            if values.ndim != 1 or values.size == 0 or not np.all(np.isfinite(values)):
                msg = f'table axis {name} must be a non-empty finite 1-D array'
                raise CeaError(msg)
            if np.any(np.diff(values) <= 0):
                msg = f'table axis {name} must be strictly increasing, got {values.tolist()}'
                raise CeaError(msg)
        shape = tuple(v.size for v in self.axes.values())
        self.data = {f: np.asarray(data[f], dtype=float) for f in FIELDS}
        self.label_index = np.asarray(data['label_index'], dtype=np.int16)
        for f, arr in [*self.data.items(), ('label_index', self.label_index)]:
            if arr.shape[:4] != shape:
                msg = f'table array {f} has shape {arr.shape}, expected {shape} + (modes,)'
                raise CeaError(msg)
        self.labels = tuple(labels)
        self.meta = dict(meta)
        self.table_id = table_id or f'memory#{self.content_hash()[:12]}'
        self._axis_lists = {name: [float(v) for v in values] for name, values in self.axes.items()}
        self._stacked = np.stack([self.data[f] for f in FIELDS], axis=-1)  # (P, S, U, T, M, fields) for lookups

    @property
    def shape(self) -> tuple[int, ...]:
        """(P, S, U, T, M)."""
        return self.data['frequency_hz'].shape

    def content_hash(self) -> str:
        """SHA-256 over axes and mode arrays (identifies the table's numbers)."""
        h = hashlib.sha256()
        for v in self.axes.values():
            h.update(v.tobytes())
        for f in FIELDS:
            h.update(np.ascontiguousarray(self.data[f]).tobytes())
        h.update(self.label_index.tobytes())
        return h.hexdigest()

    # ------------------------------------------------------------------ file format
    def save(self, path: str | Path) -> Path:
        """Write the table (format above); returns the path."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        meta = {
            **self.meta,
            'format': TABLE_FORMAT,
            'version': TABLE_VERSION,
            'axes': [{'name': n, 'unit': u} for n, u in AXES],
        }
        buf = io.BytesIO()
        np.savez_compressed(
            buf,
            meta=np.array(json.dumps(meta, sort_keys=True)),
            labels=np.array(self.labels),
            label_index=self.label_index,
            **self.axes,
            **self.data,
        )
        path.write_bytes(buf.getvalue())
        self.table_id = f'{path.name}#{self.content_hash()[:12]}'
        return path

    @classmethod
    def load(cls, path: str | Path) -> CeaTable:
        """Read a table file, checking its format and version."""
        path = Path(path)
        try:
            with np.load(path, allow_pickle=False) as z:
                meta = json.loads(str(z['meta']))
                arrays = {k: z[k] for k in z.files}
        except (OSError, ValueError, KeyError) as exc:
            msg = f'cannot read CEA table {path}: {exc}'
            raise CeaError(msg) from exc
        if meta.get('format') != TABLE_FORMAT:
            msg = f'{path} is not a CEA table (format {meta.get("format")!r})'
            raise CeaError(msg)
        if meta.get('version') != TABLE_VERSION:
            msg = f'{path}: table version {meta.get("version")} is not supported (this reader: {TABLE_VERSION})'
            raise CeaError(msg)
        missing = [k for k in (*[n for n, _ in AXES], *FIELDS, 'label_index', 'labels') if k not in arrays]
        if missing:
            msg = f'{path}: table lacks arrays {missing}'
            raise CeaError(msg)
        table = cls({n: arrays[n] for n, _ in AXES}, arrays, [str(s) for s in arrays['labels']], meta)
        table.table_id = f'{path.name}#{table.content_hash()[:12]}'
        return table

    # ------------------------------------------------------------------ lookup
    def grid_point(self, index: tuple[int, int, int, int]) -> tuple[Mode, ...]:
        """The modes stored at one grid point (by axis indices)."""
        return self._modes_from(tuple(self.data[f][index] for f in FIELDS), self.label_index[index])

    def _modes_from(self, fields: tuple[np.ndarray, ...], labels: np.ndarray) -> tuple[Mode, ...]:
        freq, real, damp, disc = fields
        ok = np.isfinite(freq) & (labels >= 0)
        return tuple(
            Mode(float(f), float(r), float(d), self.labels[int(lab)], float(p))
            for f, r, d, p, lab in zip(freq[ok], real[ok], damp[ok], disc[ok], labels[ok], strict=True)
        )

    def lookup(
        self,
        pressure_bar: float,
        speed_rpm: float,
        disc_temperature_c: float,
        mu: float | None = None,
        unstable_only: bool = False,
    ) -> Prediction:
        """Interpolate the modes at a query (mu None/NaN = the table's default mu).

        With unstable_only the prediction's modes are only the unstable ones (faster: the live node's path).

        Raises:
            CeaError: a value is NaN/inf (names the field).
        """
        default_mu = float(self.meta.get('default_mu', self.axes['mu'][0] if self.axes['mu'].size == 1 else 0.4))
        if mu is None or (isinstance(mu, float) and math.isnan(mu)):
            mu = default_mu
        query = {
            'pressure_bar': pressure_bar,
            'speed_rpm': speed_rpm,
            'mu': mu,
            'disc_temperature_c': disc_temperature_c,
        }
        for name, value in query.items():
            if not isinstance(value, int | float) or not math.isfinite(value):
                msg = f'{name} must be a finite number, got {value!r}'
                raise CeaError(msg)
        lows, weights, dist2, outside = [], [], 0.0, False
        for name, _ in AXES:
            axis = self._axis_lists[name]
            q = float(query[name])
            n = len(axis)
            tol = GRID_TOLERANCE * max(abs(axis[-1] - axis[0]), 1.0)
            if q < axis[0] - tol or q > axis[-1] + tol:
                outside = True
            if n == 1:
                dist2 += 0.0 if abs(q - axis[0]) <= tol else math.inf
                lows.append(0)
                weights.append(0.0)
                continue
            i = min(max(bisect.bisect_right(axis, q) - 1, 0), n - 2)
            step = axis[i + 1] - axis[i]
            t = (q - axis[i]) / step
            near = min(abs(t), abs(t - 1.0))  # distance to the nearer node of the cell, in this cell's steps
            if q < axis[0] or q > axis[-1]:
                near = (axis[0] - q) / (axis[1] - axis[0]) if q < axis[0] else (q - axis[-1]) / (axis[-1] - axis[-2])
            dist2 += near * near
            lows.append(i)
            weights.append(min(max(t, 0.0), 1.0))
        pred = dict(
            pressure_bar=float(pressure_bar),
            speed_rpm=float(speed_rpm),
            mu=float(mu),
            disc_temperature_c=float(disc_temperature_c),
            table_id=self.table_id,
            grid_distance=math.sqrt(dist2),
            outside_grid=outside,
        )
        if outside:
            return Prediction(**pred, modes=())
        # Multilinear interpolation over the 2^d corners of the cell (singleton axes contribute one corner).
        sizes = [self.axes[n].size for n, _ in AXES]
        corners = np.array(list(itertools.product(*[(0, 1) if s > 1 else (0,) for s in sizes])))
        w_axis = np.array(weights)
        w = np.prod(np.where(corners == 1, w_axis, 1.0 - w_axis), axis=1)
        idx = tuple((np.asarray(lows)[None, :] + corners).T)
        values = self._stacked[idx]  # (corners, modes, fields)
        valid = np.all(np.isfinite(values[w > 0][:, :, :3]), axis=(0, 2))  # disc share may be NaN (Abaqus)
        acc = np.einsum('c,cmf->fm', w, np.nan_to_num(values))
        acc[3] = np.where(np.all(np.isfinite(values[w > 0][:, :, 3]), axis=0), acc[3], np.nan)
        best = tuple(int(i[np.argmax(w)]) for i in idx)
        labels = np.where(valid, self.label_index[best], -1)
        if unstable_only:
            labels = np.where(acc[1] > UNSTABLE_TOLERANCE_PER_S, labels, -1)
        return Prediction(**pred, modes=self._modes_from(tuple(acc), labels))


def table_from_results(
    results: Sequence[CeaResult], axes: Mapping[str, Sequence[float]], meta: Mapping[str, Any]
) -> CeaTable:
    """Pack results laid out in C order over the axes (pressure, speed, mu, temperature) into a table."""
    shape = tuple(len(axes[n]) for n, _ in AXES)
    if len(results) != math.prod(shape):
        msg = f'{len(results)} results do not fill a grid of shape {shape}'
        raise CeaError(msg)
    n_modes = max((len(r.modes) for r in results), default=0)
    data = {f: np.full((*shape, n_modes), np.nan) for f in FIELDS}
    label_index = np.full((*shape, n_modes), -1, dtype=np.int16)
    labels: dict[str, int] = {}
    for flat, result in enumerate(results):
        idx = np.unravel_index(flat, shape)
        for m, mode in enumerate(result.modes):
            for f in FIELDS:
                data[f][(*idx, m)] = getattr(mode, f)
            label_index[(*idx, m)] = labels.setdefault(mode.label, len(labels))
    return CeaTable(axes, {**data, 'label_index': label_index}, list(labels), meta)


ChunkSolve = Callable[[Sequence[OperatingConditions]], list[CeaResult]]
ChunkMap = Callable[
    [ChunkSolve, Sequence[Sequence[OperatingConditions]], Callable[[int, list[CeaResult]], None]],
    list[list[CeaResult]],
]
"""How a sweep solves its chunks: (solve, chunks, on_chunk) -> the results of each chunk, in order."""


def _in_turn(
    solve: ChunkSolve,
    chunks: Sequence[Sequence[OperatingConditions]],
    on_chunk: Callable[[int, list[CeaResult]], None],
) -> list[list[CeaResult]]:
    parts = []
    for i, points in enumerate(chunks):
        parts.append(solve(points))
        on_chunk(i, parts[-1])
    return parts


def sweep(
    axes: Mapping[str, Sequence[float]],
    pad_set: str = 'A',
    slot: str = 'none',
    effects: Mapping[str, float] | None = None,
    model: BrakeModel | None = None,
    progress: Callable[[int, int], None] | None = None,
    chunk: int = SWEEP_CHUNK,
    map_chunks: ChunkMap | None = None,
) -> CeaTable:
    """Solve the engine over the Cartesian grid of the axes and return the table (with full metadata).

    Args:
        axes: values per axis name (pressure_bar, speed_rpm, mu, disc_temperature_c), strictly increasing.
        pad_set: friction-material set of the whole table ('A'..'D').
        slot: pad slot design of the whole table ('none', 'center', 'double').
        effects: effects applied at every point (None = the baseline, as the predictor uses).
        model: the model (default: config/brakes/thesis_lcv.yaml).
        progress: called with (points done, points total) after each chunk.
        chunk: points per stacked solve.
        map_chunks: runs the solve over the chunks, map_chunks(solve, chunks, on_chunk) -> results per chunk in
            order, calling on_chunk(index, results) as each ends (a batch's map: chunks solved in parallel);
            default: one after the other here. The chunks are the same either way, so the table is too.
    """
    model = model or default_model()
    grid = [np.asarray(axes[n], dtype=float) for n, _ in AXES]
    points = [
        OperatingConditions(float(p), float(s), float(u), float(t), pad_set, slot)
        for p, s, u, t in itertools.product(*grid)
    ]
    chunks = [points[start : start + chunk] for start in range(0, len(points), chunk)]
    done = [0]

    def on_chunk(_: int, part: list[CeaResult]) -> None:
        done[0] += len(part)
        if progress is not None:
            progress(done[0], len(points))

    solve_chunk = functools.partial(solve_many, effects=effects, model=model)
    parts = (map_chunks or _in_turn)(solve_chunk, chunks, on_chunk)
    results = [r for part in parts for r in part]
    source = getattr(model, 'source', '<dict>')
    try:
        sha = hashlib.sha256(Path(source).read_bytes()).hexdigest()
    except OSError:
        sha = ''
    meta = {
        'source': 'engine',
        'created_utc': dt.datetime.now(dt.UTC).isoformat(timespec='seconds'),
        'git_revision': git_revision(),
        'pad_set': pad_set,
        'slot': slot,
        'effects': dict(effects or {}),
        'model': {'path': source, 'sha256': sha, 'parameters': model.params},
        'unstable_tolerance_per_s': UNSTABLE_TOLERANCE_PER_S,
        'default_mu': float(model.reference.mu),
    }
    return table_from_results(results, {n: g for (n, _), g in zip(AXES, grid, strict=True)}, meta)
