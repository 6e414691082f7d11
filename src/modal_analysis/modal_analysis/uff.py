"""UFF/UNV dataset 58 (function at a node): hammer-test time records and FRFs, through pyuff.

Time records (function type 1) carry one hit each; records are grouped into hits by their load case id, the
force record is the one whose ordinate is an excitation force (specific data type 13). FRF records (function type
4) hold complex accelerance against frequency. Points are named NODE+DIR, e.g. '3+Z'.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from modal_analysis.errors import EmaError
from modal_analysis.records import FrfSet, HammerRecording, Take

FORCE_TYPE = 13  # UFF specific data type: excitation force
ACCELERATION_TYPE = 12
DIRECTIONS = {1: '+X', 2: '+Y', 3: '+Z', -1: '-X', -2: '-Y', -3: '-Z', 0: ''}
CODES = {v: k for k, v in DIRECTIONS.items() if v}


def point_name(node: Any, direction: Any) -> str:
    """'3+Z' from node 3, direction code 3."""
    return f'{int(node)}{DIRECTIONS.get(int(direction), f"?{direction}")}'


def split_point(point: str) -> tuple[int, int]:
    """Node and direction code of '3+Z' (direction +Z when the name has none)."""
    for suffix, code in CODES.items():
        if point.endswith(suffix):
            return int(point[: -len(suffix)]), code
    return int(point), 3


def _sets(path: Path) -> list[dict[str, Any]]:
    import pyuff

    try:
        sets = pyuff.UFF(str(path)).read_sets()
    except Exception as exc:  # pyuff raises bare Exceptions on damaged files
        msg = f'{path}: not a readable UFF file ({exc})'
        raise EmaError(msg) from exc
    sets = [sets] if isinstance(sets, dict) else list(sets)
    out = [s for s in sets if int(s.get('type', 0)) == 58]
    if not out:
        msg = f'{path}: no dataset 58 (function at a node) in the file'
        raise EmaError(msg)
    return out


def read(path: Path) -> HammerRecording | FrfSet:
    """Read a UFF 58 file: time records become a HammerRecording, FRF records an FrfSet."""
    sets = _sets(path)
    kinds = {int(s['func_type']) for s in sets}
    if kinds == {4}:
        return _read_frfs(path, sets)
    if kinds == {1}:
        return _read_time(path, sets)
    msg = f'{path}: function types {sorted(kinds)} mixed or unsupported (1 = time response, 4 = FRF)'
    raise EmaError(msg)


def _read_frfs(path: Path, sets: list[dict[str, Any]]) -> FrfSet:
    freq = np.asarray(sets[0]['x'], dtype=float)
    rows, points = [], []
    for s in sets:
        x = np.asarray(s['x'], dtype=float)
        if x.shape != freq.shape or not np.allclose(x, freq):
            msg = f'{path}: FRF record {point_name(s["rsp_node"], s["rsp_dir"])} has another frequency axis'
            raise EmaError(msg)
        rows.append(np.asarray(s['data'], dtype=complex))
        points.append(point_name(s['rsp_node'], s['rsp_dir']))
    ref = point_name(sets[0]['ref_node'], sets[0]['ref_dir'])
    return FrfSet(freq, np.array(rows), tuple(points), ref, estimator='from file', source=str(path))


def _read_time(path: Path, sets: list[dict[str, Any]]) -> HammerRecording:
    by_hit: dict[int, list[dict[str, Any]]] = {}
    for s in sets:
        by_hit.setdefault(int(s.get('load_case_id', 0)), []).append(s)
    takes, points, driving, dt = [], None, None, None
    for hit, group in sorted(by_hit.items()):
        force = [s for s in group if int(s.get('ordinate_spec_data_type', 0)) == FORCE_TYPE]
        resp = [s for s in group if int(s.get('ordinate_spec_data_type', 0)) != FORCE_TYPE]
        if len(force) != 1 or not resp:
            msg = f'{path}: load case {hit} has {len(force)} force records and {len(resp)} responses (need 1 and 1+)'
            raise EmaError(msg)
        step = float(force[0]['abscissa_inc'])
        if dt is None:
            dt = step
        if abs(step - dt) > 1e-12 * dt:
            msg = f'{path}: load case {hit} abscissa_inc {step} differs from {dt}'
            raise EmaError(msg)
        pts = tuple(point_name(s['rsp_node'], s['rsp_dir']) for s in resp)
        points = points or pts
        if pts != points:
            msg = f'{path}: load case {hit} has response points {pts}, the first had {points}'
            raise EmaError(msg)
        driving = driving or point_name(force[0]['rsp_node'], force[0]['rsp_dir'])
        n = min(len(force[0]['data']), *(len(s['data']) for s in resp))
        f = np.asarray(force[0]['data'], dtype=float)[:n]
        x = np.array([np.asarray(s['data'], dtype=float)[:n] for s in resp])
        takes.append(Take(f, x, f'{path.name} load case {hit}'))
    assert dt is not None and points is not None and driving is not None
    return HammerRecording(1.0 / dt, tuple(takes), points, driving, source=str(path))


def write_time(rec: HammerRecording, path: Path) -> None:
    """Write a recording's takes as UFF 58 time records, one load case per take (force first)."""
    import pyuff

    sets = []
    dt = 1.0 / rec.sample_rate_hz
    ref_node, ref_dir = split_point(rec.driving_point)
    for k, take in enumerate(rec.takes, start=1):
        channels = [(rec.driving_point, take.force, FORCE_TYPE, 'N')]
        channels += [(p, take.responses[i], ACCELERATION_TYPE, 'm/s^2') for i, p in enumerate(rec.points)]
        for point, data, kind, unit in channels:
            node, direction = split_point(point)
            sets.append(
                pyuff.prepare_58(
                    binary=1,
                    func_type=1,
                    id1=f'{take.name} {point}',
                    load_case_id=k,
                    rsp_node=node,
                    rsp_dir=direction,
                    ref_node=ref_node,
                    ref_dir=ref_dir,
                    data=np.asarray(data, dtype=float),
                    x=np.arange(data.size) * dt,
                    abscissa_spacing=1,
                    abscissa_spec_data_type=17,
                    ordinate_spec_data_type=kind,
                    orddenom_spec_data_type=0,
                    ordinate_axis_units_lab=unit,
                    abscissa_axis_units_lab='s',
                )
            )
    path = Path(path)
    if path.exists():
        path.unlink()
    pyuff.UFF(str(path)).write_sets(sets, mode='add')


def write_frfs(frfs: FrfSet, path: Path) -> None:
    """Write an FRF set as UFF 58 FRF records (accelerance, one per response point)."""
    import pyuff

    ref_node, ref_dir = split_point(frfs.driving_point)
    sets = []
    for i, p in enumerate(frfs.points):
        node, direction = split_point(p)
        sets.append(
            pyuff.prepare_58(
                binary=1,
                func_type=4,
                id1=f'FRF {p}/{frfs.driving_point}',
                rsp_node=node,
                rsp_dir=direction,
                ref_node=ref_node,
                ref_dir=ref_dir,
                data=np.asarray(frfs.frf[i], dtype=complex),
                x=frfs.frequency_hz,
                abscissa_spacing=1,
                abscissa_spec_data_type=18,
                ordinate_spec_data_type=ACCELERATION_TYPE,
                orddenom_spec_data_type=FORCE_TYPE,
            )
        )
    path = Path(path)
    if path.exists():
        path.unlink()
    pyuff.UFF(str(path)).write_sets(sets, mode='add')
