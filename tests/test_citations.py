"""Every citation of the language reference, in the code, the robot files, the
generated programs' comments and the docs, names a place that exists: a heading or
an explicit `<a id="...">` anchor of docs/language.md, the page users have.

Citations read `docs/language.md#division-by-zero` (in the docs also
`language.md#...` and, inside the page itself, `(#...)`)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PAGE = ROOT / "docs" / "language.md"
# where citations are: the package (the platforms' target templates and robot files
# among it), the plug-ins, the examples, the studio's sources, the docs, the tests
# and golden files, the schema, the grammar, the benchmarks and tools
PLACES = ["commonlang", "plugins", "examples", "studio/web/src", "editors", "docs", "tests",
          "schema", "grammar", "bench", "tools", "README.md"]
SUFFIXES = {".py", ".md", ".toml", ".jinja", ".xml", ".commonlang", ".js", ".ino", ".txt",
            ".json", ".h", ".cpp", ".xsd", ".tx"}
_CITATION = re.compile(r"docs/language\.md#([A-Za-z0-9_-]*)")
_RELATIVE = re.compile(r"\]\(language\.md#([A-Za-z0-9_-]*)\)")
_OWN = re.compile(r"\]\(#([A-Za-z0-9_-]*)\)")
# the file the user does not have, which citations used to name
_OLD = "LANGUAGE" + ".md"


def anchors() -> set:
    """The anchors of docs/language.md: GitHub's of each heading outside code
    blocks, and the explicit `<a id="...">` ones."""
    found, fenced = set(), False
    for line in PAGE.read_text(encoding="utf-8").split("\n"):
        if line.startswith("```"):
            fenced = not fenced
        elif not fenced and line.startswith("#"):
            title = line.lstrip("#").strip().lower()
            found.add(re.sub(r"[^\w\- ]", "", title).replace(" ", "-"))
    found.update(re.findall(r'<a id="([^"]+)"></a>', PAGE.read_text(encoding="utf-8")))
    return found


def files():
    for place in PLACES:
        path = ROOT / place
        candidates = [path] if path.is_file() else sorted(path.rglob("*"))
        for candidate in candidates:
            if candidate.is_file() and candidate.suffix in SUFFIXES and \
                    "node_modules" not in candidate.parts:
                yield candidate


def citations() -> list:
    """(file:line, anchor) of every citation."""
    found = []
    for path in files():
        text = path.read_text(encoding="utf-8", errors="replace")
        patterns = [_CITATION]
        if path.parent == PAGE.parent:
            patterns.append(_RELATIVE)
        if path == PAGE:
            patterns.append(_OWN)
        for pattern in patterns:
            for match in pattern.finditer(text):
                line = text.count("\n", 0, match.start()) + 1
                found.append((f"{path.relative_to(ROOT)}:{line}", match.group(1)))
    return found


def test_there_are_citations_and_anchors():
    assert len(citations()) > 150
    assert {"division-by-zero", "missing-metamethods", "time", "precedence",
            "6-what-every-robot-does-the-same-way"} <= anchors()


def test_every_citation_names_an_anchor_of_the_language_reference():
    known = anchors()
    dangling = [f"{where}: #{anchor}" for where, anchor in citations() if anchor not in known]
    assert dangling == []


@pytest.mark.parametrize("anchor", ["", "no-such-section"])
def test_a_dangling_citation_would_be_found(anchor):
    assert anchor not in anchors()


def test_no_citation_of_a_file_the_user_does_not_have():
    stale = [str(path.relative_to(ROOT)) for path in files()
             if _OLD in path.read_text(encoding="utf-8", errors="replace")
             and path != Path(__file__).resolve()
             # it checks that the README does not link the shared copy
             and path.name != "test_language_doc.py"]
    assert stale == []
