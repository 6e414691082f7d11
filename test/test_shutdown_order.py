"""`brake-bench up` stops in order: the controller first, with the release confirmed by the drivers, then the drivers.

The same order on Ctrl-C and when a node dies. Run on the simulated bench (sim time), driven as an operator would.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from sensor_msgs.msg import FluidPressure

from bench_config.limits import load_limits
from brake_bench.campaign.session import BenchSession, prepare_params
from brake_bench_ros.testing import RosProbe, wait_until

pytestmark = pytest.mark.dds

REPO = Path(__file__).resolve().parents[1]


def _long_hold(folder: Path) -> str:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / 'long_hold.yaml').write_text(
        yaml.safe_dump(
            {
                'name': 'long_hold',
                'defaults': {'settle_time_s': 0.5, 'settle_tolerance_rpm': 3.0, 'hold_s': 300.0},
                'steps': [{'speed_rpm': 45, 'pressure_bar': 3.0}],
            }
        )
    )
    return 'long_hold'


def _wait_holding(session: BenchSession, run_id: str, timeout_s: float = 90.0) -> None:
    def holding() -> bool:
        states = [s.state_name for s in list(session.statuses) if s.run_id == run_id]
        assert 'HOLDING' in states or not {'DONE', 'STOPPED', 'FAULT'} & set(states), states
        return 'HOLDING' in states

    wait_until(holding, timeout_s, f'run {run_id} to reach HOLDING')


def _child_pid(parent: int, marker: str) -> int:
    """The pid of the child process of `parent` whose command line holds marker (from /proc)."""
    children = Path(f'/proc/{parent}/task/{parent}/children').read_text().split()
    for pid in map(int, children):
        if marker in Path(f'/proc/{pid}/cmdline').read_bytes().replace(b'\0', b' ').decode():
            return pid
    msg = f'no child of {parent} runs {marker}'
    raise AssertionError(msg)


@pytest.mark.parametrize('trigger', ['sigint', 'recorder_dies'])
def test_up_releases_the_brake_before_the_drivers_stop(tmp_path: Path, ros: RosProbe, trigger: str) -> None:
    """Mid-hold (3 bar): the last pressure the drivers report is at or below the released threshold."""
    threshold = load_limits().released_below_bar
    nodes = ['bench_drivers', 'bench_controller'] + (['bench_recorder'] if trigger == 'recorder_dies' else [])
    params, _ = prepare_params(
        REPO / 'config' / 'bench.yaml',
        tmp_path / 'bench',
        rate=2.0,
        seed=0,
        overrides={'bench_controller': {'matrix_dirs': [str(tmp_path / 'matrices')]}},
    )
    pressure = ros.subscribe('/bench/pressure', FluidPressure)
    command = [sys.executable, '-m', 'brake_bench.cli', 'up', '--config', str(params), '--only', ','.join(nodes)]
    up = subprocess.Popen(
        [*command, '--sim-time', '--log-dir', str(tmp_path / 'logs')],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=dict(os.environ),
    )
    session = BenchSession(ros.node)
    try:
        run_id = session.start(_long_hold(tmp_path / 'matrices'), f'shutdown_{trigger}', ready_timeout_s=90.0)
        _wait_holding(session, run_id)
        pressure.wait_for(lambda ms: bool(ms) and ms[-1].fluid_pressure > 2.5e5, timeout=60.0)
        if trigger == 'sigint':
            up.send_signal(signal.SIGINT)
        else:
            os.kill(_child_pid(up.pid, '__node:=bench_recorder'), signal.SIGKILL)
        out, err = up.communicate(timeout=120)
    finally:
        session.close()
        if up.poll() is None:
            up.kill()
            up.communicate()
    assert up.returncode == (0 if trigger == 'sigint' else 1), err
    last_bar = pressure.messages[-1].fluid_pressure / 1e5
    print(f'{trigger}: last pressure reported before the drivers exited {last_bar:.3f} bar')
    assert last_bar <= threshold, f'last reported pressure {last_bar:.3f} bar > {threshold} bar\n{out}\n{err}'
    confirmed = 'bench_controller exited after confirming the release (last pressure reported by the drivers'
    assert confirmed in out, out + err
    assert out.index(confirmed) < out.index('brake-bench up: stopped (')
    assert 'bench_controller: 0' in out and 'bench_drivers: 0' in out, out
    drivers_log = (tmp_path / 'logs' / 'bench_drivers.log').read_text()
    assert 'release frames sent on close: 0 bar, 0 rpm' in drivers_log
    controller_log = (tmp_path / 'logs' / 'bench_controller.log').read_text()
    assert 'shutting down: release confirmed: the drivers report' in controller_log
