"""The house's shape, checked: the layer contracts (pyproject.toml's
[tool.importlinter], run by the real `lint-imports`), no two modules importing each
other, and every platform -- the shipped ones and the plug-ins in plugins/ --
importing nothing of colc but the plug-in SDK (commonlang.platform).

Imports inside functions count as much as those at the top of a module: both are
found by walking every import statement of the source."""

from __future__ import annotations

import ast
import shutil
import subprocess
from pathlib import Path

import pytest

from colc_testing import ROOT

SDK = "commonlang.platform"
PLATFORMS = ROOT / "commonlang" / "platforms"
PLUGINS = ROOT / "plugins"


def imports_of(path: Path, package: str) -> list[tuple[int, str]]:
    """(line, module) of every import in a file, relative ones resolved against the
    file's own package."""
    found = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
        if isinstance(node, ast.Import):
            found += [(node.lineno, alias.name) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[:len(package.split(".")) - node.level + 1]
                module = ".".join(base + ([node.module] if node.module else []))
            else:
                module = node.module or ""
            found.append((node.lineno, module))
    return found


def foreign_imports(folder: Path, own: str, root: Path = ROOT) -> list[str]:
    """'file:line: module' for every import of colc, in the platform package `own`
    under `folder`, that is neither the SDK nor the platform itself."""
    bad = []
    for path in sorted(folder.rglob("*.py")):
        package = ".".join(path.relative_to(folder.parent).with_suffix("").parts[:-1])
        for line, module in imports_of(path, package):
            inside_colc = module == "commonlang" or module.startswith("commonlang.")
            allowed = module == SDK or module.startswith(SDK + ".") or \
                module == own or module.startswith(own + ".")
            if inside_colc and not allowed:
                bad.append(f"{path.relative_to(root)}:{line}: {module}")
    return bad


def platform_packages():
    shipped = [(PLATFORMS / name, f"commonlang.platforms.{name}")
               for name in sorted(p.name for p in PLATFORMS.iterdir()
                                  if (p / "__init__.py").is_file())]
    plugins = [(package, package.name) for plugin in sorted(PLUGINS.iterdir())
               for package in sorted(plugin.iterdir()) if (package / "__init__.py").is_file()]
    return shipped + plugins


@pytest.mark.parametrize("folder, own", platform_packages(),
                         ids=[own for _, own in platform_packages()])
def test_a_platform_imports_only_the_sdk(folder, own):
    assert foreign_imports(folder, own) == []


def test_the_platform_check_sees_a_foreign_import_even_inside_a_function(tmp_path):
    # the check itself, on a plug-in that reaches past the SDK in a function body
    package = tmp_path / "colc_sneaky"
    package.mkdir()
    (package / "__init__.py").write_text("")
    (package / "simulator.py").write_text(
        "from commonlang.platform.simulator import Simulator\n"
        "from . import helpers\n\n"
        "def run():\n    from commonlang.sim.fleet import run_fleet\n    return run_fleet\n")
    found = foreign_imports(package, "colc_sneaky", root=tmp_path)
    assert found == ["colc_sneaky/simulator.py:5: commonlang.sim.fleet"]


def test_the_layer_contracts_hold():
    lint = shutil.which("lint-imports")
    if lint is None:
        pytest.fail("lint-imports is not installed (pip install '.[test]')")
    done = subprocess.run([lint, "--config", str(ROOT / "pyproject.toml")], cwd=ROOT,
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-2000:]
    assert "0 broken" in done.stdout


def module_imports() -> dict[str, set[str]]:
    """{module: the colc modules it imports directly}, by grimp (import-linter's
    graph builder, which reads imports inside functions as well)."""
    import grimp

    graph = grimp.build_graph("commonlang")
    return {module: graph.find_modules_directly_imported_by(module)
            for module in graph.modules}


def mutual_imports(graph) -> list[tuple[str, str]]:
    return sorted((a, b) for a, deps in graph.items() for b in deps
                  if a < b and a in graph.get(b, ()))


def test_no_two_modules_import_each_other():
    assert mutual_imports(module_imports()) == []


def test_the_mutual_import_check_finds_a_pair():
    graph = {"commonlang.a": {"commonlang.b"}, "commonlang.b": {"commonlang.a"},
             "commonlang.c": {"commonlang.a"}}
    assert mutual_imports(graph) == [("commonlang.a", "commonlang.b")]
