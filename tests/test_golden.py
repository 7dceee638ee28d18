"""Golden files: every example x every target, compared with a unified diff.

Regenerate after an intended change with:  COLC_REGENERATE=1 pytest tests/test_golden.py
"""

from __future__ import annotations

import difflib
import os

import pytest
from colc_testing import EXAMPLES, FIXTURES, ROBOT_FOLDERS, ROOT

from commonlang.driver import compile_file

GOLDEN = ROOT / "tests" / "golden"
# the examples, and the forms of the original language colc reads as it did
# (docs/language.md#original-forms: single quotes, escapes, else + one statement, empty list
# elements, no loop())
SOURCES = EXAMPLES + [FIXTURES / "compat" / "OriginalForms.commonlang"]


def _library_folders() -> list[str]:
    """Where colc's own robot files are: the checkout's folders and, for an install
    that is not editable (CI), the installed packages' (longest first)."""
    from commonlang.robots.libraries import installed_libraries

    libraries, _ = installed_libraries()
    found = {str(folder) for folder in ROBOT_FOLDERS}
    found |= {str(lib.folder) for lib in libraries if lib.shipped}
    return sorted(found, key=len, reverse=True)


def normalised(text):
    """#line directives name robot files by absolute path; make them portable."""
    for folder in _library_folders():
        text = text.replace(folder, "<colc-library>")
    return text


def outputs_of(example):
    return {o.path: normalised(o.text) for o in compile_file(example).outputs}


CASES = [(example, path) for example in SOURCES for path in outputs_of(example)]


@pytest.mark.parametrize("example,path", CASES,
                         ids=[f"{e.stem}-{p.split('/')[0]}" for e, p in CASES])
def test_generated_program_matches_golden_file(example, path):
    text = outputs_of(example)[path]
    golden = GOLDEN / example.stem / path
    if os.environ.get("COLC_REGENERATE"):
        golden.parent.mkdir(parents=True, exist_ok=True)
        golden.write_text(text)
    assert golden.exists(), f"no golden file {golden}; run with COLC_REGENERATE=1"
    expected = golden.read_text()
    if text != expected:
        diff = difflib.unified_diff(expected.splitlines(True), text.splitlines(True),
                                    f"golden/{example.stem}/{path}", "generated")
        pytest.fail("generated program differs from golden file:\n" + "".join(diff))


def test_every_example_builds_for_both_shipped_targets():
    for example in SOURCES:
        targets = {o.target.name for o in compile_file(example).outputs}
        assert targets == {"arduino", "python_ev3"}, example.name


def test_output_is_deterministic():
    for example in SOURCES:
        first = outputs_of(example)
        second = outputs_of(example)
        assert first == second
