"""Tests of the record and play commands' node arguments and refusals."""

from __future__ import annotations

import argparse
from pathlib import Path

from brake_bench.cli import main
from brake_bench.commands import play, record


def _parse(module, argv: list[str]) -> argparse.Namespace:
    parser = argparse.ArgumentParser()
    module.add_arguments(parser)
    return parser.parse_args(argv)


def test_record_arguments_become_recorder_parameters(tmp_path: Path) -> None:
    """--out, --split-s, --topics and --sim-time map onto the recorder node's parameters."""
    args = _parse(
        record,
        [
            '--out',
            str(tmp_path / 'r'),
            '--split-s',
            '2',
            '--topics',
            '/bench/audio, /diagnostics',
            '--sim-time',
            '--config',
            str(tmp_path / 'none.yaml'),
        ],
    )
    ros = record.recorder_ros_args(args)
    assert ros[:3] == ['--ros-args', '-r', '__node:=bench_recorder']
    assert '--params-file' not in ros  # a missing config file is not passed
    assert f'output:={(tmp_path / "r").resolve()}' in ros
    assert 'split_s:=2.0' in ros
    assert 'topics:=[/bench/audio,/diagnostics]' in ros
    assert 'use_sim_time:=true' in ros


def test_record_refuses_bad_split(tmp_path: Path) -> None:
    """A split period that is not positive is refused before anything starts."""
    assert main(['record', '--out', str(tmp_path / 'r'), '--split-s', '0']) == 2
    assert not (tmp_path / 'r').exists()


def test_play_arguments_become_player_parameters(tmp_path: Path) -> None:
    """The bag path, rate, topic list, clock switch and wait list map onto the player node's parameters."""
    args = _parse(
        play,
        [
            str(tmp_path / 'bag'),
            '--rate',
            '4',
            '--topics',
            '/bench/audio',
            '--no-clock',
            '--wait-for',
            '/bench/audio,/bench/vibration',
        ],
    )
    ros = play.player_ros_args(args)
    assert f'bag:={(tmp_path / "bag").resolve()}' in ros
    assert 'rate:=4.0' in ros
    assert 'topics:=[/bench/audio]' in ros
    assert 'publish_clock:=false' in ros
    assert 'wait_for_subscribers:=["/bench/audio","/bench/vibration"]' in ros


def test_play_refuses_bad_rate_and_missing_bag(tmp_path: Path) -> None:
    """Rate <= 0 and a path that is no recording are refused with exit code 2."""
    assert main(['play', str(tmp_path), '--rate', '0']) == 2
    assert main(['play', str(tmp_path / 'nothing')]) == 2
