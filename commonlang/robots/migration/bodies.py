"""Native bodies of original robot files as today's robot files want them.

The original compiler split a body into lines and ended each line with `;` (C) or
indented it by four spaces inside its block (Python); on the way it changed the
Python lines too: `&&` to ` and `, `||` to `or`, `!` to ` not `, `true`/`false` to
`True`/`False`, and a leading `int `, `boolean ` or `string ` was dropped (a
declaration). Today a body is written as the target compiles it, so migration does
those same changes once, here, and says where (`Change`). The changes are made on
tokens outside string literals and comments (the original made them everywhere,
turning `!=` into ` not =`; that is not kept).
"""

from __future__ import annotations

import ast
import re
from collections.abc import Collection, Iterable, Sequence
from dataclasses import dataclass

INDENT = "    "


@dataclass(frozen=True)
class Line:
    """One line of a body: where it was in the input file, its text (relative
    indentation kept, tabs as four spaces)."""

    number: int
    text: str


@dataclass(frozen=True)
class Change:
    """Something migration changed in a body, for the report."""

    line: int
    what: str


def body_lines(text: str, first_line: int) -> list:
    """The non-blank lines of a body with the indentation they share removed.

    The first line of a body usually sits right after the start tag, unindented;
    the following ones are indented by the XML's own layout, often tabs and spaces
    mixed. That layout is what they share, so it goes (measured in columns, a tab
    to the next multiple of four); what is left is the body's own indentation.
    """
    raw = text.replace("\r\n", "\n").replace("\r", "\n").split("\n")
    numbered = [(first_line + index, line.rstrip()) for index, line in enumerate(raw)]
    widths = [_width(line) for _, line in numbered[1:] if line.strip()]
    shared = min(widths) if widths else 0
    lines = []
    for index, (number, line) in enumerate(numbered):
        if not line.strip():
            continue
        width = 0 if index == 0 else _width(line) - shared
        lines.append(Line(number, " " * width + line.lstrip()))
    return lines


def _width(line):
    """The columns of a line's indentation, tabs to the next multiple of four."""
    lead = line[:len(line) - len(line.lstrip())]
    return len(lead.expandtabs(len(INDENT)))


# ----- C ---------------------------------------------------------------------------

def c_statements(lines: Iterable[Line]) -> tuple[list[Line], list[Change]]:
    """C lines with the `;` the original compiler added to each (not after a brace,
    a `;`, a label or a preprocessor line, where it would be wrong or do nothing)."""
    out, changes = [], []
    for line in lines:
        code = _strip_c_comment(line.text).rstrip()
        stripped = code.strip()
        if stripped and not stripped.startswith("#") and stripped[-1] not in ";{}:\\" \
                and stripped not in ("else", "do"):
            at = len(code)
            out.append(Line(line.number, line.text[:at] + ";" + line.text[at:]))
            changes.append(line.number)
        else:
            out.append(line)
    return out, [Change(number, "ended with ';'") for number in changes]


def _strip_c_comment(text):
    """The line without a trailing // comment (outside strings)."""
    quote = None
    index = 0
    while index < len(text):
        ch = text[index]
        if quote:
            if ch == "\\":
                index += 1
            elif ch == quote:
                quote = None
        elif ch in "\"'":
            quote = ch
        elif text.startswith("//", index):
            return text[:index]
        index += 1
    return text


_C_TYPES = {"int": "int", "bool": "bool", "boolean": "bool", "void": "void",
            "string": "String", "String": "String"}


def c_type(original: str) -> str:
    """A type of an original C method as C++ (the original wrote `boolean` for bool)."""
    return _C_TYPES.get(original, original)


def c_function(name: str, returns: str, params: Iterable[tuple[str, str]],
               lines: Iterable[Line]) -> str:
    """A whole C++ function from an original helper method."""
    signature = ", ".join(f"{c_type(t)} {n}" for t, n in params)
    body = "\n".join(INDENT + line.text for line in lines)
    return f"{c_type(returns)} {name}({signature}) {{\n{body}\n}}"


def c_prototype(name: str, returns: str, params: Iterable[tuple[str, str]]) -> str:
    signature = ", ".join(f"{c_type(t)} {n}" for t, n in params)
    return f"{c_type(returns)} {name}({signature});"


# ----- Python ----------------------------------------------------------------------

_DECLARATION = re.compile(r"(int|boolean|string) (?=[A-Za-z_])")
_TOKEN = re.compile(r"&&|\|\||!=|!|\btrue\b|\bfalse\b")
_PYTHON_SPELLING = {"&&": "and", "||": "or", "true": "True", "false": "False"}


def python_statements(lines: Iterable[Line]) -> tuple[list[Line], list[Change]]:
    """Python lines as the original compiler turned them out (see the module doc)."""
    out, changes = [], []
    for line in lines:
        lead = line.text[:len(line.text) - len(line.text.lstrip())]
        code = line.text.lstrip()
        done = []
        declaration = _DECLARATION.match(code)
        if declaration:
            code = code[declaration.end():]
            done.append(f"dropped the type '{declaration.group(1)}' of a declaration")
        code, replaced = _python_operators(code)
        done += replaced
        if done:
            changes.append(Change(line.number, "; ".join(done)))
        out.append(Line(line.number, lead + code))
    return out, changes


def _python_operators(code):
    """`&&`, `||`, `!`, `true`, `false` outside strings and comments, as Python."""
    pieces, done, index, quote = [], [], 0, None
    start = 0
    while index < len(code):
        ch = code[index]
        if quote:
            if ch == "\\":
                index += 1
            elif ch == quote:
                quote = None
            index += 1
            continue
        if ch in "\"'":
            quote = ch
            index += 1
            continue
        if ch == "#":
            break
        match = _TOKEN.match(code, index)
        if match and match.group() != "!=":
            token = match.group()
            pieces.append(code[start:index])
            if token == "!":
                spelled = "not "
                done.append("'!' as 'not'")
            else:
                spelled = _PYTHON_SPELLING[token]
                if token in ("&&", "||"):
                    before = pieces[-1]
                    spelled = ("" if before.endswith(" ") or not before else " ") + spelled
                    if not code[match.end():].startswith(" "):
                        spelled += " "
                done.append(f"'{token}' as '{_PYTHON_SPELLING[token]}'")
            pieces.append(spelled)
            index = start = match.end()
            continue
        index += 1 if not match else match.end() - index
    pieces.append(code[start:])
    return "".join(pieces), done


def python_function(name: str, params: Iterable[tuple[str, str]], lines: Iterable[Line]
                    ) -> str:
    """A whole Python function from an original helper method."""
    body = "\n".join(INDENT + line.text for line in lines) or INDENT + "pass"
    return f"def {name}({', '.join(n for _, n in params)}):\n{body}"


def python_problem(lines: Sequence[Line]) -> tuple[int, str] | None:
    """(line number, message) of the first line Python 3 cannot compile, or None."""
    if not lines:
        return None
    text = "def _body():\n" + "\n".join(INDENT + line.text for line in lines) + "\n"
    try:
        ast.parse(text)
    except SyntaxError as exc:
        index = (exc.lineno or 2) - 2
        number = lines[min(max(index, 0), len(lines) - 1)].number
        return number, exc.msg
    return None


def native_text(lines: Iterable[Line]) -> str:
    return "\n".join(line.text for line in lines)


# What gives a body away as C or as Python (outside strings): a typed declaration,
# a brace or a ';' ending a line; a ':' ending a line, Python's own words.
_C_SIGNS = re.compile(r"^\s*(?:int|long|unsigned|bool|boolean|float|double|char|byte|"
                      r"String)\s+[A-Za-z_]\w*\s*[=;(\[]|[{};]\s*$|&&|\|\||\+\+|--",
                      re.MULTILINE)
_PYTHON_SIGNS = re.compile(r":\s*$|\b(?:elif|def|import|None|True|False|global|"
                           r"not|and|or|pass)\b", re.MULTILINE)


def language_of(bodies: Iterable[str]) -> str | None:
    """'cpp' or 'python' when the bodies show only one language's signs, else None
    (no bodies, or signs of both: a configuration of only <assignments> says nothing)."""
    text = _without_strings("\n".join(bodies))
    c, python = bool(_C_SIGNS.search(text)), bool(_PYTHON_SIGNS.search(text))
    if c != python:
        return "cpp" if c else "python"
    return None


def declared_python_global(entry_type: str, name: str) -> str | None:
    """`name = None` for an original Python global declared "TYPE name" (the original
    wrote that line as it was, which Python refuses), or None for anything else."""
    if re.fullmatch(r"[A-Za-z_]\w*", entry_type) and re.fullmatch(r"[A-Za-z_]\w*", name):
        return f"{name} = None"
    return None


def python_global_statements(lines: list[Line], names: Collection[str]
                             ) -> tuple[list[Line], list[str]]:
    """Lines of a Python body with `global NAME` first for each declared global it
    assigns without saying so (in a function, an assignment alone makes a local:
    the earliest original files assigned their robot's motors that way in setup),
    and the names added."""
    text = "\n".join(line.text for line in lines)
    said = set(re.findall(r"^\s*global\s+([\w\s,]+)$", text, re.MULTILINE))
    said = {n.strip() for group in said for n in group.split(",")}
    assigned = [n for n in names if n not in said and
                re.search(rf"^\s*{re.escape(n)}\s*=(?!=)", text, re.MULTILINE)]
    if not assigned or not lines:
        return lines, []
    return [Line(lines[0].number, f"global {', '.join(assigned)}"), *lines], assigned


def _without_strings(code: str) -> str:
    """The text with each string literal's content left out (its quotes stay), read
    as _python_operators reads quotes: a backslash escapes the next character."""
    kept, index, quote = [], 0, None
    while index < len(code):
        ch = code[index]
        if quote:
            if ch == "\\":
                index += 1
            elif ch == quote or ch == "\n":
                quote = None
                kept.append(ch)
            index += 1
            continue
        if ch in "\"'":
            quote = ch
        kept.append(ch)
        index += 1
    return "".join(kept)
