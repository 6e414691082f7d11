"""The simulated hammer DAQ backend: test files refused by field, volts through each channel's calibration."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from brake_bench_drivers.backends.daq import DaqBackendKind, make_daq_backend
from brake_bench_drivers.backends.daq_hammer import HammerTest, SimHammerBackend
from brake_bench_drivers.calibration import ChannelCalibration
from brake_bench_drivers.errors import DriverError

FS = 25600.0


def _test_file(tmp_path: Path, **fields: object) -> Path:
    data = {'format': 'brake-bench-hammer-test', 'version': 1, 'component': 'pad', 'hits': 4, 'hit_interval_s': 0.3}
    data.update(fields)
    path = tmp_path / 'hammer.yaml'
    path.write_text(yaml.safe_dump(data))
    return path


def _calibrations(points: int = 6) -> list[ChannelCalibration]:
    return [ChannelCalibration('force@1+Z', 'N', 0.05)] + [
        ChannelCalibration(f'{i + 1}+Z', 'm/s^2', 0.0005) for i in range(points)
    ]


def _play(backend: SimHammerBackend) -> np.ndarray:
    backend.start()
    blocks = []
    while (b := backend.read(0.1)) is not None:
        blocks.append(b)
    assert backend.finished
    assert [b.first_sample_index for b in blocks] == [i * 1280 for i in range(len(blocks))]
    return np.concatenate([b.volts for b in blocks])


def test_hits_in_volts_with_the_overload_at_the_force_range(tmp_path: Path) -> None:
    """Normal hits peak at half the force range; the overload (hit 3 here) is clipped at the DAQ's 10 V."""
    path = _test_file(tmp_path, overload=3, double_hit=1, lead_in_s=0.5)
    backend = make_daq_backend(
        DaqBackendKind.HAMMER,
        path=str(path),
        sample_rate_hz=FS,
        n_channels=7,
        chunk_samples=1280,
        calibrations=_calibrations(),
        realtime=False,
    )
    assert isinstance(backend, SimHammerBackend)
    volts = _play(backend)
    assert volts.shape == (round((0.5 + 4 * 0.3) * FS), 7)
    lead = round(0.5 * FS)
    assert np.abs(volts[:lead, 0]).max() < 0.05  # noise only before the first hit
    n = round(0.3 * FS)
    peaks = [np.abs(volts[lead + k * n : lead + (k + 1) * n, 0]).max() for k in range(4)]
    assert peaks[3] == pytest.approx(10.0, rel=1e-9)
    assert all(4.0 < p < 5.5 for p in peaks[:3]), peaks
    assert np.count_nonzero(np.abs(volts[:, 0]) >= 0.999 * 10.0) >= 1  # what the DAQ counts as clipped
    assert np.abs(volts[:, 1:]).max() < 10.0  # responses within range (their clip is the hit's own flat top)


def test_the_backend_refuses_a_daq_that_does_not_fit_the_test(tmp_path: Path) -> None:
    path = _test_file(tmp_path, points=['1+Z', '2+Z'])
    backend = SimHammerBackend(str(path), FS, 4, 1280, _calibrations(3), realtime=False)
    with pytest.raises(DriverError, match='the DAQ has 4 channels, the test needs 3'):
        backend.start()
    wrong = [ChannelCalibration('mic', 'Pa', 0.05), *_calibrations(2)[1:]]
    with pytest.raises(DriverError, match="channel 0 'mic' must be the force in N"):
        SimHammerBackend(str(path), FS, 3, 1280, wrong, realtime=False).start()
    with pytest.raises(DriverError, match='needs replay_path'):
        SimHammerBackend('', FS, 3, 1280, _calibrations(2), realtime=False).start()


@pytest.mark.parametrize(
    ('fields', 'message'),
    [
        ({'format': 'other'}, "format must be 'brake-bench-hammer-test'"),
        ({'colour': 'red'}, "unknown fields \\['colour'\\]"),
        ({'component': 'rotor'}, "component = 'rotor' is not one of"),
        ({'hits': 0}, 'hits = 0 is out of range'),
        ({'hit_interval_s': 0.01}, 'hit_interval_s = 0.01 is out of range'),
        ({'noise': -1.0}, 'noise = -1.0 is out of range'),
        ({'points': ['9+Z']}, "points \\['9\\+Z'\\] are not points of the pad test"),
    ],
)
def test_bad_test_files_are_named_by_field(tmp_path: Path, fields: dict, message: str) -> None:
    path = _test_file(tmp_path, **fields)
    with pytest.raises(DriverError, match=message):
        SimHammerBackend(str(path), FS, 7, 1280, _calibrations(), realtime=False).start()


def test_a_relative_model_path_is_taken_from_the_test_files_folder(tmp_path: Path) -> None:
    assert HammerTest.load(_test_file(tmp_path, model='b.yaml')).model == str(tmp_path / 'b.yaml')
