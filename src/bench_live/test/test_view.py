"""The view model from real bench messages: modes beside tones, event history, diagnostics, derived payloads."""

from __future__ import annotations

import json
import math

import pytest

from bench_live import channels, convert
from bench_live.view import BenchView, Mode, Tone, match_modes


def test_messages_become_typed_values_with_their_units(view: BenchView) -> None:
    assert view.controller is not None and view.controller.step_label == 'step 3/4'
    assert view.operating_point is not None and view.operating_point.pressure_bar == pytest.approx(3.79)
    assert [t.frequency_hz for t in view.tones] == [3521.4, 7042.8, 881.0]  # loudest first
    assert view.levels['audio'].overall_dba == pytest.approx(86.9)
    assert {d.name: d.level_name for d in view.diagnostics.values()}['daq_driver: audio'] == 'ERROR'


def test_each_predicted_mode_is_paired_with_the_nearest_tone_within_tolerance(view: BenchView) -> None:
    matches = view.matches()
    assert [m.mode.label for m in matches] == ['disc 5ND', 'pad bending']
    disc, pad = matches
    assert disc.tone is not None and disc.tone.frequency_hz == 3521.4
    assert disc.offset_hz == pytest.approx(-6.6)
    assert pad.tone is None and math.isnan(pad.offset_hz)  # 4325 Hz: no tone within 5 % (216 Hz)


def test_a_tone_serves_one_mode_only_and_the_tolerance_is_relative() -> None:
    tones = [Tone(1000.0, 80.0, 80.0, 20.0)]
    modes = [Mode(1010.0, 5.0, 'a', 0.5), Mode(1040.0, 5.0, 'b', 0.5)]
    got = match_modes(modes, tones, 0.05)
    assert [m.tone is not None for m in got] == [True, False]
    assert match_modes([Mode(1060.0, 1.0, 'c', 0.1)], tones, 0.05)[0].tone is None  # 60 Hz > 5 % of 1060 Hz


def test_events_keep_the_latest_update_of_each_newest_first(state, event) -> None:
    state.add_event(convert.event_view(event(1, 2, 3519.0)))
    state.add_event(convert.event_view(event(3, 0, 4330.0)))
    state.add_event(convert.event_view(event(4, 0, 4331.0)))
    ids = [e.event_id for e in state.snapshot().events]
    assert ids == [4, 3, 1]  # at most 3 kept; event 1's second update replaced its first


def test_payloads_are_json_with_units_in_their_names_and_no_nan(view: BenchView) -> None:
    op = channels.compact(channels.operating_point_payload(view))
    assert op == {
        'pressure_bar': pytest.approx(3.79),
        'pressure_setpoint_bar': 3.8,
        'speed_rpm': pytest.approx(45.2),
        'speed_setpoint_rpm': 45.0,
        'disc_temperature_c': 41.5,
        'stale': False,
    }
    modes = channels.compact(channels.modes_payload(view))
    assert modes['pairs'][0] == {
        'predicted_hz': 3528.0,
        'growth_rate_per_s': 21.6,
        'label': 'disc 5ND',
        'detected_hz': 3521.4,
        'detected_dba': 85.1,
        'offset_hz': pytest.approx(-6.6),
    }
    assert modes['pairs'][1] == {'predicted_hz': 4325.0, 'growth_rate_per_s': 3.1, 'label': 'pad bending'}
    assert modes['unmatched_tones_hz'] == [7042.8, 881.0]
    ctl = channels.controller_payload(view)
    assert (ctl['step'], ctl['step_count'], ctl['progress_percent']) == (3, 4, 62.5)
    for payload in (op, modes, ctl, channels.levels_payload(view, 'audio')):
        json.dumps(payload, allow_nan=False)
        assert payload is not None


def test_every_json_channel_has_a_schema_naming_its_payload_fields(view: BenchView) -> None:
    payloads = {
        channels.LEVELS: channels.levels_payload(view, 'audio'),
        channels.OPERATING_POINT: channels.operating_point_payload(view),
        channels.MODES: channels.modes_payload(view),
        channels.CONTROLLER: channels.controller_payload(view),
    }
    for topic, payload in payloads.items():
        assert set(payload) == set(channels.SCHEMAS[topic]['properties']), topic


def test_nothing_is_published_before_its_data_arrives() -> None:
    empty = BenchView()
    assert channels.operating_point_payload(empty) is None
    assert channels.modes_payload(empty) is None
    assert channels.controller_payload(empty) is None
    assert channels.levels_payload(empty, 'audio') is None
