"""Parsing: .commonlang text -> textX model -> syntax tree (syntax.py).

The textX metamodel is built once per process. Syntax errors become diagnostics that
say what was expected and what was found; literal errors (bad escapes, integers out
of range) are collected so one run reports all of them.
"""

from __future__ import annotations

import gc
import re
from fractions import Fraction
from typing import TYPE_CHECKING

from commonlang.diagnostics import CompileError, Diagnostic, Reporter, Severity, as_fields
from commonlang.frontend import lexicon
from commonlang.frontend import syntax as s
from commonlang.frontend.characters import bidi_warnings, unexpected_characters
from commonlang.frontend.expressions import INT32_MAX, NEGATED, fold_precedence
from commonlang.frontend.source import SourceFile
from commonlang.resources import data_dir

if TYPE_CHECKING:
    from textx.metamodel import TextXMetaModel

_metamodel = None


def metamodel() -> TextXMetaModel:
    """The textX metamodel of CommonLang (built on first use)."""
    global _metamodel
    if _metamodel is None:
        from textx import metamodel_from_file

        _metamodel = metamodel_from_file(str(data_dir("grammar") / "commonlang.tx"),
                                         autokwd=True, use_regexp_group=False,
                                         ws=lexicon.WHITESPACE)
    return _metamodel


def parse(source: SourceFile, reporter: Reporter | None = None) -> s.Program:
    """Parse one file into a syntax tree.

    A syntax error raises CompileError. Errors in literals (bad escapes, ints out
    of range) go to `reporter` when one is given, so checking can go on and
    report more; without one they raise.

    The hand-written parser (fast_parser.py) reads every file it accepts; the rest
    goes to the textX grammar, which defines the language and words its errors.
    """
    if not source.text.strip(lexicon.WHITESPACE):
        # (textX would read the file named file_name instead of an empty string)
        raise CompileError([Diagnostic(Severity.ERROR, "expected 'script' or "
                                       "'metamethodscollection', found end of file",
                                       source.path, 1, 1, code="E0101")])
    _check_nesting(source)
    # Parsing builds many small objects; the cyclic collector would walk all of
    # them again and again (quadratic on big files), and nothing here is garbage.
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        program, builder = _parse_fast(source, reporter)
        if program is None:
            program, builder = _parse_textx(source, reporter)
    finally:
        if was_enabled:
            gc.enable()
    if reporter is None:
        builder.reporter.raise_if_errors()
    return program


def _parse_textx(source: SourceFile, reporter):
    """(tree, builder) through the textX model; a syntax error raises CompileError.

    A character no token starts with is reported first (characters.py): textX would
    only say what it expected at some place before it."""
    from textx.exceptions import TextXSyntaxError

    unexpected = lexical_errors(source)
    if unexpected:
        raise CompileError(unexpected)
    try:
        model = metamodel().model_from_str(source.text, file_name=source.path)
    except TextXSyntaxError as exc:
        raise CompileError([_syntax_diagnostic(source, exc)]) from None
    builder = _TreeBuilder(source, reporter or Reporter())
    return builder.program(model), builder


def lexical_errors(source: SourceFile) -> list:
    """Every unexpected character of the text (characters.py), a decimal number's
    '.' said as the decimal number it is (E0114); [] when there is none."""
    return [_decimal_literal(source, _offset(source, d)) or d
            for d in unexpected_characters(source)]


def _offset(source, diagnostic):
    return source._line_starts[diagnostic.line - 1] + diagnostic.col - 1


def _parse_fast(source: SourceFile, reporter):
    """(tree, builder) from the hand-written parser (fast_parser.py), or (None, None)
    when it does not accept the text and textX must decide. Its literal errors are
    kept apart until it succeeds, so a text parsed twice reports them once."""
    from commonlang.frontend.fast_parser import NotAccepted, parse_fast

    builder = _TreeBuilder(source, Reporter())
    try:
        program = parse_fast(source, builder)
    except NotAccepted:
        return None, None
    if reporter is not None:
        reporter.extend(builder.reporter.diagnostics)
        builder.reporter = reporter
    return program, builder


# ----- nesting -------------------------------------------------------------------

# docs/language.md#limits: brackets nest at most this deep. The parser, the checker and
# the generated programs all recurse once per level, and Python, the EV3's language,
# refuses 100 levels of indentation and 200 of parentheses; 64 leaves room for what
# lowering adds (a loop's own level, `_wrap(...)` around arithmetic).
MAX_NESTING = 64
_BRACKETS = lexicon.code_pattern(r"[(){}\[\]]")
_CLOSING = {")": "(", "}": "{", "]": "["}
_OPENING = frozenset(_CLOSING.values())


def _check_nesting(source: SourceFile):
    """A located error for brackets nested deeper than MAX_NESTING, found by a
    scan of the text before the (recursive) parser runs; strings and comments are
    skipped, unbalanced brackets are left to the parser to report."""
    depth = 0
    for match in _BRACKETS.finditer(source.text):
        # (a comment or a string found on the way is never one of these exactly)
        bracket = match.group()
        if bracket in _OPENING:
            depth += 1
            if depth > MAX_NESTING:
                line, col = source.position(match.start())
                raise CompileError([Diagnostic(
                    Severity.ERROR, f"brackets nested more than {MAX_NESTING} deep",
                    source.path, line, col, 1,
                    notes=("split the expression or the statement with local variables "
                           "or methods",), code="E0111")])
        elif bracket in _CLOSING:
            depth = max(depth - 1, 0)


# ----- syntax errors -----------------------------------------------------------

_EXPRESSION_STARTERS = {"a literal", "a name", "'('", "'-'", "'!'"}
_STATEMENT_STARTERS = {"'int'", "'boolean'", "'string'", "a name", "'if'", "'while'", "'for'",
                       "'return'", "'{'"}
# the words of goals and tasks: no keywords, and a name may stand where they do
_GOAL_WORDS = {"world", "achieve", "observe"}
# regex rules of the grammar, by rule name, as a person would call them
_RULE_LABELS = {"Name": "a name", "BinarySymbol": "an operator",
                "IncrementOperator": "'++' or '--'", "AssignmentOperator": "'='"}


def _describe(rule):
    """How a person calls what the parser wanted; None for what is never 'expected'."""
    name = getattr(rule, "rule_name", "")
    if name == "Comment":
        return None   # comments may stand anywhere; they are never what is missing
    if name == "EOF":
        return "end of file"
    if getattr(rule, "to_match", "") in _GOAL_WORDS:
        return None   # they start goal forms only; saying so would crowd every message
    if name in _RULE_LABELS:
        return _RULE_LABELS[name]
    text = getattr(rule, "to_match", "")
    if text.startswith("[0-9]+|"):
        return "a literal"
    return f"'{text}'"


def _syntax_diagnostic(source: SourceFile, exc) -> Diagnostic:
    """What was expected, what was found, and where a person would look."""
    expected = []
    for rule in exc.expected_rules:
        label = _describe(rule)
        if label is not None and label not in expected:
            expected.append(label)
    if {"a literal", "a name"} <= set(expected):
        expected = ["an expression"] + [e for e in expected if e not in _EXPRESSION_STARTERS]
    if set(expected) >= _STATEMENT_STARTERS:
        expected = ["a statement"] + [e for e in expected if e not in _STATEMENT_STARTERS]
    if "an operator" in expected and "'('" in expected:
        expected.remove("'('")   # a call's '(' after a name is rarely what is missing
    line, col = exc.line, exc.col
    text = source.text
    offset = source._line_starts[line - 1] + col - 1 if line <= len(source._line_starts) \
        else len(text)
    found = lexicon.SCANNER.match(text, offset) if offset < len(text) else None
    if found is not None and found.lastgroup == "space":
        found = None
    opener, closer = lexicon.BLOCK_COMMENT
    if found is not None and found.lastgroup == "open_comment":
        return Diagnostic(Severity.ERROR, f"comment is not closed: this '{opener}' has no "
                          f"'{closer}'", source.path, line, col, len(opener),
                          (f"a block comment ends with {closer}",), code="E0102")
    decimal = _decimal_literal(source, offset)
    if decimal is not None:
        return decimal
    if "'}'" in expected and (found is None or found.group() == "metamethodscollection"):
        unclosed = _unclosed_block(source, offset)
        if unclosed is not None:
            return unclosed
    notes = []
    if found is None:
        rest = text[offset:].lstrip()
        found_text = "end of file" if not rest else f"'{rest[0]}'"
        length = 1
        if not rest and "'metamethodscollection'" in expected and \
                not re.search(r"\bmetamethodscollection\b", text):
            # the most common reason: a file that has only scripts (docs/language.md#files)
            notes.append("a file ends with one 'metamethodscollection { meta ...; }' "
                         "block declaring the metamethods its scripts call")
    else:
        token = found.group()
        found_text = f"'{token}'"
        length = len(token)
        quote = token[0]
        if found.lastgroup == "open_string":
            return Diagnostic(Severity.ERROR, "string literal is not closed on its line",
                              source.path, line, col, length,
                              (f"a string ends with {quote} on the line it starts",),
                              code="E0103")
        if token == "=" and "an operator" in expected:
            notes.append("'=' assigns a value; '==' compares")
    before = text[:offset].rstrip()
    typed = re.search(lexicon.WORD + r"\Z", before)
    if "'='" in expected and "'('" in expected and typed and "\n" in text[len(before):offset]:
        # a name alone at the end of its line (half typed): point at it, not at what
        # comes on the next line
        line, col = source.position(typed.start())
        return Diagnostic(Severity.ERROR, f"'{typed.group()}' is not a statement: expected "
                          f"'=', '(' or '++'/'--' after it, found {found_text}",
                          source.path, line, col, len(typed.group()), tuple(notes),
                          code="E0104")
    if "';'" in expected and "\n" in text[len(before):offset]:
        # like gcc and rustc: a missing ';' is reported right after what precedes it,
        # not at the start of the next line
        line, col = source.position(len(before))
        length = 1
    wanted = expected[0] if len(expected) == 1 else ", ".join(expected[:-1]) + " or " + expected[-1]
    return Diagnostic(Severity.ERROR, f"expected {wanted}, found {found_text}",
                      source.path, line, col, length, tuple(notes), code="E0101",
                      fields=as_fields({"expected": expected, "found": found_text}))


_DECIMAL = re.compile(r"[0-9]*\.[0-9]+")


def _decimal_literal(source, offset):
    """`1.5` or `.5` where the parser stopped at the '.': a number CommonLang cannot
    write (docs/language.md#types: int is its only number type), said as such
    instead of as a stray '.'; None otherwise."""
    text = source.text
    if not text.startswith(".", offset):
        return None
    start = offset
    while start > 0 and text[start - 1].isdigit():
        start -= 1
    if start > 0 and (text[start - 1].isalnum() or text[start - 1] == "_"):
        return None                              # a name's digits: x1.5 is no number
    match = _DECIMAL.match(text, start)
    if match is None or match.end() <= offset + 1:
        return None
    literal = match.group()
    ratio = Fraction(literal)
    line, col = source.position(start)
    return Diagnostic(Severity.ERROR, f"'{literal}' is a decimal number: CommonLang has "
                      "no decimal literals", source.path, line, col, len(literal),
                      ("its numbers are whole (int): write the value in a smaller unit "
                       "(1.5 s as 1500 ms, 2.5 cm as 25 mm)",
                       f"or scale with whole numbers: (x * {ratio.numerator}) / "
                       f"{ratio.denominator} is x times {literal}"), code="E0114")


_BRACES = lexicon.code_pattern(r"[{}]")


def _unclosed_block(source, offset):
    """The block a missing '}' leaves open, found by the braces before `offset` and
    their indentation: the first '{' closed by a '}' that starts its line indented
    differently from the line that opened it, else the innermost '{' still open.
    None when every block is closed."""
    opened, suspect = [], None
    for match in _BRACES.finditer(source.text, 0, offset):
        if match.group() == "{":
            opened.append(match.start())
        elif match.group() == "}" and opened:
            start = opened.pop()
            before, indent = _line_before(source, match.start())
            if suspect is None and not before.strip() and \
                    indent != _line_before(source, start)[1]:
                suspect = (start, match.start())
    if not opened:
        return None
    start = suspect[0] if suspect else opened[-1]
    line, col = source.position(start)
    notes = [(f"the '}}' at line {source.position(suspect[1])[0]} is indented like "
              "another block: it may close this one too early")] if suspect else []
    return Diagnostic(Severity.ERROR, "this block is not closed: a '}' is missing",
                      source.path, line, col, 1, tuple(notes), code="E0105")


def _line_before(source, offset):
    """(the text of its line before `offset`, that line's indentation)."""
    line_start = source._line_starts[source.position(offset)[0] - 1]
    before = source.text[line_start:offset]
    line = source.text[line_start:].split("\n", 1)[0]
    return before, len(line) - len(line.lstrip())


# ----- textX model -> syntax tree -------------------------------------------------

# docs/language.md#string-literals: the escapes are the lexicon's; \uXXXX is read
# separately
_ESCAPES = lexicon.ESCAPES
_ESCAPES_NOTE = ("the escapes are " + " ".join("\\" + letter for letter in _ESCAPES) +
                 f" and \\{lexicon.UNICODE_ESCAPE} with four hex digits")
_HEX4 = re.compile(f"[0-9A-Fa-f]{{1,{lexicon.UNICODE_DIGITS}}}")
_LOW_SURROGATE = re.compile(r"\\u([dD][c-fC-F][0-9A-Fa-f]{2})")


class _TreeBuilder:
    """Walks the textX model once and builds syntax.py nodes with positions."""

    def __init__(self, source: SourceFile, reporter: Reporter) -> None:
        self.source = source
        self.reporter = reporter
        self.text = source.text

    def pos(self, obj):
        return self.source.position(obj._tx_position)

    def name_col(self, obj, name, skip=0):
        """Column of `name` inside the text of obj (after `skip` characters)."""
        start = obj._tx_position + skip
        found = self.text.find(name, start)
        return self.source.position(found if found >= 0 else start)[1]

    def lexical_warnings(self) -> None:
        """Report what the text's characters warn of (characters.py), before the
        warnings of its syntax: both parsers call this first."""
        self.reporter.extend(bidi_warnings(self.source))

    def program(self, model) -> s.Program:
        self.lexical_warnings()
        scripts = [self.script(x) for x in model.scripts]
        coll = model.collection
        metas = [self.metamethod(m) for m in coll.metamethods]
        return s.Program(1, 1, self.source.path, scripts, metas)

    def script(self, obj) -> s.Script:
        line, col = self.pos(obj)
        targets = []
        for pair in obj.targets:
            pline, pcol = self.pos(pair)
            targets.append(s.TargetPair(pline, pcol, pair.kind, pair.config,
                                        self.name_col(pair, pair.kind),
                                        self.name_col(pair, pair.config, len(pair.kind) + 1)))
        globals_, methods, worlds = [], [], []
        for member in obj.members:
            kind = member.__class__.__name__
            mline, mcol = self.pos(member)
            if kind == "World":
                worlds.append(self.world(member))
            elif kind == "Method":
                methods.append(s.Method(mline, mcol, member.type, member.name,
                                        self.params(member.parameters, member.name,
                                                    member.type),
                                        self.block(member.body),
                                        self.name_col(member, member.name, len(member.type))))
            else:
                globals_.append(s.GlobalVar(mline, mcol, member.type, member.name,
                                            self.expr(member.initial) if member.initial else None,
                                            self.name_col(member, member.name, len(member.type))))
        return s.Script(line, col, obj.name, targets, globals_, methods,
                        self.name_col(obj, obj.name, len("script")), worlds)

    def world(self, obj) -> s.World:
        line, col = self.pos(obj)
        objects, facts, topics = [], [], []
        for entry in obj.entries:
            if entry.__class__.__name__ == "GoalTopic":
                eline, ecol = self.pos(entry)
                tline, tcol = self.pos(entry.topic)
                topics.append(s.GoalTopic(eline, ecol,
                                          self._literal(entry.topic.value, tline, tcol)))
            elif entry.__class__.__name__ == "WorldObjects":
                eline, ecol = self.pos(entry)
                cols = self.word_cols(entry._tx_position + len(entry.type), entry.names)
                objects.append(s.WorldObjects(eline, ecol, entry.type, list(entry.names), cols))
            else:
                facts.append(self.fact(entry.fact))
        return s.World(line, col, objects, facts, topics)

    def fact(self, obj) -> s.Fact:
        line, col = self.pos(obj)
        cols = self.word_cols(obj._tx_position + len(obj.name), obj.arguments)
        return s.Fact(line, col, obj.name, list(obj.arguments), cols)

    def word_cols(self, start, names) -> list:
        """The columns of `names`, found as whole words in that order from `start`
        (textX keeps no position for a plain matched name)."""
        cols = []
        for name in names:
            found = re.compile(rf"\b{name}\b").search(self.text, start)
            offset = found.start() if found else start
            cols.append(self.source.position(offset)[1])
            start = offset + len(name)
        return cols

    def metamethod(self, obj) -> s.MetamethodDecl:
        line, col = self.pos(obj)
        return s.MetamethodDecl(line, col, obj.type, obj.name,
                                self.params(obj.parameters, obj.name, "meta " + obj.type),
                                self.name_col(obj, obj.name, len("meta") + len(obj.type) + 1))

    def param(self, obj) -> s.Param:
        line, col = self.pos(obj)
        return s.Param(line, col, obj.type, obj.name)

    def params(self, listing, name, declared) -> list:
        """The parameters of a method or metamethod declaration."""
        params = [self.param(p) for p in self._elements(listing, "parameter")]
        self.warn_extra_commas(listing.first is not None, self._commas(listing, "parameter"),
                               "parameter", name,
                               lambda: self.declaration_reading(declared, name, params))
        return params

    def arguments(self, listing, name) -> list:
        """The arguments of a call."""
        elements = self._elements(listing, "argument")
        # the arguments first, so that the warnings of a call inside come first, in
        # the order the fast parser (fast_parser.py) finds them
        args = [self.expr(a) for a in elements]
        self.warn_extra_commas(listing.first is not None, self._commas(listing, "argument"),
                               "argument", name, lambda: self.call_reading(
                                   name, [(a._tx_position, a._tx_position_end) for a in elements]))
        return args

    # `X? (',' X?)*` (grammar: ParameterList, ArgumentList): the first
    # implementation let list elements out, and docs/language.md#original-forms keeps that, each
    # comma that separates nothing ignored with a warning.

    @staticmethod
    def _elements(listing, what):
        slots = [listing.first] + [getattr(tail, what) for tail in listing.rest]
        return [x for x in slots if x is not None]

    @staticmethod
    def _commas(listing, what):
        return [(tail._tx_position, getattr(tail, what) is not None) for tail in listing.rest]

    def warn_extra_commas(self, first, commas, what, name, reading) -> None:
        """Warn at each comma that is not needed between two elements.

        `first`: the list starts with an element; `commas`: (offset of a comma,
        whether an element follows it) in order; `reading()` says how the list is
        read (built only when there is a warning)."""
        if not commas:
            return
        later = sum(follows for _, follows in commas)
        # an element stands since the last comma that was needed
        pending = first
        for offset, follows in commas:
            if pending and later > 0:
                pending = follows                   # this comma separates two elements
            else:
                line, col = self.source.position(offset)
                self.reporter.warning(f"empty {what} in the {what} list of '{name}': the "
                                      "extra ',' is ignored", self.source.path, line, col,
                                      notes=[reading()], code="W0101")
                pending = pending or follows
            later -= follows

    @staticmethod
    def declaration_reading(declared, name, params) -> str:
        shown = ", ".join(f"{p.type} {p.name}" for p in params)
        return f"the declaration is read as {declared} {name}({shown})"

    def call_reading(self, name, spans) -> str:
        """How a call is read, its arguments given as (start, end) offsets."""
        shown = ", ".join(re.sub(r"\s*\n\s*", " ", self.text[a:b].strip()) for a, b in spans)
        return f"the call is read as {name}({shown})"

    # statements

    def block(self, obj) -> s.Block:
        line, col = self.pos(obj)
        end_line, end_col = self.source.position(obj._tx_position_end - 1)
        return s.Block(line, col, [self.statement(x) for x in obj.statements], end_line, end_col)

    def statement(self, obj):
        kind = obj.__class__.__name__
        line, col = self.pos(obj)
        if kind == "VariableDeclaration":
            return s.VarDecl(line, col, obj.type, obj.name,
                             self.expr(obj.initial) if obj.initial is not None else None,
                             self.name_col(obj, obj.name, len(obj.type)))
        if kind == "NameStatement":
            if obj.increment:
                return s.Increment(line, col, obj.target, obj.increment)
            if obj.assignment:
                return s.Assign(line, col, obj.target, obj.assignment, self.expr(obj.value))
            call = s.Call(line, col, obj.target, self.arguments(obj.call, obj.target))
            return s.CallStmt(line, col, call)
        if kind == "IfStatement":
            # in text order, as the fast parser reads it (literal errors and
            # warnings come in the same order)
            condition, then = self.expr(obj.condition), self.block(obj.then)
            otherwise = None
            if obj.otherwise is not None:
                otherwise = self.statement(obj.otherwise)
                if not isinstance(otherwise, (s.If, s.Block)):
                    # `else Idle(1);` means `else { Idle(1); }` (docs/language.md#statements): a
                    # block of its own, so a declaration there is local to it
                    end_line, end_col = self.source.position(obj.otherwise._tx_position_end - 1)
                    otherwise = s.Block(otherwise.line, otherwise.col, [otherwise],
                                        end_line, end_col)
            return s.If(line, col, condition, then, otherwise)
        if kind == "AchieveStatement":
            return s.Achieve(line, col, [self.fact(f) for f in obj.facts])
        if kind == "ObserveStatement":
            return s.Observe(line, col, self.fact(obj.fact), not obj.negated)
        if kind == "WhileStatement":
            return s.While(line, col, self.expr(obj.condition), self.block(obj.body))
        if kind == "ForStatement":
            return s.For(line, col,
                         self.statement(obj.init) if obj.init is not None else None,
                         self.expr(obj.condition) if obj.condition is not None else None,
                         self.statement(obj.step) if obj.step is not None else None,
                         self.block(obj.body))
        if kind in ("ReturnStatement", "BareReturn"):
            return s.Return(line, col, self.expr(obj.value) if obj.value is not None else None)
        if kind == "Block":
            return self.block(obj)
        raise AssertionError(f"unknown statement {kind}")

    # expressions

    def expr(self, obj):
        kind = obj.__class__.__name__
        if kind == "Expression":
            operands = [self.expr(o) for o in obj.operands]
            if len(operands) == 1:
                return operands[0]
            operators = [(op.symbol, op) for op in obj.operators]
            return fold_precedence(operands, operators, self._binary)
        line, col = self.pos(obj)
        if kind == "Literal":
            return self._literal(obj.value, line, col)
        if kind == "AchieveExpression":
            return s.AchieveExpr(line, col, [self.fact(f) for f in obj.facts])
        if kind == "Reference":
            if obj.call:
                return s.Call(line, col, obj.name, self.arguments(obj.call, obj.name))
            return s.VarRef(line, col, obj.name)
        if kind == "UnaryOperation":
            operand = obj.operand
            # `-2147483648` is a valid int although 2147483648 alone is not.
            if obj.operator == "-" and operand.__class__.__name__ == "Literal" \
                    and operand.value[0].isdigit():
                return self._integer(operand.value, line, col, negative=True)
            return s.Unary(line, col, obj.operator, self.expr(operand))
        raise AssertionError(f"unknown expression {kind}")

    def _literal(self, text, line, col):
        first = text[0]
        if first.isdigit():
            return self._integer(text, line, col, negative=False)
        if first in "\"'":
            return s.StringLiteral(line, col, self._string(text, line, col), len(text))
        return s.BoolLiteral(line, col, text == "true")

    def _binary(self, symbol, token, left, right):
        op_line, op_col = self.pos(token)
        if symbol in NEGATED:
            inner = s.Binary(left.line, left.col, NEGATED[symbol], left, right, op_line, op_col)
            return s.Unary(left.line, left.col, "!", inner)
        return s.Binary(left.line, left.col, symbol, left, right, op_line, op_col)

    def _integer(self, digits, line, col, negative):
        # int() of thousands of digits is slow, and from 4,301 digits CPython refuses
        # it; a literal with more than 10 significant digits is too big anyway
        significant = digits.lstrip("0")
        value = int(significant or "0") if len(significant) <= 10 else None
        length = len(digits) + (1 if negative else 0)
        limit = INT32_MAX + 1 if negative else INT32_MAX
        if value is None or value > limit:
            sign = "-" if negative else ""
            shown = f"{sign}{digits}" if len(digits) <= 40 else \
                f"{sign}{digits[:12]}...{digits[-4:]} ({len(digits)} digits)"
            self.reporter.error(f"integer literal {shown} does not fit in a 32-bit int",
                                self.source.path, line, col, length,
                                notes=["int ranges from -2147483648 to 2147483647"],
                                code="E0106")
            value = 0
        return s.IntLiteral(line, col, -value if negative else value, length)

    def _string(self, text, line, col):
        """The value of a string literal (either quote) with its escapes read."""
        out = []
        i, body = 0, text[1:-1]
        while i < len(body):
            at = col + 1 + i             # a literal never spans lines
            if body[i] != "\\":
                # the run up to the next escape in one piece: a literal of megabytes
                # is a few slices, not a list of its characters
                end = body.find("\\", i)
                end = len(body) if end < 0 else end
                run = body[i:end]
                nul = run.find("\0")
                while nul >= 0:
                    self._nul(line, at + nul, 1)
                    nul = run.find("\0", nul + 1)
                out.append(run)
                i = end
                continue
            nxt = body[i + 1]
            if nxt == "u":
                code, length = self._unicode_escape(body, i, line, at)
                if code is not None:
                    out.append(code)
                i += length
                continue
            if nxt not in _ESCAPES:
                self.reporter.error(f"unknown escape sequence '\\{nxt}' in string",
                                    self.source.path, line, at, 2, notes=[_ESCAPES_NOTE],
                                    code="E0107")
                out.append(nxt)
            else:
                out.append(_ESCAPES[nxt])
            i += 2
        return "".join(out)

    def _unicode_escape(self, body, i, line, at):
        """`\\uXXXX` at body[i] -> (character or None after an error, length read).

        As in Java, each escape is one UTF-16 code unit: a character beyond U+FFFF
        is written as a surrogate pair, `\\ud83d\\ude00`, and read as one."""
        digits = _HEX4.match(body, i + 2)
        if digits is None or len(digits.group()) < 4:
            found = len(digits.group()) if digits else 0
            self.reporter.error("'\\u' must be followed by four hexadecimal digits",
                                self.source.path, line, at, 2 + found,
                                notes=["e.g. \\u00e9 for \u00e9"], code="E0108")
            return None, 2 + found
        unit = int(digits.group(), 16)
        if 0xD800 <= unit <= 0xDBFF:
            low = _LOW_SURROGATE.match(body, i + 6)
            if low:
                pair = (unit - 0xD800) * 0x400 + int(low.group(1), 16) - 0xDC00 + 0x10000
                return chr(pair), 12
        if 0xD800 <= unit <= 0xDFFF:
            self.reporter.error(f"'\\u{digits.group()}' is half of a UTF-16 surrogate pair "
                                "and stands for no character on its own", self.source.path,
                                line, at, 6,
                                notes=["a character beyond U+FFFF is written as a pair: "
                                       "\\ud83d\\ude00 for U+1F600"], code="E0109")
            return None, 6
        if unit == 0:
            self._nul(line, at, 6)
        return chr(unit), 6

    def _nul(self, line, col, length) -> None:
        self.reporter.error("a string cannot hold the character U+0000", self.source.path,
                            line, col, length,
                            notes=["a C++ target's string would end there, so the same "
                                   "script would print differently on each robot"],
                            code="E0110")
