"""config/ema/hammer_bench.yaml: the live ema mode's graph, its hammer test and its ema settings agree."""

from __future__ import annotations

from pathlib import Path

from brake_bench.bringup import load_bringup, read_params_file
from brake_bench_drivers.backends.daq_hammer import HammerTest
from brake_bench_drivers.settings import DaqDriverSettings
from modal_analysis.live import LiveSettings, driving_point_of

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / 'config' / 'ema' / 'hammer_bench.yaml'


def test_the_hammer_bench_config_is_one_consistent_graph() -> None:
    assert [n.name for n in load_bringup(CONFIG).nodes] == ['daq_driver', 'ema', 'bench_recorder']
    params = read_params_file(CONFIG)
    daq = params['daq_driver']['ros__parameters']
    ema = LiveSettings.from_mapping(params['ema']['ros__parameters'])
    test = HammerTest.load(ROOT / daq['replay_path'])
    assert DaqDriverSettings.from_mapping(daq).backend == 'hammer'  # the driver's own settings accept the section
    assert daq['backend'] == 'hammer'
    assert daq['channel_names'] == [ema.force_channel, *test.points]
    assert daq['channel_units'][0] == 'N' and daq['channel_kinds'][0] == 'force'
    assert list(ema.points) == list(test.points)
    assert driving_point_of(ema.force_channel) == '1+Z'
    assert ema.record_s < test.hit_interval_s  # one hit per record
