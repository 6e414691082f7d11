"""`brake-bench status`: the bench controller's state, run, step and progress, in one line."""

from __future__ import annotations

import argparse

HELP = "Print the bench controller's state, run, step and progress."


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """`status` has no options."""


def run(_args: argparse.Namespace) -> int:
    """Print one status line; 1 when the controller does not answer."""
    from brake_bench.campaign.session import BenchSession
    from brake_bench_msgs.srv import GetBenchStatus
    from brake_bench_ros import Topics

    session = BenchSession()
    try:
        s = session.call(Topics.GET_STATUS, GetBenchStatus, GetBenchStatus.Request()).status
    finally:
        session.close()
    step = f'step {s.step_index + 1}/{s.step_count}' if s.step_count else 'no step'
    print(
        f'{s.state_name}  run {s.run_id or "-"}  matrix {s.matrix_name or "-"}  {step}  '
        f'{100 * s.progress:.1f} %  {s.speed_setpoint_rpm:.1f} rpm  {s.pressure_setpoint_bar:.2f} bar  {s.message}'
    )
    return 0
