"""Tests of the demo's parameter preparation and recording summary (no DDS)."""

from __future__ import annotations

from pathlib import Path

import yaml

from brake_bench.campaign.session import SIM_DRIVER_OVERRIDES, prepare_params, recording_summary
from brake_bench.recording.runlog import write_index
from brake_bench.recording.splitter import SplitInfo


def _config(tmp_path: Path) -> Path:
    path = tmp_path / 'bench.yaml'
    path.write_text(
        yaml.safe_dump(
            {
                'brake_bench_up': {
                    'ros__parameters': {
                        'nodes': ['bench_controller=brake_bench.nodes.controller', 'ghost=no_such_package.nodes.ghost']
                    }
                },
                'bench_drivers': {'ros__parameters': {'real_time_factor': 1.0, 'seed': 5}},
                'bench_recorder': {'ros__parameters': {'output': '', 'split_s': 5.0}},
            }
        )
    )
    return path


def test_prepare_params_sets_rate_output_and_skips_missing_nodes(tmp_path: Path) -> None:
    """The simulated bench runs at the rate, the recorder writes into out/recording, absent modules are skipped."""
    out = tmp_path / 'out'
    path, skipped = prepare_params(
        _config(tmp_path), out, rate=2.5, seed=3, overrides={'bench_controller': {'max_pressure_bar': 6.0}}
    )
    assert path == out / 'params.yaml'
    assert skipped == [('ghost', 'no_such_package.nodes.ghost')]
    data = yaml.safe_load(path.read_text())
    assert data['brake_bench_up']['ros__parameters']['nodes'] == ['bench_controller=brake_bench.nodes.controller']
    drivers = data['bench_drivers']['ros__parameters']
    assert drivers['real_time_factor'] == 2.5 and drivers['seed'] == 3 and drivers['publish_clock'] is True
    assert data['bench_recorder']['ros__parameters'] == {'output': str(out / 'recording'), 'split_s': 5.0}
    assert data['bench_controller']['ros__parameters'] == {
        **SIM_DRIVER_OVERRIDES['bench_controller'],
        'max_pressure_bar': 6.0,
    }
    for node in ('can_driver', 'daq_driver'):
        assert data[node]['ros__parameters'] == SIM_DRIVER_OVERRIDES[node]


def test_recording_summary_reads_the_index(tmp_path: Path) -> None:
    """The summary states bags, messages, megabytes, bench time and whether the recording was closed."""
    splits = [
        SplitInfo(tmp_path / 'split_00000', 0, 1_000_000_000, 3_000_000_000, 10, 2_000_000),
        SplitInfo(tmp_path / 'split_00001', 1, 3_100_000_000, 6_000_000_000, 5, 500_000),
    ]
    write_index(tmp_path, metadata={}, splits=splits, steps=[], topics={'/a': 'x/msg/Y'}, complete=False)
    text = recording_summary(tmp_path)
    assert '2 bags, 15 messages, 2.5 MB, 5.0 s of bench time, 1 topics' in text
    assert 'NOT closed' in text
    assert 'no recording.yaml' in recording_summary(tmp_path / 'missing')
