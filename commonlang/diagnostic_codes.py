"""The registry of diagnostic codes: what `E0201` means, for `colc explain`, the
language server's links and the tests.

Each code has one Markdown file, commonlang/explanations/CODE.md, as rustc keeps
its error codes: a first line `# E0201: unknown variable` (the code's one-line
title), paragraphs saying what is wrong and how to mend it, and examples as fenced
blocks whose info string names the language and `wrong` or `right`:

    ```commonlang wrong
    ...
    ```

A whole robot file names itself after the kind: ```` ```xml wrong Porter.xml ````.
tests/test_diagnostic_codes.py runs every CommonLang example through the
compiler and reads every robot file example as colc reads robot files: a wrong one
must produce its code, a right one must go through without it.
A code starts with E (an error) or W (a warning), then two digits for the stage
(00 files, 01 syntax, 02 names, 03 types and values, 04 robot files, 05 targets and
settings, 06 goals, 07 simulation, 08 firmware and deployment, 09 fleet files,
10 migration, 11 sweeps) and two for the problem. A code is never reused for another problem.
"""

from __future__ import annotations

import difflib
import re
from dataclasses import dataclass
from functools import cache
from pathlib import Path

EXPLANATIONS = Path(__file__).parent / "explanations"
CODE = re.compile(r"[EW]\d{4}")
_TITLE = re.compile(r"# ([EW]\d{4}): (.+)")
_FENCE = re.compile(r"^```([a-z]+) (wrong|right)(?: ([\w.-]+))?\n(.*?)^```$", re.M | re.S)


class UnknownCode(LookupError):
    """A code the registry does not have; the message names the closest ones."""

    def __init__(self, code: str) -> None:
        close = difflib.get_close_matches(code.upper(), codes(), n=3, cutoff=0.6)
        hint = f"; did you mean {' or '.join(close)}?" if close else \
            " (colc explain lists every code)"
        super().__init__(f"no diagnostic code '{code}'{hint}")
        self.code = code


@dataclass(frozen=True)
class Example:
    """One example of an explanation: `text` in `language`, `wrong` or `right`, and
    the name of the file it is (a robot file's), or ""."""

    language: str
    kind: str
    text: str
    file: str = ""


@dataclass(frozen=True)
class Explanation:
    """A code's title, its whole Markdown text and its examples."""

    code: str
    title: str
    text: str
    examples: tuple[Example, ...]
    path: Path

    @property
    def severity(self) -> str:
        return "error" if self.code.startswith("E") else "warning"


def codes() -> list[str]:
    """Every code the registry explains, in order."""
    return sorted(p.stem for p in EXPLANATIONS.glob("*.md") if CODE.fullmatch(p.stem))


def explanation(code: str) -> Explanation:
    """The explanation of `code` (any case); UnknownCode when there is none."""
    code = code.strip().upper()
    if not CODE.fullmatch(code) or code not in codes():
        raise UnknownCode(code)
    return _read(code)


@cache
def _read(code: str) -> Explanation:
    path = EXPLANATIONS / f"{code}.md"
    text = path.read_text(encoding="utf-8")
    title = _TITLE.match(text.split("\n", 1)[0])
    if title is None or title.group(1) != code:
        raise ValueError(f"{path}: the first line must be '# {code}: TITLE'")
    examples = tuple(Example(m.group(1), m.group(2), m.group(4), m.group(3) or "")
                     for m in _FENCE.finditer(text))
    return Explanation(code, title.group(2).strip(), text, examples, path)


def title(code: str) -> str:
    """The one-line title of `code`, or "" when the registry lacks it."""
    try:
        return explanation(code).title
    except UnknownCode:
        return ""
