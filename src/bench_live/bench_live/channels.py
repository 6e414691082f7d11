"""The bridge's derived topics: their names, JSON schemas and the payloads built from the view model.

Field names carry their units, as the bench's messages do. These topics are what the shipped Foxglove layout
(config/foxglove/bench_live.json) plots beside the relayed bench topics.
"""

from __future__ import annotations

import math
from typing import Any

from bench_live.spectrogram import SpectrogramImage
from bench_live.view import BenchView

SPECTROGRAM = '/live/spectrogram'
"""foxglove.RawImage (rgb8) of the rolling spectrogram."""
SPECTROGRAM_SCALE = '/live/spectrogram/scale'
LEVELS = '/live/levels'
OPERATING_POINT = '/live/operating_point'
MODES = '/live/modes'
CONTROLLER = '/live/controller'

_NUMBER = {'type': 'number'}
_STRING = {'type': 'string'}
_BOOL = {'type': 'boolean'}
_INT = {'type': 'integer'}


def _object(title: str, properties: dict[str, Any]) -> dict[str, Any]:
    return {'title': title, 'type': 'object', 'properties': properties}


SCHEMAS: dict[str, dict[str, Any]] = {
    SPECTROGRAM_SCALE: _object(
        'bench_live.SpectrogramScale',
        {
            'db_min': _NUMBER,
            'db_max': _NUMBER,
            'reference': _STRING,
            'f_min_hz': _NUMBER,
            'f_max_hz': _NUMBER,
            'history_s': _NUMBER,
            'colormap': _STRING,
            'marks_hz': {'type': 'array', 'items': _NUMBER},
        },
    ),
    LEVELS: _object(
        'bench_live.Levels',
        {
            'channel': _STRING,
            'reference': _STRING,
            'overall_db': _NUMBER,
            'overall_dba': _NUMBER,
            'loudest_tone_hz': _NUMBER,
            'loudest_tone_dba': _NUMBER,
        },
    ),
    OPERATING_POINT: _object(
        'bench_live.OperatingPoint',
        {
            'pressure_bar': _NUMBER,
            'pressure_setpoint_bar': _NUMBER,
            'speed_rpm': _NUMBER,
            'speed_setpoint_rpm': _NUMBER,
            'disc_temperature_c': _NUMBER,
            'stale': _BOOL,
        },
    ),
    MODES: _object(
        'bench_live.ModesBesideTones',
        {
            'outside_grid': _BOOL,
            'mu': _NUMBER,
            'pairs': {
                'type': 'array',
                'items': _object(
                    'bench_live.ModeTone',
                    {
                        'predicted_hz': _NUMBER,
                        'growth_rate_per_s': _NUMBER,
                        'label': _STRING,
                        'detected_hz': _NUMBER,
                        'detected_dba': _NUMBER,
                        'offset_hz': _NUMBER,
                    },
                ),
            },
            'unmatched_tones_hz': {'type': 'array', 'items': _NUMBER},
        },
    ),
    CONTROLLER: _object(
        'bench_live.Controller',
        {
            'state_name': _STRING,
            'matrix_name': _STRING,
            'run_id': _STRING,
            'step': _INT,
            'step_count': _INT,
            'progress_percent': _NUMBER,
            'message': _STRING,
        },
    ),
}
"""JSON schema of each JSON-encoded derived topic."""


def _num(value: float) -> float | None:
    """JSON has no NaN: a missing number is left out (see `compact`)."""
    return float(value) if math.isfinite(value) else None


def compact(payload: dict[str, Any]) -> dict[str, Any]:
    """The payload without its missing (None) fields, nested objects in lists included."""
    out: dict[str, Any] = {}
    for key, value in payload.items():
        if value is None:
            continue
        out[key] = [compact(v) if isinstance(v, dict) else v for v in value] if isinstance(value, list) else value
    return out


def scale_payload(image: SpectrogramImage, colormap: str) -> dict[str, Any]:
    """What the spectrogram's colours and rows mean."""
    return {
        'db_min': image.db_min,
        'db_max': image.db_max,
        'reference': image.reference,
        'f_min_hz': image.f_min_hz,
        'f_max_hz': image.f_max_hz,
        'history_s': image.history_s,
        'colormap': colormap,
        'marks_hz': list(image.marks_hz),
    }


def levels_payload(view: BenchView, channel: str) -> dict[str, Any] | None:
    """SPL and dB(A) of a channel's latest frame, with its loudest tone."""
    levels = view.levels.get(channel)
    if levels is None:
        return None
    loudest = levels.tones[0] if levels.tones else None
    return {
        'channel': levels.channel,
        'reference': levels.reference,
        'overall_db': _num(levels.overall_db),
        'overall_dba': _num(levels.overall_dba),
        'loudest_tone_hz': _num(loudest.frequency_hz) if loudest else None,
        'loudest_tone_dba': _num(loudest.level_dba) if loudest else None,
    }


def operating_point_payload(view: BenchView) -> dict[str, Any] | None:
    """The measured operating point beside the controller's setpoints."""
    op = view.operating_point
    if op is None:
        return None
    ctl = view.controller
    return {
        'pressure_bar': _num(op.pressure_bar),
        'pressure_setpoint_bar': _num(ctl.pressure_setpoint_bar) if ctl else None,
        'speed_rpm': _num(op.speed_rpm),
        'speed_setpoint_rpm': _num(ctl.speed_setpoint_rpm) if ctl else None,
        'disc_temperature_c': _num(op.disc_temperature_c),
        'stale': op.stale,
    }


def modes_payload(view: BenchView) -> dict[str, Any] | None:
    """The CEA's predicted unstable modes, each beside the detected tone it pairs with."""
    if view.prediction is None:
        return None
    matches = view.matches()
    paired = {id(m.tone) for m in matches if m.tone is not None}
    return {
        'outside_grid': view.prediction.outside_grid,
        'mu': _num(view.prediction.mu),
        'pairs': [
            {
                'predicted_hz': m.mode.frequency_hz,
                'growth_rate_per_s': m.mode.real_part_per_s,
                'label': m.mode.label,
                'detected_hz': _num(m.tone.frequency_hz) if m.tone else None,
                'detected_dba': _num(m.tone.level_dba) if m.tone else None,
                'offset_hz': _num(m.offset_hz),
            }
            for m in matches
        ],
        'unmatched_tones_hz': [t.frequency_hz for t in view.tones if id(t) not in paired],
    }


def controller_payload(view: BenchView) -> dict[str, Any] | None:
    """The controller's state, step (1-based) and progress."""
    c = view.controller
    if c is None:
        return None
    return {
        'state_name': c.state_name,
        'matrix_name': c.matrix_name,
        'run_id': c.run_id,
        'step': c.step_index + 1 if c.step_count else 0,
        'step_count': c.step_count,
        'progress_percent': 100.0 * c.progress,
        'message': c.message,
    }
