"""Checking the text of an editor buffer, which may be unsaved, like `colc check` does.

An editor has the text in memory, so this module hands a `SourceFile` built from
that text to the pipeline's front end (`pipeline.check_source`: parse, check,
resolve the target pairs relative to the document's folder, check signatures) and
lowers every target pair — the methods without errors, when there are errors — which
is where the "metamethod not implemented by robot kind ..." warnings come from. The
result keeps the syntax tree and the robots so hovers, completion and go-to-definition
can use them. `DocumentAnalyser` does this again after every edit, redoing only what
the edit touched.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path

from commonlang.diagnostics import CompileError, Diagnostic, Severity
from commonlang.driver import check_source
from commonlang.editor.incremental import IncrementalParser
from commonlang.frontend import syntax as s
from commonlang.frontend.check_memo import CheckMemo
from commonlang.frontend.checker import CheckedProgram
from commonlang.frontend.source import SourceFile
from commonlang.middle.lowering_warnings import lower_some, methods_without_errors
from commonlang.robots.files import SearchPath
from commonlang.robots.model import Robot


@dataclass
class Analysis:
    """What colc knows about one version of one document."""

    path: str
    source: SourceFile
    diagnostics: list[Diagnostic]         # every error and warning, sorted by position
    program: s.Program | None = None      # None when the text does not parse
    checked: CheckedProgram | None = None
    robots: dict[tuple[str, str], Robot] = field(default_factory=dict)  # by (kind, config)
    folders: SearchPath | None = None     # where robot files were looked up

    @property
    def parsed(self) -> bool:
        return self.program is not None


def _sorted(diagnostics):
    return sorted(diagnostics, key=lambda d: (d.file, d.line, d.col))


def source_for(path: str | Path, text: str) -> SourceFile:
    """The SourceFile of editor text, with the same newline handling as read_source."""
    return SourceFile(str(path), text.removeprefix("\ufeff").replace("\r\n", "\n"))


def analyse(path: str | Path, text: str, config_paths: Iterable[str | Path] = (),
            environ: Mapping[str, str] | None = None) -> Analysis:
    """Check `text` as if it were the content of the file `path`.

    Returns every diagnostic `compile_file` would report for that content (without
    --strict and --target); raises only on a bug in the compiler itself.
    """
    return DocumentAnalyser(path, config_paths, environ).analyse(text)


@dataclass
class _Lowered:
    """The lowering diagnostics of one method for one target pair, as of `line`."""

    method: s.Method
    line: int
    diagnostics: list[Diagnostic]


class DocumentAnalyser:
    """Analyses the versions of one document, redoing only what an edit touched:
    the members whose text changed are parsed again (incremental.py) and checked
    again (the others too when a declaration they may use changed: check_memo.py), and
    lowering — only there for its warnings — runs again only for the methods that
    are new, and for all of them when the declarations, the robots or the set of
    metamethods the script calls changed."""

    def __init__(self, path, config_paths=(), environ=None) -> None:
        self.path = str(path)
        self.config_paths = list(config_paths)
        self.environ = environ
        self.parser = IncrementalParser()
        self.memo = CheckMemo()
        self._lowered: dict[tuple[object, int], _Lowered] = {}   # (pair, id(method)) -> it
        # pair -> (key, its robot files' diagnostics)
        self._pairs: dict[object, tuple[object, list[Diagnostic]]] = {}
        # id(method) -> (method, names it calls)
        self._calls: dict[int, tuple[s.Method, frozenset[str]]] = {}
        self.lowered_methods = 0  # methods the last analysis lowered (tests, bench)

    def forget(self) -> None:
        """Drop every cache (a robot file changed)."""
        self.parser = IncrementalParser()
        self.memo = CheckMemo()
        self._lowered.clear()
        self._pairs.clear()
        self._calls.clear()

    def analyse(self, text: str) -> Analysis:
        source = source_for(self.path, text)
        try:
            front = check_source(source, self.config_paths, environ=self.environ,
                                 parser=self.parser.parse, check_memo=self.memo)
        except CompileError as exc:
            return Analysis(self.path, source, _sorted(exc.diagnostics))
        reporter = front.reporter
        self.lowered_methods = 0
        self._calls_next: dict[int, tuple[s.Method, frozenset[str]]] = {}
        reporter.extend(self._lowering(front.checked, front.robots, reporter.diagnostics))
        self._calls = self._calls_next
        return Analysis(self.path, source, _sorted(reporter.diagnostics), front.program,
                        front.checked, front.robots, front.folders)

    def _lowering(self, checked, robots, diagnostics):
        display_name = os.path.basename(self.path)
        errors = any(d.severity is Severity.ERROR for d in diagnostics)
        environment = self.parser.environment
        out, live = [], {}
        for checked_script in checked.scripts:
            script = checked_script.script
            keep = methods_without_errors(script, diagnostics, self.path) if errors \
                else set(script.methods)
            if errors and any(d.severity is Severity.ERROR and d.file == self.path and
                              any(g.line == d.line for g in script.globals)
                              for d in diagnostics):
                continue
            called = frozenset().union(*(self._calls_of(m) for m in script.methods))
            for pair in script.targets:
                robot = robots.get((pair.kind, pair.config))
                if robot is None or not keep:
                    continue
                key_pair = (script.name, pair.kind, pair.config)
                robot_key = (robot.kind.file, robot.config.file, environment, called, errors)
                whole = self._pairs.get(key_pair, (None,))[0] != robot_key
                todo = set(keep) if whole else {
                    m for m in keep if self._cached(key_pair, m) is None}
                found = lower_some(checked, checked_script, robot, todo, display_name) \
                    if todo else []
                self.lowered_methods += len(todo)
                per_method = {id(m): [] for m in todo}
                foreign = []
                for diag in found:
                    if errors and diag.severity is not Severity.WARNING:
                        continue
                    owner = _owner(todo, diag) if diag.file == self.path else None
                    if owner is None:
                        foreign.append(diag)
                    else:
                        per_method[id(owner)].append(diag)
                if whole:
                    self._pairs[key_pair] = (robot_key, foreign)
                for method in todo:
                    self._lowered[(key_pair, id(method))] = _Lowered(
                        method, method.line, per_method[id(method)])
                out += self._pairs[key_pair][1]
                for method in keep:
                    out += self._cached(key_pair, method)
                    live[(key_pair, id(method))] = self._lowered[(key_pair, id(method))]
        self._lowered = live
        return out

    def _calls_of(self, method):
        entry = self._calls.get(id(method))
        if entry is None or entry[0] is not method:
            entry = (method, frozenset(_called(method)))
        self._calls_next[id(method)] = entry
        return entry[1]

    def _cached(self, key_pair, method):
        """The method's lowering diagnostics, moved to its line; None when not known."""
        entry = self._lowered.get((key_pair, id(method)))
        if entry is None or entry.method is not method:
            return None
        if entry.line != method.line:
            delta = method.line - entry.line
            entry.diagnostics = [replace(d, line=d.line + delta) for d in entry.diagnostics]
            entry.line = method.line
        return entry.diagnostics


def _owner(methods, diag):
    for method in methods:
        if method.line <= diag.line <= method.body.end_line:
            return method
    return None


def _called(method):
    """The names a method calls (what decides the robot code lowering pulls in, and
    so the robot-file diagnostics it may give)."""
    names, stack = set(), [method]
    while stack:
        node = stack.pop()
        if isinstance(node, s.Call):
            names.add(node.name)
        for key, value in vars(node).items():
            if key in ("callee", "symbol"):
                continue
            if isinstance(value, s.Node):
                stack.append(value)
            elif isinstance(value, list):
                stack.extend(v for v in value if isinstance(v, s.Node))
    return names
