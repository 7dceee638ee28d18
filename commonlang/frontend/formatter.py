"""The CommonLang formatter (`colc fmt`, and formatting in the language server).

It works on tokens, not on the syntax tree, because the tree has no comments: the
text is cut into tokens (comments included), and written out again with one
statement or member per line, braces in the K&R style docs/language.md uses, one space
around binary operators and after commas, the indentation of the block depth, and
at most one blank line where the text had blank lines. A statement the text broke
over lines stays broken at the same tokens, its later lines indented one level
deeper. A comment stays where it
was: at the end of its line when it followed code there, on a line of its own
otherwise.

Only a text that parses is formatted, and the result is parsed again and compared
with the original's syntax tree (positions aside): a formatter bug raises
FormatError instead of changing what a program means. Formatting is idempotent:
the layout depends only on the tokens, on where the comments are and on where
the blank lines were, and the output keeps all three.
"""

from __future__ import annotations

from dataclasses import dataclass

from commonlang.diagnostics import CompileError
from commonlang.frontend import lexicon
from commonlang.frontend import syntax as s
from commonlang.frontend.parser import parse
from commonlang.frontend.source import SourceFile


class FormatError(Exception):
    """The text cannot be formatted; `diagnostics` says why (a syntax error)."""

    def __init__(self, message, diagnostics=()) -> None:
        super().__init__(message)
        self.diagnostics = list(diagnostics)


# the formatter's classes of the lexicon's tokens (a symbol is 'op' or 'punct');
# a name and a number are both a 'word'
_CLASSES = {"word": "word", "number": "word", "comment": "comment", "string": "string",
            "open_comment": "other", "open_string": "other", "other": "other"}

# words after which a '(' is not a call's: the reserved words of the grammar
_KEYWORDS = frozenset(lexicon.RESERVED)
_POSITIONS = {"line", "col", "end_line", "end_col", "op_line", "op_col", "name_col",
              "kind_col", "config_col", "length", "file", "arg_cols", "name_cols"}


@dataclass
class _Token:
    kind: str
    text: str
    newlines_before: int     # newlines in the blank text before it
    unary: bool = False      # a prefix '-' or '!'
    end: int = -1            # offset of its last character in the text


def _tokens(text):
    out, newlines = [], 0
    for kind, piece, offset in lexicon.scan(text):
        if kind == "space":
            newlines += piece.count("\n")
            continue
        if kind == "symbol":
            kind = "punct" if piece in lexicon.PUNCTUATION else "op"
        out.append(_Token(_CLASSES.get(kind, kind), piece, newlines,
                          end=offset + len(piece) - 1))
        newlines = 0
    return out, newlines


# the statements that end with a ';' (a while or for after `else` ends at its '}')
_SEMICOLON_STATEMENTS = (s.VarDecl, s.Assign, s.Increment, s.CallStmt, s.Return)


def _bare_else_ends(node, found):
    """(line, col) where each `else` statement written without its ';' may end: the
    first implementation's form `else Idle(1)` (docs/language.md#statements). Such a
    statement stands in a Block the parsers make for it, which starts where the
    statement does (a block in braces starts at its '{')."""
    if isinstance(node, list):
        for item in node:
            _bare_else_ends(item, found)
    elif isinstance(node, s.Node):
        if isinstance(node, s.If) and isinstance(node.otherwise, s.Block):
            block = node.otherwise
            inner = block.statements[0] if len(block.statements) == 1 else None
            if isinstance(inner, _SEMICOLON_STATEMENTS) and \
                    (block.line, block.col) == (inner.line, inner.col):
                found.add((block.end_line, block.end_col))
        for key, value in vars(node).items():
            if key not in _POSITIONS:
                _bare_else_ends(value, found)
    return found


def _add_else_semicolons(tokens, ends, source) -> None:
    """A ';' after each bare `else` statement that has none, so that the layout (which
    ends a statement at its ';') and the text read the same."""
    out = []
    for i, token in enumerate(tokens):
        out.append(token)
        if token.kind != "comment" and token.text != ";" and \
                source.position(token.end) in ends:
            after = _next_code(tokens, i)
            if after is None or after.text != ";":
                out.append(_Token("punct", ";", 0, end=token.end))
    tokens[:] = out


class _Writer:
    """Lines being written: indentation by depth, continuation lines deeper."""

    def __init__(self, indent) -> None:
        self.indent = indent
        self.lines: list[str] = []
        self.current = ""
        self.depth = 0
        self.continuation = False

    @property
    def at_line_start(self) -> bool:
        return not self.current

    def newline(self) -> None:
        if self.current.strip():
            self.lines.append(self.current.rstrip())
        self.current = ""

    def blank(self) -> None:
        self.newline()
        if self.lines and self.lines[-1] != "":
            self.lines.append("")

    def write(self, text, space_before) -> None:
        if not self.current:
            self.current = self.indent * (self.depth + (1 if self.continuation else 0))
        elif space_before:
            self.current += " "
        self.current += text

    def text(self):
        self.newline()
        while self.lines and self.lines[-1] == "":
            self.lines.pop()
        return "\n".join(self.lines) + "\n"


def _layout(tokens, indent):
    out = _Writer(indent)
    for_parens = []        # paren depths at which a for's header opened
    paren = 0
    previous = None        # the previous token that is not a comment
    for i, token in enumerate(tokens):
        t = token.text
        nxt = tokens[i + 1] if i + 1 < len(tokens) else None
        in_statement = previous is not None and previous.text not in (";", "{", "}")
        if token.kind == "comment":
            if token.newlines_before or previous is None:
                if token.newlines_before > 1:
                    out.blank()
                else:
                    out.newline()
                out.continuation = in_statement
                out.write(t, False)
            else:
                out.write(t, True)
            # a line comment ends its line; so does any comment the text ended a line with
            if t.startswith("//") or (nxt is not None and nxt.newlines_before):
                out.newline()
                out.continuation = in_statement
            continue
        if out.at_line_start and token.newlines_before > 1 and previous is not None \
                and t != "}":
            out.blank()
        if t == "}":
            out.newline()
            out.depth = max(out.depth - 1, 0)
            out.continuation = False
            out.write("}", False)
            after = _next_code(tokens, i)
            if after is None or after.text not in ("else", ";", ")", ","):
                _end_line(out, nxt)
        elif t == "{":
            out.write("{", not out.at_line_start)
            out.depth += 1
            out.continuation = False
            paren = 0
            _end_line(out, nxt)
        elif t == ";" and not for_parens:
            out.write(";", False)
            out.continuation = False
            paren = 0
            _end_line(out, nxt)
        else:
            if token.newlines_before and in_statement and not out.at_line_start:
                # a statement the text broke over lines stays broken there
                out.newline()
                out.continuation = True
            out.write(t, not out.at_line_start and _space_between(previous, token))
            if t == "(":
                paren += 1
                if previous is not None and previous.text == "for":
                    for_parens.append(paren)
            elif t == ")":
                if for_parens and for_parens[-1] == paren:
                    for_parens.pop()
                paren -= 1
        previous = token
    return out.text()


def _next_code(tokens, i):
    for token in tokens[i + 1:]:
        if token.kind != "comment":
            return token
    return None


def _end_line(out, nxt) -> None:
    """End the output line, unless a comment follows on the same source line (the
    main loop then writes it at the end of this line first)."""
    if nxt is not None and nxt.kind == "comment" and not nxt.newlines_before:
        return
    out.newline()


def _mark_unary(tokens) -> None:
    """Tell prefix '-' and '!' from binary ones: prefix where no operand ends before.
    A '--' where no variable precedes it is two prefix minuses (`--x` is `-(-x)`:
    there is no decrement inside an expression). Returns the token list."""
    split: list[_Token] = []
    for token in tokens:
        if token.text == "--" and not (split and split[-1].kind == "word"
                                       and split[-1].text not in _KEYWORDS):
            split.append(_Token("op", "-", token.newlines_before))
            split.append(_Token("op", "-", 0))
        else:
            split.append(token)
    tokens[:] = split
    previous = None
    for token in tokens:
        if token.kind == "comment":
            continue
        token.unary = token.kind == "op" and token.text in ("-", "!") and not (
            previous is not None and (previous.text == ")" or previous.kind == "string" or
                                      (previous.kind == "word" and
                                       previous.text not in _KEYWORDS and
                                       # `observe !fact;` (a goal form, see the grammar)
                                       not (previous.text == "observe" and
                                            token.text == "!"))))
        previous = token


def _space_between(previous, token):
    """Whether one space separates two tokens on a line."""
    t, p = token.text, previous.text
    if t in (")", ",", ";", "++", "--") or p == "(":
        return False
    if getattr(previous, "unary", False):
        return p == t == "-"            # -x, !done; but - -x, never a '--' look-alike
    if t == "(":
        # a call or a target pair's name hugs its '('; a keyword or operator does not
        return not (previous.kind == "word" and p not in _KEYWORDS)
    return True


def _shape(node):
    """A syntax tree as plain data without positions: what a program means."""
    if isinstance(node, list):
        return [_shape(x) for x in node]
    if isinstance(node, s.Node):
        return (type(node).__name__, tuple((k, _shape(v)) for k, v in vars(node).items()
                                           if k not in _POSITIONS and
                                           k not in ("type", "symbol", "callee")))
    return node


def _parsed(path, text):
    try:
        return parse(SourceFile(path, text))
    except CompileError as exc:
        raise FormatError("the text does not parse", exc.diagnostics) from None


def format_text(text: str, path: str = "<text>", indent: str = "    ") -> str:
    """The formatted text; FormatError when it does not parse."""
    text = text.removeprefix("\ufeff").replace("\r\n", "\n")
    before = _parsed(path, text)
    tokens, _ = _tokens(text)
    if any(t.kind == "other" for t in tokens):
        raise FormatError("the text holds a character colc does not know")
    _add_else_semicolons(tokens, _bare_else_ends(before, set()), SourceFile(path, text))
    _mark_unary(tokens)
    formatted = _layout(tokens, indent)
    after = _parsed(path, formatted)
    if _shape(before) != _shape(after):
        raise FormatError("formatting would change the program (a formatter bug); "
                          "the text was left as it is")
    return formatted
