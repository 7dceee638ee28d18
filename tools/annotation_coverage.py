"""How many of colc's public functions carry their types in full, per package.

    python tools/annotation_coverage.py            (a table: package, public, annotated, %)
    python tools/annotation_coverage.py --list     (and every function still missing some)

A public function is a `def` at a module's top level or in a class body (classes
nested in classes too) whose name and whose classes' names have no leading
underscore; functions inside functions are the enclosing function's business, and a
private class's methods are not reachable as API. It is fully annotated when every
parameter has a type -- `self`/`cls`, the first of a method that is not a
staticmethod, aside -- and so does the return. The package of a module is its folder
under commonlang/ (a module directly in it counts as `commonlang`) or its plug-in's
import package; the Python service layer's runtime pieces (code the back end emits)
are left out, as mypy and ruff leave them out.

tests/architecture/test_annotations.py holds the floor this figure may not fall below.
"""

from __future__ import annotations

import argparse
import ast
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
# the trees that are measured, and the folders in them that are not Python modules
# of the host (emitted code; the micro:bit's MicroPython board code)
TREES = ("commonlang", "plugins")
LEFT_OUT = ("commonlang/backends/python/runtime/", "colc_microbit/board/")


@dataclass(frozen=True)
class PublicFunction:
    package: str
    path: str   # relative to the repository root
    line: int
    name: str   # Class.method or function
    annotated: bool


def _is_public(name: str) -> bool:
    return not name.startswith("_")


def _fully_annotated(function: ast.FunctionDef | ast.AsyncFunctionDef, method: bool) -> bool:
    arguments = function.args
    positional = [*arguments.posonlyargs, *arguments.args]
    static = any(isinstance(d, ast.Name) and d.id == "staticmethod"
                 for d in function.decorator_list)
    if method and not static and positional:
        positional = positional[1:]   # self or cls: its type is the class
    every = [*positional, *arguments.kwonlyargs]
    every += [a for a in (arguments.vararg, arguments.kwarg) if a is not None]
    return function.returns is not None and all(a.annotation is not None for a in every)


def _functions(body: list[ast.stmt], prefix: str, method: bool
               ) -> Iterator[tuple[str, ast.FunctionDef | ast.AsyncFunctionDef, bool]]:
    for node in body:
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and _is_public(node.name):
            yield prefix + node.name, node, method
        elif isinstance(node, ast.ClassDef) and _is_public(node.name):
            yield from _functions(node.body, f"{prefix}{node.name}.", True)
        elif isinstance(node, (ast.If, ast.Try)):
            # definitions under `if sys.version_info ...:` or `try: ... except ImportError`
            for block in (node.body, node.orelse, *(h.body for h in getattr(node, "handlers", ()))):
                yield from _functions(block, prefix, method)


def package_of(path: Path) -> str:
    parts = path.relative_to(ROOT).parts
    if parts[0] == "plugins":
        return parts[2]   # plugins/colc-raspberrypi/colc_raspberrypi/...
    return f"commonlang.{parts[1]}" if len(parts) > 2 else "commonlang"


def modules() -> list[Path]:
    found = []
    for tree in TREES:
        for path in sorted((ROOT / tree).rglob("*.py")):
            relative = path.relative_to(ROOT).as_posix()
            if not any(piece in relative for piece in LEFT_OUT):
                found.append(path)
    return found


def public_functions() -> list[PublicFunction]:
    found = []
    for path in modules():
        tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
        for name, node, method in _functions(tree.body, "", False):
            found.append(PublicFunction(package_of(path), path.relative_to(ROOT).as_posix(),
                                        node.lineno, name, _fully_annotated(node, method)))
    return found


def coverage(functions: list[PublicFunction]) -> tuple[int, int]:
    """(public functions, fully annotated ones)."""
    return len(functions), sum(f.annotated for f in functions)


def _percent(annotated: int, public: int) -> str:
    return f"{100 * annotated / public:5.1f}" if public else "    -"


def report(functions: list[PublicFunction], listing: bool) -> str:
    packages = sorted({f.package for f in functions})
    width = max(len(p) for p in [*packages, "package"])

    def row(label: str, public: int, annotated: int) -> str:
        return f"{label:<{width}}  {public:6}  {annotated:9}  {_percent(annotated, public)}"

    lines = [f"{'package':<{width}}  public  annotated      %"]
    lines += [row(p, *coverage([f for f in functions if f.package == p])) for p in packages]
    lines.append(row("all", *coverage(functions)))
    if listing:
        missing = [f for f in functions if not f.annotated]
        if missing:
            lines.append("")
        lines += [f"{f.path}:{f.line}: {f.name}" for f in missing]
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--list", action="store_true",
                        help="list every public function that is not fully annotated")
    print(report(public_functions(), parser.parse_args().list))


if __name__ == "__main__":
    main()
