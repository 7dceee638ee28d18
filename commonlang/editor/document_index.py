"""Where every name of a checked document is, and what it refers to.

Built once per analysed version of a document from the syntax tree the checker
annotated (VarRef.symbol, Call.callee, ...): a list of occurrences (each use and
each declaration of a metamethod, method, variable, robot kind or configuration,
with its position) and the scopes of variables, so the language server can answer
"what is under the cursor", "where is it declared" and "what is visible here".
Positions are 1-based (line, column) in characters, like every syntax.py node.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from commonlang.frontend import syntax as s

if TYPE_CHECKING:
    from commonlang.frontend.source import SourceFile

_FAR = (10 ** 9, 0)


@dataclass(eq=False)
class Variable:
    """One declared variable: a script global, a method parameter or a local."""

    name: str
    type: str
    role: str               # 'global', 'parameter', 'local'
    line: int
    col: int                # of the name
    script: s.Script
    method: s.Method | None = None      # None for a global


@dataclass(frozen=True, eq=False)
class Occurrence:
    """A name in the text and what it stands for."""

    line: int
    col: int
    length: int
    name: str
    kind: str               # 'metamethod', 'method', 'variable', 'robot-kind',
                            # 'robot-configuration', 'script'
    target: s.MetamethodDecl | s.Method | Variable | s.TargetPair | s.Script | None
    script: s.Script | None     # the script the name is in; None in metamethodscollection
    declaration: bool = False


@dataclass
class _Visible:
    start: tuple[int, int]      # (line, col)
    end: tuple[int, int]
    variable: Variable


@dataclass
class DocumentIndex:
    """Lookups over one parsed document (see `index_document`)."""

    program: s.Program
    metamethods: dict[str, s.MetamethodDecl]           # by name (the first)
    occurrences: list[Occurrence] = field(default_factory=list)
    # (start, end, method, script), each a (line, col)
    method_ranges: list[tuple[tuple[int, int], tuple[int, int], s.Method, s.Script]] = \
        field(default_factory=list)
    _visible: list[_Visible] = field(default_factory=list)
    _globals: dict[s.Script, list[Variable]] = field(default_factory=dict)

    # ----- lookups -------------------------------------------------------------

    def occurrence_at(self, line: int, col: int) -> Occurrence | None:
        """The occurrence under (line, col); a cursor just after a name also counts."""
        after = None
        for occ in self.occurrences:
            if occ.line != line:
                continue
            if occ.col <= col < occ.col + occ.length:
                return occ
            if col == occ.col + occ.length:
                after = occ
        return after

    def script_at(self, line: int, col: int) -> s.Script | None:
        """The script whose text contains (line, col), or None (e.g. in the collection)."""
        pos = (line, col)
        if self.program.metamethods and pos >= (self.program.metamethods[0].line, 0):
            return None
        found = None
        for script in self.program.scripts:
            if (script.line, script.col) <= pos:
                found = script
        return found

    def method_at(self, line: int, col: int) -> s.Method | None:
        """The method whose declaration or body contains (line, col), or None."""
        pos = (line, col)
        for start, end, method, _ in self.method_ranges:
            if start <= pos <= end:
                return method
        return None

    def variables_at(self, line: int, col: int) -> list[Variable]:
        """The variables visible at (line, col): globals, parameters, locals declared
        before it in enclosing blocks; an inner declaration hides an outer one."""
        script = self.script_at(line, col)
        if script is None:
            return []
        pos = (line, col)
        visible = {v.name: v for v in self._globals.get(script, [])}
        for entry in sorted(self._visible, key=lambda e: e.start):
            if entry.variable.script is script and entry.start <= pos <= entry.end:
                visible[entry.variable.name] = entry.variable
        return list(visible.values())

    def methods_of(self, script: s.Script | None) -> list[s.Method]:
        return [m for m in script.methods if not s.generated(m)] if script is not None else []


class Abandoned(Exception):
    """index_document gave up: its `stop()` said so."""


def index_document(program: s.Program, source: SourceFile,
                   stop: Callable[[], bool] | None = None) -> DocumentIndex:
    """Index a parsed and checked syntax tree; `source` is its SourceFile. With
    `stop`, asked between methods, indexing gives up (Abandoned) once it says True:
    the language server indexes ahead while it is idle, and a message that arrives
    must not wait for the rest of a 10,000-line document."""
    metamethods: dict[str, s.MetamethodDecl] = {}
    for meta in program.metamethods:
        metamethods.setdefault(meta.name, meta)
    index = DocumentIndex(program, metamethods)
    _Indexer(index, source, stop).run()
    return index


class _Indexer:
    def __init__(self, index: DocumentIndex, source, stop=None) -> None:
        self.index = index
        self.stop = stop
        self.lines = source.lines
        self.symbols: dict[s.Symbol, Variable] = {}
        # (line, col, length, name, symbol, script) of each name met before its declaration
        self.pending: list[tuple[int, int, int, str, s.Symbol | None, s.Script | None]] = []
        self.script: s.Script | None = None    # the script whose members run() indexes

    def _in_script(self) -> s.Script:
        assert self.script is not None, "methods and statements are only in scripts"
        return self.script

    def name_col(self, line, col, name):
        """Column of `name` at or after `col` on `line` (declarations give the type's)."""
        if 0 < line <= len(self.lines):
            found = self.lines[line - 1].find(name, max(col - 1, 0))
            if found >= 0:
                return found + 1
        return col

    def add(self, line, col, name, kind, target, declaration=False) -> None:
        self.index.occurrences.append(Occurrence(line, col, len(name), name, kind, target,
                                                 self.script, declaration))

    def declare(self, variable, symbol, start, end, declaration_line, declaration_col) -> None:
        if symbol is not None:
            self.symbols[symbol] = variable
        self.add(declaration_line, declaration_col, variable.name, "variable", variable, True)
        if start is not None:
            self.index._visible.append(_Visible(start, end, variable))

    def run(self):
        program = self.index.program
        for script in program.scripts:
            self.script = script
            # a team script's robots' scripts (commonlang/planning/teamscript.py) are
            # named after it and its robot, and stand where it stands
            written = getattr(script, "name_in_source", script.name)
            self.add(script.line, script.name_col or script.col, written, "script", script,
                     True)
            for pair in script.targets:
                self.add(pair.line, pair.kind_col, pair.kind, "robot-kind", pair)
                self.add(pair.line, pair.config_col, pair.config, "robot-configuration", pair)
            globals_ = []
            for var in script.globals:
                if s.generated(var):
                    continue
                col = var.name_col or self.name_col(var.line, var.col, var.name)
                variable = Variable(var.name, var.type, "global", var.line, col, script)
                # a duplicate declaration got no symbol from the checker: not visible
                if var.symbol is not None:
                    globals_.append(variable)
                self.declare(variable, var.symbol, None, None, var.line, col)
                if var.init is not None:
                    self.expression(var.init)
            self.index._globals[script] = globals_
            for n, method in enumerate(script.methods):
                if self.stop is not None and n % 20 == 0 and self.stop():
                    raise Abandoned()
                if not s.generated(method):
                    self.method(method)
        self.script = None
        for meta in program.metamethods:
            self.add(meta.line, meta.name_col or meta.col, meta.name, "metamethod", meta, True)
        for line, col, length, name, symbol, script in self.pending:
            variable = self.symbols.get(symbol)
            self.index.occurrences.append(Occurrence(line, col, length, name, "variable",
                                                     variable, script))

    def method(self, method) -> None:
        body = method.body
        end = (body.end_line, body.end_col)
        self.index.method_ranges.append(((method.line, method.col), end, method,
                                         self._in_script()))
        self.add(method.line, method.name_col or method.col, method.name, "method", method, True)
        for param in method.params:
            col = self.name_col(param.line, param.col + len(param.type), param.name)
            variable = Variable(param.name, param.type, "parameter", param.line, col,
                                self._in_script(), method)
            self.declare(variable, param.symbol, (method.line, method.col), end, param.line, col)
        self.statements(body.statements, end, method)

    # ----- statements and expressions (iterative where trees can be deep) --------

    def statements(self, statements, scope_end, method) -> None:
        for st in statements:
            self.statement(st, scope_end, method)

    def statement(self, st, scope_end, method) -> None:
        if s.generated(st):
            return      # what `achieve` / `observe` became: no name of it is in the file
        if isinstance(st, s.VarDecl):
            if st.init is not None:
                self.expression(st.init)
            col = st.name_col or self.name_col(st.line, st.col, st.name)
            variable = Variable(st.name, st.type, "local", st.line, col, self._in_script(),
                                method)
            self.declare(variable, st.symbol, (st.line, col + len(st.name)), scope_end,
                         st.line, col)
        elif isinstance(st, (s.Assign, s.Increment)):
            self.reference(st.line, st.col, st.target, st.symbol)
            if isinstance(st, s.Assign):
                self.expression(st.value)
        elif isinstance(st, s.CallStmt):
            self.expression(st.call)
        elif isinstance(st, s.Block):
            self.statements(st.statements, (st.end_line, st.end_col), method)
        elif isinstance(st, s.If):
            self.expression(st.condition)
            self.statement(st.then, scope_end, method)
            if st.otherwise is not None:
                self.statement(st.otherwise, scope_end, method)
        elif isinstance(st, s.While):
            self.expression(st.condition)
            self.statement(st.body, scope_end, method)
        elif isinstance(st, s.For):
            # the init declaration is visible in the condition, step and body only
            end = (st.body.end_line, st.body.end_col)
            for part in (st.init, st.step):
                if part is not None:
                    self.statement(part, end, method)
            if st.condition is not None:
                self.expression(st.condition)
            self.statement(st.body, end, method)
        elif isinstance(st, s.Return) and st.value is not None:
            self.expression(st.value)

    def reference(self, line, col, name, symbol) -> None:
        self.pending.append((line, col, len(name), name, symbol, self.script))

    def expression(self, expr) -> None:
        stack = [expr]
        while stack:
            node = stack.pop()
            if isinstance(node, s.VarRef):
                self.reference(node.line, node.col, node.name, node.symbol)
            elif isinstance(node, s.Call):
                callee = node.callee
                kind = "metamethod" if isinstance(callee, s.MetamethodDecl) or (
                    callee is None and node.name[:1].isupper()) else "method"
                if callee is None and kind == "metamethod":
                    callee = self.index.metamethods.get(node.name)
                self.add(node.line, node.col, node.name, kind, callee)
                stack.extend(reversed(node.args))
            elif isinstance(node, s.Unary):
                stack.append(node.operand)
            elif isinstance(node, s.Binary):
                stack.extend((node.right, node.left))
