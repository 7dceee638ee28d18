"""Parsing an editor buffer again after an edit, member by member.

A keystroke changes one method of a script; parsing the whole 2,000-line file
again costs a third of a second, parsing the one method a few milliseconds. So the
text is cut into pieces at the braces (outside comments and strings): each member
of a script (a method or a global) is one piece, and the rest — script headers
with their target pairs, and metamethodscollection — is the *skeleton*, the text
with every member blanked out (newlines kept, so every position stays where it is).

Every piece goes through the public `parser.parse`: a member is wrapped in a
one-member script placed so that its columns are the document's, and its lines are
shifted afterwards. Pieces are cached by their text; a piece whose text did not
change is reused (its nodes moved to their new line when lines were added or
removed above it). The checker annotates nodes in place and only sets some
annotations on success, so reused nodes are cleared whenever the declarations
their names may resolve to changed.

When the text cannot be cut cleanly (unbalanced braces, an unclosed comment or
string) the whole file is parsed the ordinary way, so the error reads as `colc
check` reports it.
"""

from __future__ import annotations

import dataclasses
import re

from commonlang.diagnostics import CompileError, Diagnostic, Reporter
from commonlang.frontend import lexicon
from commonlang.frontend import syntax as s
from commonlang.frontend.characters import bidi_warnings, is_bidi_warning
from commonlang.frontend.parser import lexical_errors, parse
from commonlang.frontend.source import SourceFile

_WRAP_HEAD = "script S targets (K, C) {\n"
_WRAP_TAIL = "\n}\nmetamethodscollection {\n}\n"
_SCRIPT = re.compile(r"\bscript\b")


@dataclasses.dataclass
class _Piece:
    """One parsed member text: its nodes at `line` (1-based line of its first
    character), the literal errors found while building them."""

    members: list[s.Node]
    diagnostics: list[Diagnostic]
    line: int
    environment: tuple[object, ...] | None = None   # (_environment's) it was checked in


# what the cutter looks at: braces and ';' outside comments and strings
_TOKENS = lexicon.code_pattern(r"[{};]")


def cut(text: str) -> tuple[list[tuple[int, int]], bool]:
    """(members, ok): the (start, end) offsets of every script member, and whether
    the text is balanced enough to cut (else it is parsed whole)."""
    members: list[tuple[int, int]] = []
    depth = 0
    start, in_script, boundary, pending = None, False, 0, 0
    for match in _TOKENS.finditer(text):
        token, i, kind = match.group(), match.start(), match.lastgroup
        if kind == "comment":
            continue
        if kind in ("open_comment", "open_string"):
            return members, False
        if depth == 1 and in_script and start is None and token != "}":
            start = lexicon.skip_space(text, pending)
        if token == "{":
            if depth == 0:
                # a script's body holds members; the collection's is left whole
                header = lexicon.without_noise(text[boundary:i])
                in_script = _SCRIPT.search(header) is not None and \
                    "metamethodscollection" not in header
                pending = i + 1
            depth += 1
        elif token == "}":
            depth -= 1
            if depth < 0:
                return members, False
            if depth == 0:
                boundary = i + 1
            elif depth == 1 and start is not None and in_script:
                members.append((start, i + 1))
                start, pending = None, i + 1
        elif token == ";" and depth == 1 and start is not None and in_script:
            members.append((start, i + 1))
            start, pending = None, i + 1
    return members, depth == 0 and start is None


def _walk(nodes):
    stack = list(nodes)
    while stack:
        node = stack.pop()
        yield node
        for value in vars(node).values():
            if isinstance(value, s.Node):
                stack.append(value)
            elif isinstance(value, list):
                stack.extend(v for v in value if isinstance(v, s.Node))


def _move(members, delta, clear) -> None:
    """Shift every node's lines by delta; clear the checker's annotations."""
    for node in _walk(members):
        if delta:
            node.line += delta
            for name in ("end_line", "op_line"):
                if getattr(node, name, 0):
                    setattr(node, name, getattr(node, name) + delta)
        if clear:
            # (a declaration's `type` is what it declares; only an expression's is
            # the checker's)
            if isinstance(node, s.Expr):
                node.type = None
            for name in ("symbol", "callee"):
                if name in vars(node):
                    setattr(node, name, None)


def _shift(diagnostic, delta, path):
    return dataclasses.replace(diagnostic, file=path,
                               line=diagnostic.line + delta if diagnostic.line else 0)


class IncrementalParser:
    """`parse` for one document that changes a little at a time."""

    def __init__(self) -> None:
        self._pieces: dict[str, _Piece] = {}     # member text (with its column padding) -> it
        # skeleton text -> (its program, its diagnostics)
        self._skeletons: dict[str, tuple[s.Program, list[Diagnostic]]] = {}
        self.reparsed = 0        # pieces parsed by the last call (for tests, benches)
        self.environment = None  # the declarations of the last version parsed

    def parse(self, source: SourceFile, reporter: Reporter) -> s.Program:
        """Like parser.parse with a reporter: raises CompileError on a syntax error."""
        text = source.text
        spans, ok = cut(text)
        if not ok or not spans:
            self.reparsed = -1
            self.environment = None
            return parse(source, reporter)
        self.reparsed = 0
        parts, previous = [], 0
        for start, end in spans:
            parts.append(text[previous:start])
            parts.append("\n".join(" " * len(line) for line in text[start:end].split("\n")))
            previous = end
        parts.append(text[previous:])
        pieces: list[tuple[_Piece, int, int]] = []     # (piece, its line, its offset)
        used: dict[str, bool] = {}
        fresh: dict[str, _Piece] = {}
        errors: list[Diagnostic] = []
        try:
            skeleton = self._skeleton(source.path, "".join(parts))
        except CompileError as exc:
            skeleton = None
            errors += exc.diagnostics
        for start, end in spans:
            line_start = text.rfind("\n", 0, start) + 1
            key = " " * (start - line_start) + text[start:end]
            line = source.position(start)[0]
            piece = self._pieces.get(key)
            if piece is None or used.get(key):
                try:
                    piece = self._parse_piece(source.path, key, line)
                except CompileError as exc:
                    errors += exc.diagnostics     # (raised below: no piece is kept)
                    continue
                fresh[key] = piece
            used[key] = True
            pieces.append((piece, line, start))
        if errors:
            # as a whole-file parse would: every unexpected character, which comes
            # before any syntax error (characters.py), else the first syntax error alone
            raise CompileError(lexical_errors(source) or
                               [min(errors, key=lambda d: (d.line, d.col))])
        program_skeleton, skeleton_diagnostics = skeleton
        environment = _environment(program_skeleton, [p for p, _, _ in pieces])
        self.environment = environment
        scripts = program_skeleton.scripts
        by_script = _assign(scripts, spans, source)
        # a whole parse warns of the text's characters first: each piece warned of its
        # own, among its other diagnostics
        reporter.extend(bidi_warnings(source))
        globals_: dict[int, list[s.Node]] = {id(sc): [] for sc in scripts}
        methods: dict[int, list[s.Node]] = {id(sc): [] for sc in scripts}
        worlds: dict[int, list[s.Node]] = {id(sc): [] for sc in scripts}
        for (piece, line, _), script in zip(pieces, by_script):
            delta = line - piece.line
            clear = piece.environment is not None and piece.environment != environment
            if delta or clear:
                _move(piece.members, delta, clear)
                piece.diagnostics = [_shift(d, delta, source.path) for d in piece.diagnostics]
                piece.line = line
            piece.environment = environment
            reporter.extend(d for d in piece.diagnostics if not is_bidi_warning(d))
            for member in piece.members:
                group = methods if isinstance(member, s.Method) else \
                    worlds if isinstance(member, s.World) else globals_
                group[id(script)].append(member)
        # the skeleton's come last, as in a whole parse: the only ones it can have
        # are in metamethodscollection (empty parameter list elements), after every
        # script
        reporter.extend(d for d in skeleton_diagnostics if not is_bidi_warning(d))
        # keep only what this version uses: memory stays that of one document
        self._pieces = {key: self._pieces.get(key) or fresh[key] for key in used}
        self._pieces.update(fresh)
        out = []
        for sc in scripts:
            out.append(dataclasses.replace(sc, globals=globals_[id(sc)],
                                           methods=methods[id(sc)], worlds=worlds[id(sc)]))
        return s.Program(program_skeleton.line, program_skeleton.col, source.path, out,
                         program_skeleton.metamethods)

    def _skeleton(self, path, text):
        found = self._skeletons.get(text)
        if found is None:
            reporter = Reporter()
            program = parse(SourceFile(path, text), reporter)
            found = (program, list(reporter.diagnostics))
            self._skeletons = {text: found}
        return found

    def _parse_piece(self, path, key, line):
        self.reparsed += 1
        wrapped = _WRAP_HEAD + key + _WRAP_TAIL
        reporter = Reporter()
        delta = line - 2
        try:
            program = parse(SourceFile(path, wrapped), reporter)
        except CompileError as exc:
            raise CompileError([_shift(d, delta, path) for d in exc.diagnostics]) from None
        script = program.scripts[0]
        members = sorted(script.globals + script.methods + script.worlds,
                         key=lambda m: (m.line, m.col))
        _move(members, delta, False)
        return _Piece(members, [_shift(d, delta, path) for d in reporter.diagnostics], line)


def _environment(program, pieces):
    """What names in a member may resolve to: every declaration's name and types."""
    metas = tuple((m.return_type, m.name, tuple(p.type for p in m.params))
                  for m in program.metamethods)
    members = []
    for piece in pieces:
        for m in piece.members:
            if isinstance(m, s.Method):
                members.append((m.return_type, m.name, tuple(p.type for p in m.params)))
            elif isinstance(m, s.World):
                continue    # world objects are no names an expression can use
            else:
                members.append((m.type, m.name))
    return metas, tuple(members)


def _assign(scripts, spans, source):
    """The script each member span belongs to (the last script starting before it)."""
    starts = [(source._line_starts[sc.line - 1] + sc.col - 1, sc) for sc in scripts]
    out = []
    for start, _ in spans:
        owner = scripts[0] if scripts else None
        for offset, sc in starts:
            if offset <= start:
                owner = sc
        out.append(owner)
    return out
