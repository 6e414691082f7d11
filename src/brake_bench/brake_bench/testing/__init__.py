"""Test support shared by every package's tests: DDS isolation, nodes as real processes, a probe node.

Fixtures (repo-root conftest.py): `ros` (RosProbe, one per test), `nodes` (NodeLauncher: nodes.start(module, name,
params={...}) runs `python -m module --ros-args -r __node:=name --params-file ...`), `repo_root`.
Nodes themselves should end their module with `sys.exit(run_node(MyNode))` from brake_bench_ros, which gives a
clean exit 0 and a call of the node's close() on SIGINT/SIGTERM, and take topic names and QoS from
brake_bench_ros.Topics / QOS_SIGNAL / QOS_EVENTS / QOS_STATE.
"""

from brake_bench.testing.domain import claim_domain_id
from brake_bench.testing.nodes import NodeLauncher, write_params_file
from brake_bench.testing.probe import Collector, RosProbe

__all__ = ['Collector', 'NodeLauncher', 'RosProbe', 'claim_domain_id', 'write_params_file']
