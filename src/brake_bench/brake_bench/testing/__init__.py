"""Test support shared by every package's tests: DDS isolation, nodes as real processes, a probe node."""

from brake_bench.testing.domain import claim_domain_id
from brake_bench.testing.nodes import NodeLauncher, write_params_file
from brake_bench.testing.probe import Collector, RosProbe

__all__ = ['Collector', 'NodeLauncher', 'RosProbe', 'claim_domain_id', 'write_params_file']
