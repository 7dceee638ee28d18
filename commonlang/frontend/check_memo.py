"""What checking each method of a document gave, kept across the versions of it.

The language server checks a document after every edit, and an edit changes one
method; checking the other 499 again is most of the time a check takes. A method's
checks depend on its own text and on the declarations its names may resolve to —
the script's globals, its methods' and the collection's metamethods' signatures —
and nothing else (docs/language.md §6: no method looks into another's body). So
when the incremental parser hands the checker the very same method node again
(its text did not change: editor/incremental.py) and those declarations are the
same, the method's diagnostics of last time are replayed, and its calls are
pointed at the current declarations (a callee's node is new when that method's own
text changed). A method that moved and has diagnostics is checked again instead: a
message may name one of its lines ("first at line 7").

Globals keep their Symbol from one version to the next (the same name and type in
the same script): the reused methods' references point at them, and lowering looks
symbols up by identity.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING

from commonlang.diagnostics import Diagnostic
from commonlang.frontend import syntax as s

if TYPE_CHECKING:
    from commonlang.diagnostics import Reporter


@dataclass
class _Checked:
    """One method as last checked: under which declarations, at which line, with
    which diagnostics, and the calls in it."""

    method: s.Method
    environment: tuple[object, ...]     # (environment()'s)
    line: int
    diagnostics: list[Diagnostic]
    calls: list[s.Call]


def environment(program: s.Program, script: s.Script) -> tuple[object, ...]:
    """What a method of `script` may depend on besides its own text."""
    return (script.name,
            tuple((v.name, v.type) for v in script.globals),
            tuple((m.name, m.return_type, tuple(p.type for p in m.params))
                  for m in script.methods),
            tuple((m.name, m.return_type, tuple(p.type for p in m.params))
                  for m in program.metamethods))


def _calls(method: s.Method) -> list[s.Call]:
    found: list[s.Call] = []
    stack: list[object] = [method]
    while stack:
        node = stack.pop()
        if isinstance(node, s.Call):
            found.append(node)
        for key, value in vars(node).items():
            if key in ("callee", "symbol"):
                continue
            if isinstance(value, s.Node):
                stack.append(value)
            elif isinstance(value, list):
                stack.extend(v for v in value if isinstance(v, s.Node))
    return found


class CheckMemo:
    """Kept by the owner of a document between checks; given to `check`."""

    def __init__(self) -> None:
        self._methods: dict[int, _Checked] = {}         # by id(method)
        self._symbols: dict[tuple[str, str, str], s.Symbol] = {}  # by (script, name, type)
        self._next_methods: dict[int, _Checked] = {}
        self._next_symbols: dict[tuple[str, str, str], s.Symbol] = {}
        # script name -> its environment of the last check
        self._environments: dict[str, tuple[object, ...]] = {}
        self.checked = 0            # methods the last check went through (tests, bench)
        self.reused = 0

    def begin(self) -> None:
        self._next_methods, self._next_symbols = {}, {}
        self.checked = self.reused = 0

    def end(self) -> None:
        """Keep only what this version has: memory stays that of one document."""
        self._methods, self._symbols = self._next_methods, self._next_symbols

    def environment(self, program: s.Program, script: s.Script) -> tuple[object, ...]:
        """`environment(program, script)`, as the very object of last time when it
        is equal (so 500 methods compare it by identity, not element by element)."""
        env = environment(program, script)
        last = self._environments.get(script.name)
        if last == env:
            return last
        self._environments[script.name] = env
        return env

    def global_symbol(self, script: s.Script, var: s.GlobalVar, make: Callable[[], s.Symbol]
                      ) -> s.Symbol:
        """The Symbol of a global: last version's when it has the same name and type."""
        key = (script.name, var.name, var.type)
        symbol = self._symbols.get(key)
        if symbol is None or key in self._next_symbols:
            symbol = make()
        else:
            symbol.line, symbol.col = var.line, var.name_col
        self._next_symbols[key] = symbol
        return symbol

    def replay(self, method: s.Method, env: tuple[object, ...], reporter: Reporter,
               resolve: Callable[[str], s.Method | s.MetamethodDecl | None]) -> bool:
        """Report what checking `method` gave last time and relink its calls (with
        `resolve(name)`: the callee now); False when it must be checked again."""
        entry = self._methods.get(id(method))
        if entry is None or entry.method is not method or entry.environment is not env:
            return False
        if entry.line != method.line and entry.diagnostics:
            # a message may name a line of the method ("first at line 7"): checked
            # again rather than rewritten
            return False
        entry.line = method.line
        reporter.extend(entry.diagnostics)
        for call in entry.calls:
            if call.callee is not None:
                call.callee = resolve(call.name)
        self._next_methods[id(method)] = entry
        self.reused += 1
        return True

    def record(self, method: s.Method, env: tuple[object, ...],
               diagnostics: Iterable[Diagnostic]) -> None:
        """What checking `method` just gave."""
        self._next_methods[id(method)] = _Checked(method, env, method.line, list(diagnostics),
                                                  _calls(method))
        self.checked += 1
