"""The live ema mode over real DDS: simulated hammer DAQ -> ema node and recorder -> `ema analyze` of the bag.

The DAQ driver plays a simulated hammer test of the second brake's pad (backend hammer), the ema node publishes
an FrfEstimate per hit, the recorder writes the DAQ topics to rosbag2; the offline analysis of that recording
gives the same FRFs, and its modes are the brake's within the issue's tolerances.
"""

from __future__ import annotations

import csv
import json
import signal
from pathlib import Path

import numpy as np
import pytest
import yaml

from brake_bench_msgs.msg import FrfEstimate, SignalChunk
from cea_predictor.hammer_campaign import component_system
from cea_predictor.model import BrakeModel
from modal_analysis.mac import mac_matrix

pytestmark = pytest.mark.dds

SECOND_BRAKE = Path(__file__).resolve().parents[1] / 'src' / 'cea_predictor' / 'test' / 'data' / 'second_brake.yaml'
POINTS = ['1+Z', '2+Z', '3+Z', '4+Z', '5+Z', '6+Z']
FORCE = 'force@1+Z'
TRIGGER_N, RECORD_S = 40.0, 0.45
CHUNK = 'brake_bench_msgs/msg/SignalChunk'


def _daq_params(test_file: Path) -> dict[str, object]:
    return {
        'backend': 'hammer',
        'replay_path': str(test_file),
        'sample_rate_hz': 25600.0,
        'chunk_duration_s': 0.05,
        'input_range_v': 10.0,
        'channel_names': [FORCE, *POINTS],
        'channel_kinds': ['force'] + ['accelerometer'] * len(POINTS),
        'channel_sensitivities': [0.05] + [0.0005] * len(POINTS),  # a light hammer (200 N range), 20000 m/s^2
        'channel_units': ['N'] + ['m/s^2'] * len(POINTS),
        'wait_for_subscribers_s': 20.0,
    }


def test_live_frfs_match_the_offline_analysis_of_the_recording(ros, nodes, tmp_path: Path) -> None:
    test_file = tmp_path / 'pad_test.yaml'
    test_file.write_text(
        yaml.safe_dump(
            {
                'format': 'brake-bench-hammer-test',
                'version': 1,
                'model': str(SECOND_BRAKE),
                'component': 'pad',
                'points': POINTS,
                'hits': 8,
                'hit_interval_s': 0.5,
                'lead_in_s': 1.0,
                'double_hit': 2,
                'overload': 5,
                'seed': 3,
            }
        )
    )
    rec_dir = tmp_path / 'rec'
    frf_type = 'brake_bench_msgs/msg/FrfEstimate'
    recorder = nodes.start(
        'brake_bench.nodes.recorder',
        'bench_recorder',
        params={
            'output': str(rec_dir),
            'topics': [f'/bench/force={CHUNK}', f'/bench/vibration={CHUNK}', f'/bench/ema/frf={frf_type}'],
            'topic_prefixes': [''],
        },
    )
    ema = nodes.start(
        'modal_analysis.nodes.ema',
        'ema',
        params={'force_channel': FORCE, 'points': POINTS, 'trigger_n': TRIGGER_N, 'record_s': RECORD_S},
    )
    frfs = ros.subscribe('/bench/ema/frf', FrfEstimate)
    for topic in ('/bench/force', '/bench/vibration'):
        ros.wait_publisher_matched(topic, SignalChunk, subscribers=2, timeout=60.0)
    frfs.wait_matched(timeout=60.0)
    daq_file = tmp_path / 'daq.params.yaml'  # JSON is YAML with every string quoted (rcl reads a bare N as false)
    daq_file.write_text(json.dumps({'daq_driver': {'ros__parameters': _daq_params(test_file)}}))
    daq = nodes.start('brake_bench_drivers.nodes.daq_driver', 'daq_driver', params_file=daq_file)
    live = frfs.wait_for(lambda msgs: len(msgs) >= 8 or daq.popen.poll() is not None, timeout=120.0)
    assert len(live) == 8, nodes.logs()

    verdicts = [m.verdict for m in live]
    assert verdicts[2].startswith('double hit') and verdicts[5].startswith('overload: force')
    assert sum(v == 'used' for v in verdicts) == 6
    last = live[-1]
    assert last.hits_used == 6 and len(last.rejected) == 2 and list(last.points) == POINTS
    f = np.asarray(last.frequency_hz)
    h_live = (np.asarray(last.frf_real) + 1j * np.asarray(last.frf_imag)).reshape(len(POINTS), f.size)

    ema.signal(signal.SIGINT)
    assert ema.popen.wait(timeout=20) == 0
    recorder.signal(signal.SIGINT)
    assert recorder.popen.wait(timeout=20) == 0

    from brake_bench.cli import main

    out = tmp_path / 'offline'
    args = ['ema', 'analyze', str(rec_dir), '--trigger-n', str(TRIGGER_N), '--record-s', str(RECORD_S)]
    assert main([*args, '--lower-hz', '2500', '--upper-hz', '9000', '--out', str(out)]) == 0
    offline = np.load(out / 'frf.npz')
    np.testing.assert_array_equal(offline['frequency_hz'], f)
    h_off = offline['frf']
    scale = np.abs(h_off).max(axis=1, keepdims=True)
    assert np.abs(h_live - h_off).max() / scale.min() < 1e-6  # float32 in the message
    report = (out / 'report.md').read_text()
    assert 'double hit' in report and 'overload' in report

    # the modes of the offline analysis against the second brake's pad (frequencies 1 %, damping 20 %, MAC 0.9)
    truth = component_system(BrakeModel.load(SECOND_BRAKE).params, 'pad')
    with (out / 'modes.csv').open() as handle:
        modes = list(csv.DictReader(handle))
    found = np.array([float(m['frequency_hz']) for m in modes])
    assert len(found) == truth.frequencies_hz.size
    np.testing.assert_allclose(np.sort(found), np.sort(truth.frequencies_hz), rtol=0.01)
    order = np.argsort(found)
    zeta = np.array([float(modes[i]['damping_ratio']) for i in order])
    np.testing.assert_allclose(zeta, truth.damping_ratios[np.argsort(truth.frequencies_hz)], rtol=0.2)
    shapes = np.array(
        [[complex(float(modes[i][f'shape_{p}_re']), float(modes[i][f'shape_{p}_im'])) for p in POINTS] for i in order]
    )
    rows = [truth.points.index(p) for p in POINTS]
    true_shapes = truth.shapes[rows][:, np.argsort(truth.frequencies_hz)].T
    mac = mac_matrix(shapes.T, true_shapes.T)
    assert np.diag(mac).min() >= 0.9
