"""Multi-channel WAV/FLAC hammer recordings with a channel-role file, and CSV time data.

The role file `<name>.channels.yaml` beside the audio file says which channel is the force, which are responses,
at which point, and the physical value of digital full scale (1.0) of each channel:

    format: brake-bench-ema-channels
    version: 1
    channels:
      - {role: force, point: 1+Z, full_scale: 400.0, unit: N}
      - {role: response, point: 1+Z, full_scale: 2000.0, unit: m/s^2}

CSV: a header `time_s,force@POINT,POINT,...` (force [N], responses [m/s^2]), one row per sample.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import yaml

from modal_analysis.errors import EmaError
from modal_analysis.records import HammerRecording, Take

ROLES_FORMAT = 'brake-bench-ema-channels'


def roles_path(audio: Path) -> Path:
    """The role file that belongs to an audio file: disc.wav -> disc.channels.yaml."""
    return audio.with_name(audio.stem + '.channels.yaml')


def _roles(path: Path, n_channels: int) -> list[dict[str, Any]]:
    try:
        doc = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as exc:
        msg = f'{path}: cannot read the channel-role file ({exc})'
        raise EmaError(msg) from exc
    if not isinstance(doc, dict) or doc.get('format') != ROLES_FORMAT:
        msg = f'{path}: format is not {ROLES_FORMAT!r}'
        raise EmaError(msg)
    chans = doc.get('channels')
    if not isinstance(chans, list) or len(chans) != n_channels:
        msg = (
            f'{path}: channels lists {len(chans) if isinstance(chans, list) else 0} entries, the audio has {n_channels}'
        )
        raise EmaError(msg)
    for i, c in enumerate(chans):
        if not isinstance(c, dict) or c.get('role') not in ('force', 'response', 'unused'):
            msg = f'{path}: channels[{i}].role must be force, response or unused'
            raise EmaError(msg)
        fs = c.get('full_scale')
        if c['role'] != 'unused' and (not isinstance(fs, int | float) or fs <= 0):
            msg = f'{path}: channels[{i}].full_scale = {fs!r} is not a positive number'
            raise EmaError(msg)
    if sum(c['role'] == 'force' for c in chans) != 1:
        msg = f'{path}: exactly one channel must have role force'
        raise EmaError(msg)
    return chans


def read_audio(path: Path, roles: Path | None = None) -> HammerRecording:
    """A WAV/FLAC file as one take (all hits), scaled by its role file."""
    import soundfile

    roles = roles or roles_path(path)
    try:
        data, rate = soundfile.read(str(path), dtype='float64', always_2d=True)
    except (OSError, RuntimeError, soundfile.LibsndfileError) as exc:
        msg = f'{path}: cannot read audio ({exc})'
        raise EmaError(msg) from exc
    chans = _roles(roles, data.shape[1])
    force_i = next(i for i, c in enumerate(chans) if c['role'] == 'force')
    resp_i = [i for i, c in enumerate(chans) if c['role'] == 'response']
    if not resp_i:
        msg = f'{roles}: no channel has role response'
        raise EmaError(msg)
    f_scale = float(chans[force_i]['full_scale'])
    r_scale = tuple(float(chans[i]['full_scale']) for i in resp_i)
    force = data[:, force_i] * f_scale
    resp = np.array([data[:, i] * s for i, s in zip(resp_i, r_scale, strict=True)])
    return HammerRecording(
        sample_rate_hz=float(rate),
        takes=(Take(force, resp, path.name),),
        points=tuple(str(chans[i]['point']) for i in resp_i),
        driving_point=str(chans[force_i]['point']),
        force_full_scale=f_scale,
        response_full_scale=r_scale,
        source=str(path),
    )


def write_audio(rec: HammerRecording, path: Path, gap_s: float = 0.5) -> Path:
    """Write every take end to end (with gap_s of silence between) as float WAV/FLAC and its role file."""
    import soundfile

    if rec.force_full_scale is None or rec.response_full_scale is None:
        msg = 'write_audio needs the recording input ranges (full scale) to scale the channels'
        raise EmaError(msg)
    gap = np.zeros((round(gap_s * rec.sample_rate_hz), 1 + len(rec.points)))
    blocks = []
    scale = np.array([rec.force_full_scale, *rec.response_full_scale])
    for take in rec.takes:
        blocks.append(np.column_stack([take.force, take.responses.T]) / scale[None, :])
        blocks.append(gap)
    subtype = 'FLOAT' if path.suffix.lower() == '.wav' else 'PCM_24'
    soundfile.write(str(path), np.clip(np.vstack(blocks), -1.0, 1.0), round(rec.sample_rate_hz), subtype=subtype)
    chans = [{'role': 'force', 'point': rec.driving_point, 'full_scale': float(scale[0]), 'unit': 'N'}]
    chans += [
        {'role': 'response', 'point': p, 'full_scale': float(scale[i + 1]), 'unit': 'm/s^2'}
        for i, p in enumerate(rec.points)
    ]
    out = roles_path(path)
    out.write_text(yaml.safe_dump({'format': ROLES_FORMAT, 'version': 1, 'channels': chans}, sort_keys=False))
    return out


def read_csv(path: Path) -> HammerRecording:
    """CSV time data: time_s, force@POINT, then one column per response point."""
    try:
        header = path.open().readline().strip().split(',')
        data = np.loadtxt(path, delimiter=',', skiprows=1, ndmin=2)
    except (OSError, ValueError) as exc:
        msg = f'{path}: cannot read CSV time data ({exc})'
        raise EmaError(msg) from exc
    if len(header) < 3 or header[0] != 'time_s' or not header[1].startswith('force@'):
        msg = f'{path}: header must be time_s,force@POINT,POINT,... (got {",".join(header[:3])})'
        raise EmaError(msg)
    if data.shape[1] != len(header) or data.shape[0] < 2:
        msg = f'{path}: {data.shape[1]} columns under a {len(header)}-column header'
        raise EmaError(msg)
    dt = float(np.median(np.diff(data[:, 0])))
    if dt <= 0:
        msg = f'{path}: time_s does not increase'
        raise EmaError(msg)
    take = Take(data[:, 1], data[:, 2:].T, path.name)
    return HammerRecording(1.0 / dt, (take,), tuple(header[2:]), header[1][len('force@') :], source=str(path))
