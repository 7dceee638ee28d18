"""docs/language.md, the language reference, shows only code that colc really accepts.

Every fenced block of the page is read:

- ```commonlang: a whole .commonlang file (it starts with `script`). It is
  compiled with colc's real front end (pipeline.compile_file on a temporary
  file, against the shipped robots) and must give no error; warnings are allowed.
- ```commonlang-error: a whole file that must give at least one error.
- A ```text block that follows one of those, with only blank lines between, is
  colc's output for it. Apart from command lines (`$ ...`) and summary lines
  (`colc: ...`) it must be exactly the diagnostics compile_file reports, rendered
  as `colc check` prints them (gcc style: position, source line, caret, notes).
  Every error example has one, so that it cannot pass by failing for a reason
  other than the one the page shows.
"""

from __future__ import annotations

import re
import textwrap
from dataclasses import dataclass
from pathlib import Path

import pytest
from colc_testing import ROOT

from commonlang.diagnostics import CompileError, Severity, render
from commonlang.driver import compile_file

PAGE = ROOT / "docs" / "language.md"
EXAMPLE_FILE = "example.commonlang"       # the name the page's outputs show
KINDS = ("commonlang", "commonlang-error")
_FENCE = re.compile(r"^(\s*)```(\S*)\s*$")


@dataclass
class Block:
    info: str       # the fence's info string: 'commonlang', 'text', ...
    line: int       # 1-based line of the opening fence in the page
    end: int        # 1-based line of the closing fence
    text: str


def fenced_blocks(page: str) -> list:
    """Every fenced block of a Markdown page, in order."""
    lines = page.split("\n")
    blocks, i = [], 0
    while i < len(lines):
        opening = _FENCE.match(lines[i])
        if not opening:
            i += 1
            continue
        j = i + 1
        while j < len(lines) and lines[j].strip() != "```":
            j += 1
        assert j < len(lines), f"docs/language.md:{i + 1}: a fenced block is not closed"
        body = textwrap.dedent("\n".join(lines[i + 1:j]))
        blocks.append(Block(opening.group(2), i + 1, j + 1, body))
        i = j + 1
    return blocks


def examples():
    """(example block, the output block right after it or None) for every example."""
    page = PAGE.read_text(encoding="utf-8")
    lines = page.split("\n")
    blocks = fenced_blocks(page)
    found = []
    for index, block in enumerate(blocks):
        if not block.info.startswith("commonlang"):
            continue
        output = None
        if index + 1 < len(blocks):
            after = blocks[index + 1]
            between = lines[block.end:after.line - 1]
            if after.info == "text" and not any(line.strip() for line in between):
                output = after
        found.append((block, output))
    return found


EXAMPLES = examples()


def diagnostics_of(block, tmp_path, monkeypatch):
    """Compile the block as a file of its own; every diagnostic, errors included."""
    (tmp_path / EXAMPLE_FILE).write_text(block.text + "\n", encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    try:
        return compile_file(EXAMPLE_FILE).diagnostics
    except CompileError as exc:
        return exc.diagnostics


def rendered(diagnostics) -> str:
    """The diagnostics as `colc check` prints them, without colour or summary."""
    out = []
    for diag in diagnostics:
        lines = None
        if diag.file and diag.line:
            try:
                lines = Path(diag.file).read_text(encoding="utf-8",
                                                  errors="replace").split("\n")
            except OSError:
                pass
        out.append(render(diag, lines, colour=False))
    return "\n".join(out)


def shown(output) -> str:
    """What an output block says colc printed, less command and summary lines."""
    kept = [line for line in output.text.split("\n")
            if not line.startswith(("$ ", "colc: "))]
    return "\n".join(kept).strip("\n")


def test_the_page_has_examples_of_both_kinds_and_no_unchecked_ones():
    kinds = [block.info for block, _ in EXAMPLES]
    assert "commonlang" in kinds and "commonlang-error" in kinds
    for block, _ in EXAMPLES:
        assert block.info in KINDS, (
            f"docs/language.md:{block.line}: unknown fence '{block.info}' "
            f"(use one of {', '.join(KINDS)})")
        assert block.text.startswith("script"), (
            f"docs/language.md:{block.line}: a CommonLang example is a whole file that "
            "starts with `script` (a fragment would not be checked)")


@pytest.mark.parametrize("block, output", EXAMPLES,
                         ids=[f"{b.info}-line{b.line}" for b, _ in EXAMPLES])
def test_example_compiles_as_the_page_says(block, output, tmp_path, monkeypatch):
    where = f"docs/language.md:{block.line}"
    diagnostics = diagnostics_of(block, tmp_path, monkeypatch)
    errors = [d for d in diagnostics if d.severity is Severity.ERROR]
    if block.info == "commonlang":
        assert not errors, f"{where}: the example does not compile:\n{rendered(errors)}"
    else:
        assert errors, f"{where}: the error example compiles without an error"
        assert output is not None, (
            f"{where}: an error example is followed by a ```text block with the errors "
            f"it gives:\n{rendered(diagnostics)}")
    if output is not None:
        assert shown(output) == rendered(diagnostics), (
            f"docs/language.md:{output.line}: colc's output differs from the page; "
            f"it is:\n{rendered(diagnostics)}")


def test_readme_points_at_the_language_reference():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert "docs/language.md" in readme
    assert "../shared/LANGUAGE.md" not in readme
