"""Test support for every package's ROS tests: DDS isolation, nodes as real processes, a probe node.

Fixtures (repo-root conftest.py): `ros` (RosProbe, one per test), `nodes` (NodeLauncher: nodes.start(module, name,
params={...}) runs `python -m module --ros-args -r __node:=name --params-file ...`), `repo_root`.
Here, in the ROS layer, so that any package's tests use them without importing the application (brake_bench);
tests that need the whole bench graph live in the workspace's test/ folder.
"""

from brake_bench_ros.testing.domain import claim_domain_id
from brake_bench_ros.testing.nodes import NodeLauncher, run_refusing_node, write_params_file
from brake_bench_ros.testing.probe import Collector, RosProbe, wait_until

__all__ = [
    'Collector',
    'NodeLauncher',
    'RosProbe',
    'claim_domain_id',
    'run_refusing_node',
    'wait_until',
    'write_params_file',
]
