"""The tokens of CommonLang, defined once: comments, string literals and their
escapes, numbers, names, whitespace, operators and punctuation.

grammar/commonlang.tx spells the terminals as regular expressions (its rules
Comment, Literal and Name); they are read here from the grammar's text, not from
the textX metamodel, because the fast parser and the editors must not pay for
building the metamodel. Every scanner of CommonLang text (the fast parser, the
syntax errors of the textX path, the formatter, the incremental parser, the
editor's outline and completion, the studio, the TextMate grammar) is built from
what this module holds. What the grammar cannot say is written here once, from
docs/language.md: which characters are whitespace (textX is given the same set as
its `ws`), the escapes a string may hold, the spellings of the operators.
tests/test_lexicon.py checks what was read against the metamodel.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from functools import cache

from commonlang.frontend import expressions
from commonlang.frontend.literal_pattern import string_pattern
from commonlang.resources import data_dir

# docs/language.md#comments-and-layout: exactly Arpeggio's default `ws`, given
# to textX explicitly (parser.metamodel) so the two parsers cannot differ
WHITESPACE = " \t\r\n"
# docs/language.md#string-literals: the escapes of the first implementation's (Java-like)
# strings, and \u with exactly four hexadecimal digits (one UTF-16 code unit)
ESCAPES = {'"': '"', "'": "'", "\\": "\\", "n": "\n", "t": "\t", "r": "\r", "b": "\b",
           "f": "\f"}
UNICODE_ESCAPE, UNICODE_DIGITS = "u", 4
# the grammar's string matches that are neither words nor operators
PUNCTUATION = ("(", ")", "{", "}", ",", ";")
ASSIGNMENT_OPERATORS = ("=", "+=", "-=", "*=", "/=")
INCREMENT_OPERATORS = ("++", "--")
OPERATORS = tuple(dict.fromkeys((*expressions.BINARY_PRECEDENCE, *expressions.UNARY_OPERATORS,
                                 *ASSIGNMENT_OPERATORS, *INCREMENT_OPERATORS)))
# longest first, so that a scanner reads '!&&' as one token and not '!' then '&&'
SYMBOLS = tuple(sorted(dict.fromkeys(OPERATORS + PUNCTUATION), key=len, reverse=True))

# Unicode's bidirectional controls (embeddings, overrides, isolates and the implicit
# marks): they reorder how a text is shown, which is how a Trojan Source attack
# (CVE-2021-42574) makes code look other than what the compiler reads
BIDI_CONTROLS = frozenset("\u202a\u202b\u202c\u202d\u202e\u2066\u2067\u2068\u2069"
                          "\u200e\u200f\u061c")


# ----- reading the grammar -------------------------------------------------------------

# `Rule: /regex/;` or `Rule: attribute=/regex/;`: a rule that is one regular
# expression; textX ends the expression at the first '/' not escaped
_MATCH_RULE = re.compile(r"^(?P<rule>[A-Za-z_]\w*):\s*(?:\w+=)?/(?P<regex>(?:\\.|[^/\\\n])*)/\s*;",
                         re.MULTILINE)


def grammar_rules(text: str) -> dict:
    """{rule name: regular expression} of the grammar's rules that are one regular
    expression, read from the text of a .tx grammar."""
    return {m["rule"]: m["regex"] for m in _MATCH_RULE.finditer(text)}


def _pieces(pattern):
    """The pattern cut into its atoms: an escape, a character class, a bracket, or
    one character; enough to see the structure of the grammar's expressions."""
    return re.findall(r"\\.|\[\^?\]?(?:\\.|[^\]\\])*\]|\(\?(?:[:!=]|<[=!]|P<\w+>)|.",
                      pattern, re.DOTALL)


def alternatives(pattern: str) -> list:
    """The top-level alternatives of a regular expression."""
    out, current, depth = [], "", 0
    for piece in _pieces(pattern):
        if piece == "|" and depth == 0:
            out.append(current)
            current = ""
            continue
        depth += piece.startswith("(") - (piece == ")")
        current += piece
    return out + [current]


def non_capturing(pattern: str) -> str:
    """The pattern with its plain groups made non-capturing, so that it can stand
    inside a scanner whose named groups tell the kind of a token."""
    return "".join("(?:" if piece == "(" else piece for piece in _pieces(pattern))


def literal_prefix(pattern: str) -> tuple:
    """(the literal text a pattern starts with, the rest of the pattern)."""
    text = ""
    pieces = _pieces(pattern) + [""]
    for i, piece in enumerate(pieces[:-1]):
        if pieces[i + 1][:1] in ("*", "+", "?", "{"):
            return text, "".join(pieces[i:])      # a quantified character is no literal
        if len(piece) == 2 and piece[0] == "\\" and not piece[1].isalnum():
            text += piece[1]
        elif len(piece) == 1 and piece not in ".^$*+?{}[]()|\\":
            text += piece
        else:
            return text, "".join(pieces[i:])
    return text, ""


class GrammarChanged(RuntimeError):
    """grammar/commonlang.tx no longer has a terminal in the shape read here."""


def _lexical_rules():
    text = (data_dir("grammar") / "commonlang.tx").read_text(encoding="utf-8")
    rules = grammar_rules(text)
    missing = [r for r in ("Comment", "Literal", "Name") if r not in rules]
    if missing:
        raise GrammarChanged(f"grammar/commonlang.tx has no rule {', '.join(missing)} "
                             "written as one regular expression")
    return rules


def _comments(pattern):
    """(line marker, (block opener, block closer)) of the grammar's Comment rule,
    `//[^\\n]*|/\\*[\\s\\S]*?\\*/` in shape."""
    pieces = alternatives(pattern)
    if len(pieces) != 2:
        raise GrammarChanged(f"the Comment rule {pattern!r} is no longer a line comment "
                             "and a block comment")
    line, block = pieces
    marker, rest = literal_prefix(line)
    opener, body = literal_prefix(block)
    closer, end = literal_prefix(body[len(r"[\s\S]*?"):])
    if not marker or rest != r"[^\n]*" or not opener or not body.startswith(r"[\s\S]*?") \
            or not closer or end:
        raise GrammarChanged(f"the Comment rule {pattern!r} is no longer a line comment "
                             "and a block comment")
    return marker, (opener, closer)


def _literals(pattern):
    """(integer pattern, boolean words, {quote: string pattern}) of the Literal rule."""
    integer, booleans, strings = None, (), {}
    for alternative in map(non_capturing, alternatives(pattern)):
        if alternative[:1] in "\"'":
            strings[alternative[0]] = alternative
        elif re.fullmatch(alternative, "0"):
            integer = alternative
        else:
            booleans = tuple(w for w in re.findall(r"[A-Za-z_]\w*", alternative)
                             if re.fullmatch(alternative, w))
    if integer is None or not booleans or not strings:
        raise GrammarChanged(f"the Literal rule {pattern!r} is no longer integers, "
                             "booleans and quoted strings")
    return integer, booleans, strings


def _names(pattern):
    """(reserved words, the pattern of a word) of the Name rule, `(?!(w|...)\\b)WORD`."""
    found = re.fullmatch(r"\(\?!\((?P<words>\w+(?:\|\w+)*)\)\\b\)(?P<word>.+)", pattern)
    if found is None:
        raise GrammarChanged(f"the Name rule {pattern!r} is no longer reserved words "
                             "then a word")
    return tuple(found["words"].split("|")), found["word"]


_RULES = _lexical_rules()
COMMENT = non_capturing(_RULES["Comment"])
LINE_COMMENT, BLOCK_COMMENT = _comments(_RULES["Comment"])
INTEGER, BOOLEANS, STRINGS = _literals(_RULES["Literal"])


def _bounded(quote, pattern):
    """The grammar's string literal, `"(?:\\.|[^"\\\n])*"`, in the equivalent form the
    regex engine matches in bounded memory (literal_pattern.py: the grammar's
    spelling kept a backtracking entry per character, 153 MB for a 1 MiB literal);
    another shape is kept as the grammar has it."""
    q = re.escape(quote) if quote != "'" else quote
    if pattern == f"{q}(?:\\\\.|[^{q}\\\\\\n])*{q}":
        return string_pattern(quote)
    return pattern


STRINGS = {quote: _bounded(quote, pattern) for quote, pattern in STRINGS.items()}
RESERVED, WORD = _names(_RULES["Name"])
QUOTES = tuple(STRINGS)

# What an editor meets in a half-typed text: a block comment that runs to the end of
# the text, a string that runs to the end of its line (a backslash there included).
OPEN_COMMENT = re.escape(BLOCK_COMMENT[0]) + r"[\s\S]*"
OPEN_STRING = "|".join(pattern[:-1] + r"\\?" for pattern in STRINGS.values())
BLANK = "[" + "".join(map(re.escape, WHITESPACE)) + "]"      # one whitespace character
SPACE = BLANK + "+"
SYMBOL = "|".join(map(re.escape, SYMBOLS))

# Every character a token or whitespace can start with; any other character between
# tokens is unexpected (characters.py). All of them are ASCII.
FIRST_CHARACTERS = frozenset(
    {*WHITESPACE, *QUOTES, LINE_COMMENT[0], BLOCK_COMMENT[0][0], *(s[0] for s in SYMBOLS)}
    | {ch for ch in map(chr, range(128)) if re.match(WORD, ch) or re.match(INTEGER, ch)})

# Every token kind, tried in this order at each position: a closed comment before
# an open one, a block comment's opener before the '/' operator, and the one
# character no token starts with last.
KINDS = (("space", SPACE), ("comment", COMMENT), ("string", "|".join(STRINGS.values())),
         ("number", INTEGER), ("word", WORD), ("open_comment", OPEN_COMMENT),
         ("open_string", OPEN_STRING), ("symbol", SYMBOL), ("other", r"[\s\S]"))
SCANNER = re.compile("|".join(f"(?P<{kind}>{pattern})" for kind, pattern in KINDS))
NOISE_KINDS = ("comment", "open_comment", "string", "open_string")
_NOISE = "|".join(f"(?P<{kind}>{pattern})" for kind, pattern in KINDS if kind in NOISE_KINDS)
# The characters a comment or a string starts with. A search looks ahead for one (or
# for the code it looks for) before it tries the alternatives at a position: three
# times faster over a long text, where most positions start nothing.
_NOISE_STARTS = "[" + "".join(map(re.escape, sorted({LINE_COMMENT[0], BLOCK_COMMENT[0][0],
                                                     *QUOTES}))) + "]"
_NOISE_PATTERN = re.compile(f"(?={_NOISE_STARTS})(?:{_NOISE})")


@cache
def code_pattern(code: str) -> re.Pattern:
    """A pattern that finds `code` (a regular expression, group `code`) outside
    comments and strings: with `finditer`, a match whose `lastgroup` is 'code' is
    code; the others are comments and strings, closed or not (their kind as the
    group's name), which `finditer` must see to step over them."""
    return re.compile(f"(?={_NOISE_STARTS}|{code})(?:{_NOISE}|(?P<code>{code}))")


_SKIP = re.compile(f"(?:{SPACE}|{COMMENT})*")


def skip_space(text: str, start: int) -> int:
    """The offset of the first character from `start` that is neither whitespace
    nor part of a comment."""
    skipped = _SKIP.match(text, start)
    assert skipped is not None          # (_SKIP also matches nothing)
    return skipped.end()


def _blank(match):
    return re.sub(r"[^\n]", " ", match.group())


def without_noise(text: str) -> str:
    """The text with its comments and strings (closed or not) blanked: same length,
    same lines, so offsets and positions stay where they were."""
    return _NOISE_PATTERN.sub(_blank, text)


def scan(text: str) -> Iterator[tuple[str, str, int]]:
    """Every token of a text as (kind, text, offset), whitespace and comments
    included, so that the pieces put together are the text."""
    # (Pattern.scanner is CPython's own, undocumented, and so not in typeshed)
    for found in iter(SCANNER.scanner(text).match, None):  # type: ignore[attr-defined]
        yield found.lastgroup, found.group(), found.start()
