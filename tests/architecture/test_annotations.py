"""The share of colc's public functions whose every parameter and return carry a type
(tools/annotation_coverage.py measures it; run it with --list for the rest) may only
rise. FLOOR is the figure reached: raise it when annotating more, never lower it --
a new public function comes typed. Packages that are complete are held by mypy's
disallow_untyped_defs instead (pyproject.toml); this floor covers the whole."""

from __future__ import annotations

import importlib.util
import sys

from colc_testing import ROOT

# per cent of the public functions of commonlang/ and plugins/ that are fully annotated
FLOOR = 96.8

_spec = importlib.util.spec_from_file_location(
    "annotation_coverage", ROOT / "tools" / "annotation_coverage.py")
annotation_coverage = importlib.util.module_from_spec(_spec)
sys.modules["annotation_coverage"] = annotation_coverage   # its dataclass looks itself up there
_spec.loader.exec_module(annotation_coverage)


def test_annotated_share_of_public_functions_does_not_fall():
    functions = annotation_coverage.public_functions()
    public, annotated = annotation_coverage.coverage(functions)
    share = 100 * annotated / public
    missing = [f"{f.path}:{f.line}: {f.name}" for f in functions if not f.annotated]
    assert share >= FLOOR, (f"{share:.1f} % of {public} public functions fully annotated, "
                            f"below the floor of {FLOOR} %; not annotated:\n"
                            + "\n".join(missing))


def test_the_measure_sees_what_a_signature_lacks():
    # the measure itself: a method's self is free, a missing return or parameter is not
    import ast
    source = ("def typed(a: int, *rest: str, **named: bool) -> None: ...\n"
              "def no_return(a: int): ...\n"
              "class Thing:\n"
              "    def method(self, a: int) -> int: ...\n"
              "    @staticmethod\n"
              "    def static(a) -> int: ...\n"
              "    def _private(self, a): ...\n"
              "def _private(a): ...\n")
    found = {name: annotation_coverage._fully_annotated(node, method)
             for name, node, method in annotation_coverage._functions(
                 ast.parse(source).body, "", False)}
    assert found == {"typed": True, "no_return": False, "Thing.method": True,
                     "Thing.static": False}
