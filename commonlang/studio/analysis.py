"""What the page shows of a program, computed by colc's own pipeline: the checker's
diagnostics (in the text, and on the blocks they are about), the blocks of a text,
the text of blocks, the generated program of every target pair, and what each
chosen robot implements.

The text need not be saved: it is checked as the file it belongs to (robot files
are looked up next to it), and compiled from a copy with the same name in a
scratch folder whose search path starts with the file's own folder, so the
programs are those `colc build` writes for the saved text.
"""

from __future__ import annotations

import tempfile
import threading
from dataclasses import fields, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from commonlang.diagnostics import CompileError, Diagnostic, Reporter, Severity
from commonlang.driver import CompileOptions, check_source, compile_file
from commonlang.frontend.checker import check
from commonlang.frontend.parser import parse
from commonlang.frontend.source import SourceFile
from commonlang.frontend.syntax import Call, Node
from commonlang.studio.blocks import NoBlock, workspace_state
from commonlang.studio.text import program_text

if TYPE_CHECKING:
    from commonlang.driver import Output

# a compile pauses the garbage collector and raises the recursion limit for the
# whole process: one at a time
_COMPILING = threading.Lock()


def diagnostic_json(d: Diagnostic, own_file: str) -> dict:
    return {"severity": d.severity.value, "message": d.message,
            "line": d.line if d.file == own_file else 0,
            "col": d.col if d.file == own_file else 0, "length": d.length,
            "notes": list(d.notes), "file": "" if d.file == own_file else d.file,
            "code": d.code}


def compiled(path: Path, text: str) -> tuple[list[Diagnostic], list[Output]]:
    """(diagnostics, outputs) of compiling `text` as the file `path`."""
    with _COMPILING, tempfile.TemporaryDirectory(prefix="colc-studio-") as scratch:
        copy = Path(scratch) / path.name
        copy.write_text(text, encoding="utf-8")
        try:
            result = compile_file(copy, CompileOptions(config_paths=(path.parent,)))
            diagnostics, outputs = result.diagnostics, result.outputs
        except CompileError as exc:
            diagnostics, outputs = exc.diagnostics, []
        except RecursionError:
            diagnostics, outputs = [Diagnostic(Severity.ERROR, "the program is nested too "
                                               "deeply", str(path), code="E0112")], []
    own = str(copy)
    return [replace(d, file=str(path)) if d.file == own else d for d in diagnostics], outputs


def _front(path: Path, text: str):
    """(the checked front end, the program as written) of a text, or (None, None)
    when it does not parse. The front end plans a script's goals in a copy of the
    tree, expanded into calls; the blocks show the goals as the text says them, so
    the tree the parser gave is kept, and checked for its expressions' types."""
    written = []

    def parse_keeping(source, reporter):
        written.append(parse(source, reporter))
        return written[-1]

    with _COMPILING:
        try:
            front = check_source(SourceFile(str(path), text), parser=parse_keeping)
            if written[0] is not front.program:
                check(written[0], Reporter())
            return front, written[0]
        except (CompileError, RecursionError):
            return None, None


def _robots(front) -> list:
    """Every target pair and the metamethods its robot kind implements."""
    if front is None:
        return []
    out = []
    for script in front.program.scripts:
        for pair in script.targets:
            robot = front.robots.get((pair.kind, pair.config))
            out.append({"script": script.name, "kind": pair.kind, "config": pair.config,
                        "found": robot is not None,
                        "implements": sorted(robot.kind.metamethods) if robot else []})
    return out


def _calls(program) -> list:
    """Every call in a program as written, {"name", "line", "col"} in text order:
    where the page shows a trace's metamethod call (the trace names the metamethod,
    not the call site, so every call of that name is shown)."""
    if program is None:
        return []
    found, stack, seen = [], [program], set()
    while stack:
        node = stack.pop()
        if id(node) in seen:
            continue
        seen.add(id(node))
        if isinstance(node, Call):
            found.append({"name": node.name, "line": node.line, "col": node.col})
        if isinstance(node, list):
            stack.extend(node)
        elif isinstance(node, Node):
            stack.extend(getattr(node, f.name) for f in fields(node)
                         if f.init and isinstance(getattr(node, f.name), (Node, list)))
    return sorted(found, key=lambda c: (c["line"], c["col"]))


def _outputs_json(outputs) -> list:
    return [{"script": o.script, "kind": o.kind, "config": o.config, "path": o.path,
             "target": o.target.name, "language": o.target.backend, "text": o.text}
            for o in outputs]


def _on_blocks(printed, diagnostics, own_file) -> list:
    """The diagnostics that point into printed text, by block id."""
    out = [{"id": block_id, "severity": "warning", "message": message}
           for block_id, message in printed.problems if block_id]
    for d in diagnostics:
        if d.file != own_file or not d.line:
            continue
        block_id = printed.block_at(d.line, d.col)
        if block_id is not None:
            out.append({"id": block_id, "severity": d.severity.value, "message": d.message})
    return out


def view_of_text(path: Path, text: str) -> dict:
    """The page's view of a text the user typed: its diagnostics, its blocks (None
    when it does not parse: the blocks then stay as they were), the generated code."""
    diagnostics, outputs = compiled(path, text)
    front, written = _front(path, text)
    own = str(path)
    view: dict[str, object] = {
        "text": text, "diagnostics": [diagnostic_json(d, own) for d in diagnostics],
        "generated": _outputs_json(outputs), "robots": _robots(front), "blocks": None,
        "block_diagnostics": [], "calls": _calls(written)}
    if front is not None:
        try:
            blocks = workspace_state(written, text)
        except NoBlock:
            return view         # shown as text only: the blocks stay as they were
        printed = program_text(blocks)
        # the blocks' own text: the same as the user's when it is formatted, else
        # checked again so each diagnostic finds its block
        on_printed = diagnostics if printed.text == text else compiled(path, printed.text)[0]
        view["blocks"] = blocks
        view["block_diagnostics"] = _on_blocks(printed, on_printed, own)
    return view


def view_of_blocks(path: Path, blocks: dict) -> dict:
    """The page's view of a workspace the user edited: its text and all the rest."""
    printed = program_text(blocks)
    diagnostics, outputs = compiled(path, printed.text)
    own = str(path)
    front, written = _front(path, printed.text)
    return {"text": printed.text, "diagnostics": [diagnostic_json(d, own) for d in diagnostics],
            "generated": _outputs_json(outputs), "robots": _robots(front),
            "blocks": None, "block_diagnostics": _on_blocks(printed, diagnostics, own),
            "calls": _calls(written)}


def blocks_of_text(path: Path, text: str) -> dict[str, Any] | None:
    """The workspace of a text, or None when it does not parse (for the round trip)."""
    written = _front(path, text)[1]
    try:
        return workspace_state(written, text) if written is not None else None
    except NoBlock:
        return None
