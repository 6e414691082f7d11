"""ros2 launch on a system install: the launch file parses and takes its nodes from config/bench.yaml."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest
import yaml

from brake_bench.bringup import load_bringup
from brake_bench.errors import BenchError
from brake_bench.launch_nodes import LIVE_BRIDGE, entry_point, launch_nodes
from brake_bench_ros.processes import NodeSpec

PACKAGE_DIR = Path(__file__).resolve().parents[1]
LAUNCH_FILE = PACKAGE_DIR / 'launch' / 'bench.launch.py'


def test_the_launch_file_parses_and_builds_its_nodes_from_the_helper() -> None:
    tree = ast.parse(LAUNCH_FILE.read_text(), filename=str(LAUNCH_FILE))
    functions = {n.name for n in tree.body if isinstance(n, ast.FunctionDef)}
    assert 'generate_launch_description' in functions
    imports = {(n.module, a.name) for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) for a in n.names}
    assert ('brake_bench.launch_nodes', 'launch_nodes') in imports
    assert ('launch_ros.actions', 'Node') in imports
    arguments = [
        n.args[0].value
        for n in ast.walk(tree)
        if isinstance(n, ast.Call) and getattr(n.func, 'id', '') == 'DeclareLaunchArgument'
    ]
    assert arguments == ['config', 'live', 'use_sim_time']


def test_the_nodes_are_the_bring_up_list_of_bench_yaml_with_their_console_scripts(repo_root: Path) -> None:
    config = repo_root / 'config' / 'bench.yaml'
    nodes = launch_nodes(config)
    assert [n.name for n in nodes] == [s.name for s in load_bringup(config).nodes]
    by_name = {n.name: (n.package, n.executable) for n in nodes}
    assert by_name['bench_drivers'] == ('brake_bench_drivers', 'bench_drivers')
    assert by_name['squeal_detector'] == ('squeal_detector', 'detector')
    assert by_name['bench_controller'] == ('brake_bench', 'controller')
    live = launch_nodes(config, live=True)
    assert live[-1] == entry_point(LIVE_BRIDGE)
    assert (live[-1].package, live[-1].executable) == ('bench_live', 'bridge')
    sections = yaml.safe_load(config.read_text())
    assert all(n.name in sections for n in live)  # every launched node has its parameter section


def test_a_node_without_a_console_script_is_named() -> None:
    with pytest.raises(BenchError, match=r"node 'odd': package 'brake_bench' has no console script 'bringup'"):
        entry_point(NodeSpec('odd', 'brake_bench.bringup'))
    with pytest.raises(BenchError, match=r"package 'no_such_pkg' is not installed"):
        entry_point(NodeSpec('gone', 'no_such_pkg.nodes.x'))


def test_config_and_the_launch_file_are_installed_to_the_share_directory(repo_root: Path) -> None:
    from ament_index_python.packages import get_package_share_directory

    share = Path(get_package_share_directory('brake_bench'))
    assert (share / 'launch' / 'bench.launch.py').read_text() == LAUNCH_FILE.read_text()
    for source in sorted((repo_root / 'config').rglob('*')):
        if source.is_file() and not source.name.startswith('.'):
            installed = share / 'config' / source.relative_to(repo_root / 'config')
            assert installed.read_bytes() == source.read_bytes(), installed
