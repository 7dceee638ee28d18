"""Blockly blocks back to CommonLang text, laid out as `colc fmt` lays it out, with
where each block's text is (so the checker's diagnostics, which point into the
text, land on the block they are about).

The workspace's stacks are read top to bottom (then left to right); in each the
blocks follow their `next` connections. A block in a place the language has no
room for (a statement among a script's members, a loose expression) is left out
and said so on that block; an empty socket is written as its type's default
value (`false`, `0`, `""`) and said so too, so a half-built program still reads.
Expressions get the parentheses the precedence of docs/language.md#precedence needs, and no more.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from commonlang.frontend import lexicon

TOP = ("cl_comment", "cl_script", "cl_metamethods")
MEMBERS = ("cl_comment", "cl_global", "cl_method", "cl_world")
WORLD_ENTRIES = ("cl_comment", "cl_objects", "cl_world_fact")
STATEMENTS = ("cl_comment", "cl_var", "cl_assign", "cl_incr", "cl_call_stmt", "cl_return",
              "cl_if", "cl_while", "cl_for", "cl_block", "cl_achieve", "cl_observe")
# how tightly each expression block binds (docs/language.md#precedence); literals and calls: 8
_LEVEL = {"||": 1, "!||": 1, "&&": 2, "!&&": 2, "==": 3, "!=": 3, "<": 4, ">": 4, "<=": 4,
          ">=": 4, "+": 5, "-": 5, "*": 6, "/": 6, "%": 6}
_DEFAULTS = {"boolean": "false", "int": "0", "string": '""'}
# a character -> its escape, from the lexicon's escapes; the literal is written in
# double quotes, where a single quote needs none
_ESCAPES = {ch: "\\" + letter for letter, ch in lexicon.ESCAPES.items() if ch != "'"}


@dataclass
class Printed:
    """The text of a workspace, where each block is in it and what did not fit."""

    text: str
    # block id -> (line, col, end_line, end_col)
    spans: dict[str, tuple[int, int, int, int]] = field(default_factory=dict)
    problems: list[tuple[str | None, str]] = field(default_factory=list)  # (block id, message)

    def block_at(self, line: int, col: int) -> str | None:
        """The id of the innermost block whose text holds (line, col); with col 0 (a
        diagnostic about a whole line), the widest block that starts on the line and
        ends there soonest. None when no block holds it."""
        best, size = None, None
        for block_id, (l1, c1, l2, c2) in self.spans.items():
            if col:
                if not (l1, c1) <= (line, col) <= (l2, c2):
                    continue
                extent = (l2 - l1, (c2 - c1) if l1 == l2 else 0)
            else:
                if l1 != line:
                    continue
                extent = (l2 - l1, -(c2 - c1) if l1 == l2 else 0)
            if size is None or extent < size:
                best, size = block_id, extent
        if best is None and not col:
            return self.block_at(line, 1 << 30) or next(
                (i for i, (l1, _, l2, _) in self.spans.items() if l1 <= line <= l2), None)
        return best


def program_text(state: dict, indent: str = "    ") -> Printed:
    """The text of a Blockly workspace state (the JSON blocks.py writes and the page
    saves)."""
    return _Printer(indent).program(state)


def string_literal(value: str) -> str:
    """A CommonLang string literal for a text, in double quotes."""
    out = []
    for ch in value:
        if ch in _ESCAPES:
            out.append(_ESCAPES[ch])
        elif ord(ch) < 32 or ord(ch) == 127 or ch in lexicon.BIDI_CONTROLS:
            # (a bidirectional control written as itself would be a Trojan-Source
            # warning: characters.py)
            out.append(f"\\{lexicon.UNICODE_ESCAPE}{ord(ch):0{lexicon.UNICODE_DIGITS}x}")
        else:
            out.append(ch)
    return '"' + "".join(out) + '"'


def _chain(block):
    while block is not None:
        yield block
        block = (block.get("next") or {}).get("block")


def _input(block, name):
    """The block plugged into an input, else the shadow block Blockly shows there
    (the value a palette block comes with)."""
    plugged = (block.get("inputs") or {}).get(name) or {}
    return plugged.get("block") or plugged.get("shadow")


def _field(block, name, default=""):
    value = (block.get("fields") or {}).get(name, default)
    return value if isinstance(value, str) else str(value)


def _extra(block):
    state = block.get("extraState")
    return state if isinstance(state, dict) else {}


class _Printer:
    def __init__(self, indent) -> None:
        self.indent = indent
        self.lines: list[str] = []
        self.depth = 0
        self.out = Printed("")

    # ----- lines --------------------------------------------------------------

    def line(self, text, block=None, note=None):
        """Write one line at the current depth; returns its (line, col)."""
        pad = self.indent * self.depth
        if note:
            text = f"{text} {note}"
        first, *rest = text.split("\n")
        self.lines.append(pad + first)
        start = len(self.lines), len(pad) + 1
        # a block comment's later lines stay as they were written
        self.lines.extend(rest)
        return start

    def blank(self) -> None:
        if self.lines and self.lines[-1] != "":
            self.lines.append("")

    def span(self, block, start, end=None) -> None:
        """Record a block's text from `start` to the end of the last line written."""
        if end is None:
            end = (len(self.lines), len(self.lines[-1]))
        self.out.spans[block["id"]] = (start[0], start[1], end[0], end[1])

    def problem(self, block, message) -> None:
        self.out.problems.append((block.get("id"), message))

    # ----- stacks -------------------------------------------------------------

    def program(self, state):
        tops = ((state.get("blocks") or {}).get("blocks") or []) if isinstance(state, dict) \
            else []
        tops = sorted((b for b in tops if isinstance(b, dict)),
                      key=lambda b: (b.get("y", 0), b.get("x", 0)))
        chained = [b for top in tops for b in _chain(top)]
        self.sequence(chained, TOP, "at the top of the file", self.top_block)
        while self.lines and self.lines[-1] == "":
            self.lines.pop()
        self.out.text = "\n".join(self.lines) + "\n" if self.lines else ""
        return self.out

    def sequence(self, blocks, allowed, where, write) -> None:
        first = True
        for block in blocks:
            kind = block.get("type")
            if kind not in allowed:
                self.problem(block, f"this block has no place {where}; it was left out")
                continue
            data = block.get("data")
            if not first and (data == "blank" or (data is None and kind in (
                    "cl_script", "cl_metamethods", "cl_method", "cl_world"))):
                self.blank()
            first = False
            note = ((block.get("icons") or {}).get("comment") or {}).get("text")
            if kind == "cl_comment":
                text = _field(block, "TEXT")
                start = self.line(text)
                self.span(block, start)
                continue
            write(block, note or None)

    def body(self, block, name, header, note) -> None:
        """`header {`, the statements of input `name` one level deeper, `}`."""
        self.line(header + " {", note=note)
        self.depth += 1
        self.sequence(list(_chain(_input(block, name))), STATEMENTS, "among statements",
                      self.statement)
        self.depth -= 1

    def top_block(self, block, note) -> None:
        if block["type"] == "cl_script":
            pairs = [f"({_field(t, 'KIND')}, {_field(t, 'CONFIG')})"
                     for t in _chain(_input(block, "TARGETS")) if t.get("type") == "cl_target"]
            if not pairs:
                self.problem(block, "a script needs at least one target pair (robot kind, "
                                    "robot configuration)")
            start = self.line(f"script {_field(block, 'NAME')} targets {', '.join(pairs)} {{",
                              note=note)
            self.depth += 1
            self.sequence(list(_chain(_input(block, "MEMBERS"))), MEMBERS,
                          "among a script's members", self.member)
            self.depth -= 1
            self.line("}")
            self.span(block, start)
            return
        start = self.line("metamethodscollection {", note=note)
        self.depth += 1
        self.sequence(list(_chain(_input(block, "DECLS"))), ("cl_comment", "cl_meta_decl"),
                      "in metamethodscollection", self.meta_decl)
        self.depth -= 1
        self.line("}")
        self.span(block, start)

    def meta_decl(self, decl, note) -> None:
        at = self.line(f"meta {_field(decl, 'TYPE', 'void')} {_field(decl, 'NAME')}"
                       f"({_field(decl, 'PARAMS')});", note=note)
        self.span(decl, at)

    def member(self, block, note) -> None:
        if block["type"] == "cl_world":
            start = self.line("world {", note=note)
            self.depth += 1
            self.sequence(list(_chain(_input(block, "ENTRIES"))), WORLD_ENTRIES,
                          "in a world block", self.world_entry)
            self.depth -= 1
            self.line("}")
            self.span(block, start)
            return
        if block["type"] == "cl_global":
            start = (len(self.lines) + 1, len(self.indent * self.depth) + 1)
            head = f"{_field(block, 'TYPE', 'int')} {_field(block, 'NAME')}"
            init = _input(block, "INIT")
            parts = [self.expr(init, _field(block, "TYPE"), block)] if init is not None else []
            self.simple(block, head + (" = " if init is not None else ""), parts, ";", note,
                        start)
            return
        start = (len(self.lines) + 1, len(self.indent * self.depth) + 1)
        header = f"{_field(block, 'TYPE', 'void')} {_field(block, 'NAME')}" \
                 f"({_field(block, 'PARAMS')})"
        self.body(block, "BODY", header, note)
        self.line("}")
        self.span(block, start)

    def world_entry(self, block, note) -> None:
        start = (len(self.lines) + 1, len(self.indent * self.depth) + 1)
        if block["type"] == "cl_objects":
            names = _names(_field(block, "NAMES"))
            if not names:
                self.problem(block, "objects need at least one name; the line was left out")
                return
            self.simple(block, f"{_field(block, 'TYPE', 'room')} {', '.join(names)}", [], ";",
                        note, start)
            return
        self.simple(block, _fact_text(block), [], ";", note, start)

    def goal(self, block, note, start) -> None:
        """`achieve f && g;` or `observe [!]f;`, with each fact block's span; the
        empty sockets are left out (a fact has no default), the statement too when
        none is filled."""
        if block["type"] == "cl_achieve":
            count = max(int(_extra(block).get("facts", 1) or 0), 0)
            facts = [_input(block, f"FACT{i}") for i in range(count)]
            head = "achieve "
        else:
            facts = [_input(block, "FACT")]
            holds = _field(block, "HOLDS", "true").lower() != "false"
            head = "observe " if holds else "observe !"
        # text pieces, each a fact's with its (block id, start, end) spans
        parts: list[str | tuple[str, list[tuple[str, int, int]]]] = []
        for fact in (f for f in facts if f is not None):
            if fact.get("type") != "cl_fact":
                self.problem(fact, "this block is not a fact; it was left out")
                continue
            text = _fact_text(fact)
            parts += [" && "] if parts else []
            parts.append((text, [(fact["id"], 0, len(text))]))
        if not parts:
            self.problem(block, "this block has no fact; it was left out")
            return
        if any(f is None for f in facts):
            self.problem(block, "a fact socket of this block is empty; it was left out")
        self.simple(block, head, parts, ";", note, start)

    # ----- statements -----------------------------------------------------------

    def simple(self, block, head, parts, tail, note, start) -> None:
        """One line: `head`, the expressions `parts` written as they come, `tail`."""
        text, spans = head, []
        for part in parts:
            if isinstance(part, str):
                text += part
                continue
            piece, inner = part
            spans += [(i, a + len(text), b + len(text)) for i, a, b in inner]
            text += piece
        text += tail
        line, col = self.line(text, note=note)
        for block_id, a, b in spans:
            self.out.spans[block_id] = (line, col + a, line, col + b - 1)
        self.span(block, start)

    def statement(self, block, note) -> None:
        start = (len(self.lines) + 1, len(self.indent * self.depth) + 1)
        kind = block["type"]
        if kind in ("cl_var", "cl_assign", "cl_incr", "cl_call_stmt", "cl_return"):
            head, parts = self.simple_parts(block)
            self.simple(block, head, parts, ";", note, start)
            return
        if kind in ("cl_achieve", "cl_observe"):
            self.goal(block, note, start)
            return
        if kind == "cl_if":
            state = _extra(block)
            branches = 1 + max(int(state.get("elseif", 0) or 0), 0)
            for i in range(branches):
                cond = self.expr(_input(block, f"IF{i}"), "boolean", block)
                header = ("if (" if i == 0 else "} else if (")
                self.header_with_expr(header, cond, ")", note if i == 0 else None)
                self.inner(block, f"DO{i}")
            if state.get("else"):
                self.line("} else {")
                self.inner(block, "ELSE")
            self.line("}")
        elif kind == "cl_while":
            cond = self.expr(_input(block, "COND"), "boolean", block)
            self.header_with_expr("while (", cond, ")", note)
            self.inner(block, "DO")
            self.line("}")
        elif kind == "cl_for":
            parts = ["for ("]
            init, step = _input(block, "INIT"), _input(block, "STEP")
            if init is not None:
                parts += self.for_part(init)
            parts.append(";")
            cond = _input(block, "COND")
            if cond is not None:
                parts += [" ", self.expr(cond, "boolean", block)]
            parts.append(";")
            if step is not None:
                parts += [" "] + self.for_part(step)
            parts.append(")")
            self.header_parts(parts, note)
            self.inner(block, "DO")
            self.line("}")
        elif kind == "cl_block":
            self.line("{", note=note)
            self.inner(block, "DO")
            self.line("}")
        self.span(block, start)

    def for_part(self, block):
        if block.get("type") not in ("cl_var", "cl_assign", "cl_incr", "cl_call_stmt"):
            self.problem(block, "a for loop's first and last parts are a declaration, an "
                                "assignment, ++/-- or a call")
            return []
        if block.get("next"):
            self.problem(block, "a for loop's first and last parts are one statement each; "
                                "the ones after it were left out")
        head, parts = self.simple_parts(block)
        # header_parts records the part's own span when it writes the line
        return [("__start__", block["id"]), head] + parts + [("__end__", block["id"])]

    def header_with_expr(self, head, expr, tail, note) -> None:
        self.header_parts([head, expr, tail], note)

    def header_parts(self, parts, note) -> None:
        """A compound statement's first line, ending in `{`, with its expressions'
        spans."""
        text, spans, opened = "", [], {}
        for part in parts:
            if isinstance(part, str):
                text += part
            elif part[0] == "__start__":
                opened[part[1]] = len(text)
            elif part[0] == "__end__":
                spans.append((part[1], opened.pop(part[1]), len(text)))
            else:
                piece, inner = part
                spans += [(i, a + len(text), b + len(text)) for i, a, b in inner]
                text += piece
        line, col = self.line(text + " {", note=note)
        for block_id, a, b in spans:
            self.out.spans[block_id] = (line, col + a, line, col + b - 1)

    def inner(self, block, name) -> None:
        self.depth += 1
        self.sequence(list(_chain(_input(block, name))), STATEMENTS, "among statements",
                      self.statement)
        self.depth -= 1

    def simple_parts(self, block):
        """(head text, [text or (expression text, spans)]) of a one-line statement."""
        kind = block["type"]
        if kind == "cl_var":
            head = f"{_field(block, 'TYPE', 'int')} {_field(block, 'NAME')}"
            init = _input(block, "INIT")
            if init is None:
                return head, []
            return head + " = ", [self.expr(init, _field(block, "TYPE"), block)]
        if kind == "cl_assign":
            return f"{_field(block, 'NAME')} {_field(block, 'OP', '=')} ", [
                self.expr(_input(block, "VALUE"), None, block)]
        if kind == "cl_incr":
            return f"{_field(block, 'NAME')}{_field(block, 'OP', '++')}", []
        if kind == "cl_return":
            value = _input(block, "VALUE")
            return ("return", []) if value is None else ("return ", [self.expr(value, None,
                                                                              block)])
        return "", [self.call(block)]

    # ----- expressions ----------------------------------------------------------

    def call(self, block):
        state = _extra(block)
        params = state.get("params") or []
        spans = []
        text = f"{state.get('name', '')}("
        for i, param in enumerate(params):
            wanted = param[0] if isinstance(param, list) and param else None
            piece, inner = self.expr(_input(block, f"ARG{i}"), wanted, block)
            if i:
                text += ", "
            spans += [(b, x + len(text), y + len(text)) for b, x, y in inner]
            text += piece
        text += ")"
        return text, spans + [(block["id"], 0, len(text))]

    def expr(self, block, wanted, owner):
        """(text, [(block id, start, end)]) of an expression block; an empty socket
        gives the default of the type it wants."""
        if block is None:
            self.problem(owner, "a socket of this block is empty; "
                                f"{_DEFAULTS.get(wanted, '0')} stands in for it")
            return _DEFAULTS.get(wanted, "0"), []
        text, spans = self._expr(block)
        return text, spans + [(block["id"], 0, len(text))]

    def _expr(self, block):
        kind = block.get("type")
        if kind == "cl_int":
            value = _field(block, "NUM", "0").strip()
            return value or "0", []
        if kind == "cl_bool":
            return ("true" if _field(block, "VALUE", "false").lower() == "true" else "false"), []
        if kind == "cl_string":
            return string_literal(_field(block, "TEXT")), []
        if kind == "cl_var_ref":
            return _field(block, "NAME"), []
        if kind == "cl_call":
            text, spans = self.call(block)
            return text, spans[:-1]
        if kind in ("cl_neg", "cl_not"):
            operand = _input(block, "VALUE")
            wanted = "int" if kind == "cl_neg" else "boolean"
            piece, inner = self.expr(operand, wanted, block)
            if operand is not None and _level(operand) < 7:
                piece, inner = f"({piece})", [(i, a + 1, b + 1) for i, a, b in inner]
            op = "-" if kind == "cl_neg" else "!"
            gap = " " if op == "-" and piece.startswith("-") else ""
            shift = len(op) + len(gap)
            return op + gap + piece, [(i, a + shift, b + shift) for i, a, b in inner]
        if kind in ("cl_arith", "cl_concat", "cl_compare", "cl_equal", "cl_logic"):
            op = "+" if kind == "cl_concat" else _field(block, "OP")
            level = _LEVEL.get(op, 5)
            wanted = {"cl_arith": "int", "cl_compare": "int", "cl_logic": "boolean"}.get(kind)
            left, right = _input(block, "A"), _input(block, "B")
            a, a_spans = self.expr(left, wanted, block)
            b, b_spans = self.expr(right, wanted, block)
            if left is not None and _level(left) < level:
                a, a_spans = f"({a})", [(i, x + 1, y + 1) for i, x, y in a_spans]
            if right is not None and _level(right) <= level:
                b, b_spans = f"({b})", [(i, x + 1, y + 1) for i, x, y in b_spans]
            shift = len(a) + len(op) + 2
            return f"{a} {op} {b}", a_spans + [(i, x + shift, y + shift) for i, x, y in b_spans]
        self.problem(block, "this block is not an expression")
        return "0", []


def _names(text):
    """The object names of a comma-separated field, as the text writes them."""
    return [n.strip() for n in text.split(",") if n.strip()]


def _fact_text(block) -> str:
    return f"{_field(block, 'NAME')}({', '.join(_names(_field(block, 'ARGS')))})"


def _level(block):
    kind = block.get("type")
    if kind in ("cl_arith", "cl_compare", "cl_equal", "cl_logic"):
        return _LEVEL.get(_field(block, "OP"), 5)
    if kind == "cl_concat":
        return 5
    if kind in ("cl_neg", "cl_not"):
        return 7
    if kind == "cl_int" and _field(block, "NUM").strip().startswith("-"):
        return 7
    return 8
