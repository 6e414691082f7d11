"""The packages' imports point one way: no package imports one above it, and none reaches back in a cycle."""

from __future__ import annotations

import ast
import graphlib
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / 'src'
PACKAGES = sorted(p.name for p in SRC.iterdir() if (p / p.name / '__init__.py').is_file())


def _imports(package: str) -> set[str]:
    """The workspace packages that `package`'s own modules (tests aside) import, lazily or not."""
    found: set[str] = set()
    for path in (SRC / package / package).rglob('*.py'):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                names = [node.module]
            else:
                continue
            found |= {n.split('.')[0] for n in names} & set(PACKAGES)
    return found - {package}


def test_the_import_graph_has_no_cycle() -> None:
    graph = {p: _imports(p) for p in PACKAGES}
    order = list(graphlib.TopologicalSorter(graph).static_order())  # raises CycleError on a cycle
    assert set(order) >= set(PACKAGES)


def test_the_lower_packages_stay_below() -> None:
    assert _imports('bench_config') == set()
    assert _imports('brake_bench_ros') <= {'bench_config'}
    assert not _imports('cea_predictor') & {'squeal_detector', 'gap_diagnosis', 'brake_bench'}
    assert all('brake_bench' not in _imports(p) for p in PACKAGES)
