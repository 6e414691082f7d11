from __future__ import annotations

import pytest

from gap_diagnosis.errors import GapError
from gap_diagnosis.inputs import Event, merge_tones, read_campaign, write_events_csv, write_runs_csv
from gap_diagnosis.simulation.campaign import simulate_campaign


def test_campaign_tables_round_trip_through_csv(tmp_path, toy, toy_steps):
    """A simulated campaign written as events.csv + runs.csv reads back with the same runs and tones."""
    solve, effects = toy
    camp = simulate_campaign(toy_steps, {'material_damping': 0.002}, solve, effects, seed=1)
    write_events_csv(tmp_path / 'events.csv', camp.events)
    write_runs_csv(tmp_path / 'runs.csv', camp)
    back = read_campaign([tmp_path], 0.05)
    assert len(back) == len(camp) == 72
    assert [len(t) for t in back.tones] == [len(t) for t in camp.tones]
    assert back.runs[5].pressure_bar == pytest.approx(camp.runs[5].pressure_bar, abs=1e-3)
    assert back.squeal().sum() == camp.squeal().sum() > 0


def test_events_merge_into_tones_and_harmonics_are_set_apart():
    """Mic and accelerometer events of one tone merge; a 2nd harmonic is counted, not a tone."""
    evs = [
        Event('b', 'audio', 0, 1, 3400.0, 90.0),
        Event('b', 'vibration', 0, 1, 3410.0, 85.0),
        Event('b', 'audio', 0, 1, 6800.0, 75.0, harmonic_order=2),
        Event('b', 'audio', 2, 3, 2400.0, 70.0),
    ]
    tones, n_harm = merge_tones(evs, 0.05)
    assert [round(t.frequency_hz) for t in tones] == [2400, 3405]
    assert tones[1].level_dba == 90.0
    assert n_harm == 1


def test_missing_runs_csv_is_a_clear_error(tmp_path):
    """Silence is evidence: without runs.csv the diagnosis refuses, naming the file."""
    (tmp_path / 'events.csv').write_text('source,start_s,end_s,frequency_hz,peak_spl_dba\n')
    with pytest.raises(GapError, match=r'runs\.csv'):
        read_campaign([tmp_path / 'events.csv'], 0.05)


def test_bad_field_is_named_with_file_line_and_value(tmp_path):
    """A non-numeric pressure names the file, the line, the field and the value."""
    (tmp_path / 'runs.csv').write_text(
        'source,run_id,step_index,start_s,end_s,pressure_bar,speed_rpm,disc_temperature_c\nb,r,0,0,1,four,45,35\n'
    )
    with pytest.raises(GapError, match=r"line 2: field 'pressure_bar' = 'four'"):
        read_campaign([tmp_path], 0.05)


def test_events_without_run_columns_are_assigned_by_time(tmp_path):
    """Events lacking run_id fall into the run whose time span holds them."""
    (tmp_path / 'runs.csv').write_text(
        'source,run_id,step_index,start_s,end_s,pressure_bar,speed_rpm,disc_temperature_c\n'
        'b,r,0,0,10,4,45,35\nb,r,1,20,30,3,45,35\n'
    )
    (tmp_path / 'events.csv').write_text(
        'source,channel,start_s,end_s,frequency_hz,peak_spl_dba\nb,audio,22,24,3400,90\n'
    )
    camp = read_campaign([tmp_path], 0.05)
    assert [len(t) for t in camp.tones] == [0, 1]


def test_the_detector_band_is_read_from_the_analysis_summary(tmp_path):
    """summary.json's squeal_f_min_hz/squeal_f_max_hz, clipped to the microphone's Nyquist, is the campaign's band."""
    import json

    (tmp_path / 'runs.csv').write_text(
        'source,run_id,step_index,start_s,end_s,pressure_bar,speed_rpm,disc_temperature_c\nb,r,0,0,10,4,45,35\n'
    )
    assert read_campaign([tmp_path], 0.05).band_hz is None  # not recorded: the diagnosis uses J2521
    summary = {
        'settings': {'squeal_f_min_hz': 1250.0, 'squeal_f_max_hz': 16000.0},
        'recordings': [
            {
                'channels': {
                    'mic': {'kind': 'sound', 'sample_rate_hz': 20000.0},
                    'acc': {'kind': 'vibration', 'sample_rate_hz': 12000.0},
                }
            }
        ],
    }
    (tmp_path / 'summary.json').write_text(json.dumps(summary))
    assert read_campaign([tmp_path], 0.05).band_hz == (1250.0, 10000.0)
    summary['settings']['squeal_f_min_hz'] = 'low'
    (tmp_path / 'summary.json').write_text(json.dumps(summary))
    with pytest.raises(GapError, match=r"squeal_f_min_hz = 'low'"):
        read_campaign([tmp_path], 0.05)


def test_the_simulated_bench_reports_no_tone_outside_the_detector_band(toy, toy_steps):
    """The toy's 881 Hz clip mode is unstable everywhere, but the simulated detector (J2521 band) never hears it."""
    solve, effects = toy
    camp = simulate_campaign(toy_steps, {}, solve, effects, seed=1)
    assert camp.band_hz == (1250.0, 16000.0)
    freqs = [t.frequency_hz for tones in camp.tones for t in tones]
    assert freqs and min(freqs) >= 1250.0
