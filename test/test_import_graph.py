"""The packages' imports point one way: no package imports one above it, and none reaches back in a cycle."""

from __future__ import annotations

import ast
import graphlib
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / 'src'
PACKAGES = sorted(p.name for p in SRC.iterdir() if (p / p.name / '__init__.py').is_file())


def _imported(path: Path) -> set[str]:
    """The workspace packages one file imports, lazily or not."""
    found: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names = [node.module]
        else:
            continue
        found |= {n.split('.')[0] for n in names} & set(PACKAGES)
    return found


def _imports(package: str) -> set[str]:
    """The workspace packages that `package`'s own modules (tests aside) import, lazily or not."""
    found: set[str] = set()
    for path in (SRC / package / package).rglob('*.py'):
        found |= _imported(path)
    return found - {package}


def _tests_importing(package: str, imported: str, src: Path = SRC) -> list[str]:
    """The test files of `package` that import `imported` (modules run as nodes by name count too)."""
    found = []
    for path in sorted((src / package / 'test').rglob('*.py')):
        run_by_name = any(
            isinstance(n, ast.Constant) and isinstance(n.value, str) and n.value.startswith(f'{imported}.')
            for n in ast.walk(ast.parse(path.read_text()))
        )
        if imported in _imported(path) or run_by_name:
            found.append(str(path.relative_to(src)))
    return found


def test_the_import_graph_has_no_cycle() -> None:
    graph = {p: _imports(p) for p in PACKAGES}
    order = list(graphlib.TopologicalSorter(graph).static_order())  # raises CycleError on a cycle
    assert set(order) >= set(PACKAGES)


def test_the_lower_packages_stay_below() -> None:
    assert _imports('bench_config') == set()
    assert _imports('brake_bench_ros') <= {'bench_config'}
    assert not _imports('cea_predictor') & {'squeal_detector', 'gap_diagnosis', 'brake_bench'}
    assert all('brake_bench' not in _imports(p) for p in PACKAGES)


def test_no_lower_package_test_imports_the_application() -> None:
    """Only brake_bench's own tests and the workspace's test/ folder may use brake_bench (its CLI, its testing)."""
    lower = [p for p in PACKAGES if p != 'brake_bench' and (SRC / p / 'test').is_dir()]
    assert lower, 'no package tests found'
    offenders = [f for p in lower for f in _tests_importing(p, 'brake_bench')]
    assert offenders == []
    assert 'brake_bench' not in _imported(SRC.parent / 'conftest.py')  # the conftest every package's tests load


def test_the_check_finds_a_test_that_imports_the_application(tmp_path: Path) -> None:
    """The check above can fail: a lower package's test importing brake_bench is found."""
    package = tmp_path / 'squeal_detector' / 'test'
    package.mkdir(parents=True)
    (package / 'test_x.py').write_text('def test_x():\n    from brake_bench.cli import main\n')
    (package / 'test_y.py').write_text("def test_y(nodes):\n    nodes.start('brake_bench.nodes.player', 'p')\n")
    (package / 'test_z.py').write_text('import brake_bench_ros.testing\n')
    found = _tests_importing('squeal_detector', 'brake_bench', tmp_path)
    assert found == ['squeal_detector/test/test_x.py', 'squeal_detector/test/test_y.py']
