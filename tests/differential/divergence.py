"""Comparing what the back ends printed, and saying how they differ.

Every back end's observation (backends.Run.observed: console lines, then notes) is
compared line by line with every other one and with the reference model's. Nothing
is normalised beyond what docs/language.md leaves open, which backends.console_lines has
already done (Serial's "\\r\\n" is a line end); the fault line, its file name
included, is compared literally.

A divergence is classified by the back ends that disagree with the reference model
and, for each, how its first differing line differs (`kind`), so that a report can
keep one minimal reproducer per class.
"""

from __future__ import annotations

import difflib
import re
from dataclasses import dataclass

INT32 = (-2 ** 31, 2 ** 31 - 1)
_NUMBER = re.compile(r"-?\d+")
_FAULT = re.compile(r":\d+: division by zero$")
_QUOTED = re.compile(r"‘[^’]*’|'[^']*'|\"[^\"]*\"")


@dataclass
class Divergence:
    observed: dict              # name -> [line], the reference model's included
    kinds: dict                 # name of each back end the model disagrees with -> kind
    groups: list                # [[name, ...]] of identical observations
    source: str = ""

    @property
    def key(self) -> tuple:
        """Who disagrees with the model, and how: ((back end, kind), ...)."""
        return tuple(sorted(self.kinds.items()))

    @property
    def pairs(self) -> set:
        """The (back end, kind) classes this divergence belongs to: one program
        may show several bugs, one per back end; each is shrunk on its own."""
        return set(self.kinds.items())

    def summary(self) -> str:
        if not self.kinds:
            return "the back ends disagree among themselves"
        parts = [f"{name}: {kind}" for name, kind in sorted(self.kinds.items())]
        return "; ".join(parts)

    def describe(self, diff_lines=40) -> str:
        """The program, numbered, and each disagreeing back end against the model."""
        out = [f"DIVERGENCE -- {self.summary()}",
               "agreeing groups: " + " | ".join("=".join(g) for g in self.groups), "",
               "program:"]
        out += [f"{n:4} | {line}" for n, line in enumerate(self.source.splitlines(), 1)]
        reference = self.observed.get("reference", [])
        for name, lines in self.observed.items():
            if name == "reference" or lines == reference:
                continue
            diff = list(difflib.unified_diff(reference, lines, "reference model", name,
                                             lineterm="", n=2))
            if len(diff) > diff_lines:
                diff = diff[:diff_lines] + [f"... ({len(diff) - diff_lines} more diff lines)"]
            out += ["", *diff]
        return "\n".join(out)


def compare(observed: dict, source: str = "") -> Divergence | None:
    """None when every observation is the same; else the Divergence."""
    groups = []
    for name, lines in observed.items():
        for group in groups:
            if observed[group[0]] == lines:
                group.append(name)
                break
        else:
            groups.append([name])
    if len(groups) == 1:
        return None
    reference = observed.get("reference")
    kinds = {}
    if reference is not None:
        kinds = {name: kind_of(reference, lines) for name, lines in observed.items()
                 if name != "reference" and lines != reference}
    return Divergence(observed, kinds, groups, source)


def general(message: str) -> str:
    """A tool's message without what changes from program to program (names in
    quotes, numbers), so that one bug makes one class."""
    return re.sub(r"\d+(\.\d+)?", "N", _QUOTED.sub("'…'", message))


def is_fault(line: str) -> bool:
    return bool(_FAULT.search(line))


def kind_of(expected: list, actual: list) -> str:
    """How `actual` departs from `expected`, judged at its first differing line."""
    notes = [line for line in actual if line.startswith("<") and line.endswith(">")]
    if any("Traceback (most recent call last):" in line for line in actual):
        last = next((line for line in reversed(actual) if not line.startswith("<")), "")
        return f"Python exception {last.split(':')[0]}"
    if notes and not any(line == notes[0] for line in expected):
        return general(notes[0].strip("<>"))
    if sorted(expected) == sorted(actual):
        return "the same lines in another order"
    index = next((i for i, (a, b) in enumerate(zip(expected, actual)) if a != b),
                 min(len(expected), len(actual)))
    want = expected[index] if index < len(expected) else None
    got = actual[index] if index < len(actual) else None
    if want is None:
        return "extra lines after the end"
    if got is None:
        return "stops early (lines missing)"
    if is_fault(want) and is_fault(got):
        return "fault reported on another line"
    if is_fault(want):
        return "no fault where the model faults"
    if is_fault(got):
        return "faults where the model does not"
    # a logged line carries its label first ("L3 ...") or last ("... L3")
    same_label = want.split(" ")[0] == got.split(" ")[0] or (
        " " in want and want.split(" ")[-1] == got.split(" ")[-1])
    if not same_label:
        if got in expected[index + 1:]:
            return "a line is missing"
        if want in actual[index + 1:]:
            return "an extra line"
        return "other lines (another path taken)"
    numbers = [int(n) for n in _NUMBER.findall(got)]
    if any(not INT32[0] <= n <= INT32[1] for n in numbers):
        return "an int outside 32 bits (no wrapping)"
    return "another value"
