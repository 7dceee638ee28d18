"""String parameters as C text, and what a script passes to them.

A metamethod's string parameter declared `pass="text"` in its robot file is taken
as C text: a template parameter that is either a literal's characters in flash
(`F("go")`, `const __FlashStringHelper *`) or a computed string's characters in
RAM (`s.c_str()`, `const char *`; the String lives until the call returns). The
body reads it with the colcText helpers of sketch.ino.jinja. So a script that
only passes literals builds no Arduino String at all, and keeps its texts out of
the Uno's 2 KB of RAM -- `String` parameters cost the MQTT example 1.8 KB of
flash (malloc, realloc, free and the class) over the same program by hand.

And a helper may ask what the script passes, to size its tables by it: a helper
that mentions `COLC_TEXTS_<Metamethod>_<param>` gets the number of distinct texts
passed to that parameter defined, `COLC_LONGEST_<Metamethod>_<param>` the bytes
of the longest and `COLC_LIST_<Metamethod>_<param>` all of them, each followed by
its '\0', as one string literal -- only when every argument is a literal (a text
computed at run time leaves them undefined: the helper then sizes for the
configuration's limit). `COLC_FORMS_<Metamethod>_<param>` lists the arguments'
*forms* when each is a literal or a concatenation of a literal, an int and a
literal (`"g1handover1#" + round + "ok"`) and one at least is not a literal: each
distinct form as 'L' and its text, or 'N' and the texts before and after its int,
each text ended by '\0' -- so that the Shield-Bot keeps a received message as the
form it has and its int. A form whose int is followed by a digit is none (the
int's end could not be told). The sketch keeps that table in flash once, as the
array `colcForms_<Metamethod>_<param>`, which is where a helper reads it
(form_tables).

`COLC_PIECES_<Metamethod>_<param>` lists the literal pieces of the arguments (each
ended by '\0') when each is made of literals and ints only -- what characters the
texts can hold besides an int's digits and '-'.

`COLC_MOST_<Metamethod>_<param>` is the most bytes an argument's text can take
when each is made of literals and ints only (an int as its longest writing) -- so
that a helper can tell that no line it makes of them is too long for its buffer.

A computed argument made of literals and ints only is made on the caller's stack
(made_pieces): no String either. And a helper that mentions
`COLC_MADE_<Metamethod>_<param>` reads such an argument as its pieces itself: one
made of a literal, an int and a literal (either literal may be "") is passed
as a ColcMade (sketch.ino.jinja) and not made at all -- the bridge writes a team
message's pieces straight into its line (made_parameters), where making the text
first cost Relay's Shield-Bot part about 120 bytes of flash (a buffer, a copy
function for each sequence of piece types, a send for RAM text). The macro is
defined (1) when a call passes one.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterable
from collections.abc import Set as AbstractSet
from dataclasses import fields, is_dataclass
from typing import TYPE_CHECKING

from commonlang.middle import ir

if TYPE_CHECKING:
    from commonlang.robots.model import MetamethodImpl

_ASKED = re.compile(r"\bCOLC_(TEXTS|LONGEST|LIST|FORMS|PIECES|MOST|MADE)_(\w+)")


def text_parameters(metamethods: Iterable[MetamethodImpl]) -> dict[str, frozenset[int]]:
    """{metamethod name: frozenset of the indexes of its C text parameters}."""
    return {impl.name: impl.texts for impl in metamethods if impl.texts}


def _calls(node, found):
    """Every ir.Call below `node` into `found`, in program order."""
    if isinstance(node, ir.Call):
        found.append(node)
    if isinstance(node, list):
        for item in node:
            _calls(item, found)
    elif is_dataclass(node) and not isinstance(node, type):
        for f in fields(node):
            value = getattr(node, f.name)
            if isinstance(value, (list, ir.Call)) or (is_dataclass(value) and
                                                      not isinstance(value, type)):
                _calls(value, found)


def program_calls(program: ir.Program) -> list[ir.Call]:
    """Every call of the program's code (globals, setup, loop, user methods)."""
    found: list[ir.Call] = []
    for part in [program.globals, program.setup, program.loop, *program.functions]:
        _calls(part, found)
    return found


def _literal(arg):
    """The text of a literal argument, or None for one computed at run time."""
    if isinstance(arg, ir.Const) and arg.type == "string":
        return arg.value
    return None


def _pieces(arg: ir.Expression, out: list[str | None]) -> bool:
    """The pieces of a string argument into `out`: its literal texts (a constant int
    among them), and None for each int computed at run time; False when it has a
    piece of another kind (a string variable, a call)."""
    if isinstance(arg, ir.Binary) and arg.op == "+" and arg.type == "string":
        return _pieces(arg.left, out) and _pieces(arg.right, out)
    if isinstance(arg, ir.ToString):
        out.append(str(arg.operand.value) if isinstance(arg.operand, ir.Const) else None)
        return True
    if isinstance(arg, ir.Const) and arg.type == "string":
        out.append(str(arg.value))
        return True
    return False


# the most characters an int's digits take: "-2147483648"
INT_DIGITS = 11
# the longest text made on the caller's stack (ColcText); a longer one is a String
MADE_LIMIT = 255


def made_pieces(arg: ir.Expression) -> list[str | ir.Expression] | None:
    """The pieces of a concatenation of literals and ints that is passed as C text
    made on the caller's stack (ColcText, sketch.ino.jinja): literal texts (a
    constant int's digits among them, neighbours as one) and the int expressions,
    in order; None for any other argument, or one longer than MADE_LIMIT."""
    if not (isinstance(arg, ir.Binary) and arg.op == "+" and arg.type == "string"):
        return None
    raw: list[str | None] = []
    if not _pieces(arg, raw):
        return None
    holes = iter(_holes(arg))
    pieces: list[str | ir.Expression] = []
    for piece in raw:
        if piece is None:
            pieces.append(next(holes))
        elif pieces and isinstance(pieces[-1], str):
            pieces[-1] += piece
        else:
            pieces.append(piece)
    return pieces if made_size(pieces) <= MADE_LIMIT else None


def made_size(pieces: list[str | ir.Expression]) -> int:
    """The most bytes a text of these pieces (made_pieces) takes, without its '\0'."""
    return sum(len(p.encode("utf-8")) if isinstance(p, str) else INT_DIGITS for p in pieces)


def _holes(arg: ir.Expression) -> list[ir.Expression]:
    """The int expressions of a concatenation's run-time ints, in order."""
    if isinstance(arg, ir.Binary) and arg.op == "+" and arg.type == "string":
        return _holes(arg.left) + _holes(arg.right)
    if isinstance(arg, ir.ToString) and not isinstance(arg.operand, ir.Const):
        return [arg.operand]
    return []


def made_texts(program: ir.Program, texts: dict[str, frozenset[int]],
               as_pieces: AbstractSet[tuple[str, int]] = frozenset(),
               as_forms: Iterable[tuple[str, int]] = ()) -> bool:
    """Whether a call passes a C text parameter (`texts`: text_parameters) a text
    made on the caller's stack, so that the sketch needs ColcText; the parameters
    `as_pieces` (made_parameters) take their three-piece texts as ColcMade, those
    `as_forms` (form_parameters) every text as its form."""
    as_forms = set(as_forms)
    return any(made_pieces(arg) is not None and (call.name, index) not in as_forms and
               not ((call.name, index) in as_pieces and made_parts(arg) is not None)
               for call in program_calls(program) if call.meta
               for index, arg in enumerate(call.args) if index in texts.get(call.name, ()))


def made_parts(arg: ir.Expression) -> tuple[str, ir.Expression, str] | None:
    """(literal before, int expression, literal after) of a text made of at most a
    literal, one int and a literal (made_pieces; either literal may be ""), or None."""
    pieces = made_pieces(arg)
    if pieces is None:
        return None
    holes = [i for i, piece in enumerate(pieces) if not isinstance(piece, str)]
    if len(holes) != 1 or holes[0] > 1 or len(pieces) - holes[0] > 2:
        return None
    at = holes[0]
    before, hole = pieces[0] if at else "", pieces[at]
    after = pieces[at + 1] if at + 1 < len(pieces) else ""
    assert isinstance(before, str) and isinstance(after, str) and not isinstance(hole, str)
    return before, hole, after


def made_parameters(program: ir.Program) -> set[tuple[str, int]]:
    """{(metamethod, parameter index)} of the string parameters whose COLC_MADE_ a
    helper asks for: the C++ writer passes each of their arguments that made_parts
    splits as a ColcMade of its pieces."""
    asked = _asked(program)
    return {(impl.name, index)
            for impl in program.metamethods
            for index, (kind, name) in enumerate(impl.params)
            if kind == "string" and f"COLC_MADE_{impl.name}_{name}" in asked}


def _form(arg: ir.Expression) -> tuple[str, ...] | None:
    """("L", text) or ("N", before, after) of an argument (above), or None."""
    pieces: list[str | None] = []
    if not _pieces(arg, pieces):
        return None
    holes = [i for i, piece in enumerate(pieces) if piece is None]
    if not holes:
        return ("L", "".join(p for p in pieces if p is not None))
    if len(holes) > 1:
        return None
    before = "".join(p for p in pieces[:holes[0]] if p is not None)
    after = "".join(p for p in pieces[holes[0] + 1:] if p is not None)
    if after and after[0] in "0123456789":
        return None
    return ("N", before, after)


def _distinct_forms(args: list[ir.Expression]) -> list[tuple[str, ...]] | None:
    """The distinct forms of a parameter's arguments in program order (form k + 1
    is the k-th), or None when they have none (COLC_FORMS_ above)."""
    found = [_form(arg) for arg in args]
    forms = [form for form in found if form is not None]
    if not forms or len(forms) < len(found) or all(form[0] == "L" for form in forms):
        return None                     # (literals only: COLC_LIST says it all)
    return list(dict.fromkeys(forms))


def _forms(args: list[ir.Expression], spell: Callable[[str], str]) -> str | None:
    """The COLC_FORMS_ literal of a parameter's arguments, or None."""
    forms = _distinct_forms(args)
    if forms is None:
        return None
    return " ".join(spell(form[0]) + "".join(" " + spell(text + "\0") for text in form[1:])
                    for form in forms)


def form_of(arg: ir.Expression, forms: list[tuple[str, ...]]
            ) -> tuple[int, ir.Expression | None]:
    """The number of an argument's form among `forms` (form_parameters) and its
    int's expression (None for a literal's form)."""
    form = _form(arg)
    assert form is not None
    holes = _holes(arg)
    return forms.index(form) + 1, holes[0] if holes else None


def _asked(program: ir.Program) -> set[str]:
    """The COLC_ macros the program's helpers mention."""
    asked = set()
    for helper in program.helpers:
        # (preprocessor lines count: `#ifdef COLC_LIST_Subscribe_topic` is how a helper asks)
        asked |= {m.group(0) for m in _ASKED.finditer(helper.code.text or "")}
    return asked


def form_parameters(program: ir.Program) -> dict[tuple[str, int], list[tuple[str, ...]]]:
    """{(metamethod, parameter index): its arguments' distinct forms} for the string
    parameters whose COLC_FORMS_ a helper asks for and has: the C++ writer passes
    such an argument as its form's number and its int (ColcForm), which is what
    the robot keeps of a text anyway -- no text to make and read back."""
    asked = _asked(program)
    if not any(name.startswith("COLC_FORMS_") for name in asked):
        return {}
    calls = program_calls(program)
    found = {}
    for impl in program.metamethods:
        for index, (kind, name) in enumerate(impl.params):
            if kind != "string" or f"COLC_FORMS_{impl.name}_{name}" not in asked:
                continue
            forms = _distinct_forms([c.args[index] for c in calls
                                     if c.meta and c.name == impl.name])
            if forms is not None:
                found[(impl.name, index)] = forms
    return found


def form_tables(program: ir.Program) -> list[tuple[str, str, str]]:
    """[(array name, COLC_FORMS_ macro, the table's characters)] for each forms
    table the program has (form_parameters), sorted by macro: the sketch keeps each
    in flash once as that array (a helper reads it there), and a literal passed
    elsewhere that the table holds, its '\0' included, is named in it (flash_pool.py)
    -- a team's prefixes are in the table it receives and in the texts it sends."""
    params = {impl.name: impl.params for impl in program.metamethods}
    found = []
    for (meta, index), forms in form_parameters(program).items():
        name = params[meta][index][1]
        text = "".join(form[0] + "".join(piece + "\0" for piece in form[1:]) for form in forms)
        found.append((f"colcForms_{meta}_{name}", f"COLC_FORMS_{meta}_{name}", text))
    return sorted(found, key=lambda table: table[1])


def _literal_pieces(args: list[ir.Expression], spell: Callable[[str], str]) -> str | None:
    """The COLC_PIECES_ literal of a parameter's arguments, or None."""
    found: list[str] = []
    for arg in args:
        pieces: list[str | None] = []
        if not _pieces(arg, pieces):
            return None
        found += [p for p in pieces if p is not None]
    if not found:
        return None
    return " ".join(spell(piece + "\0") for piece in dict.fromkeys(found))


def _most_bytes(args: list[ir.Expression]) -> int | None:
    """The COLC_MOST_ value of a parameter's arguments, or None."""
    most = None
    for arg in args:
        pieces: list[str | None] = []
        if not _pieces(arg, pieces):
            return None
        size = sum(INT_DIGITS if p is None else len(p.encode("utf-8")) for p in pieces)
        most = size if most is None else max(most, size)
    return most


def asked_sizes(program: ir.Program, spell: Callable[[str], str]) -> list[tuple[str, int | str]]:
    """[(macro, value)]: what the program's helpers ask about the script (above),
    sorted by name so that the sketch is the same on every run; `spell` writes a
    string literal."""
    asked = _asked(program)
    if not asked:
        return []
    calls = program_calls(program)
    defined: list[tuple[str, int | str]] = []     # (macro, its value)
    for impl in program.metamethods:
        for index, (kind, name) in enumerate(impl.params):
            macros = {f"COLC_{what}_{impl.name}_{name}"
                      for what in ("TEXTS", "LONGEST", "LIST", "FORMS", "PIECES", "MOST",
                                   "MADE")}
            if kind != "string" or not macros & asked:
                continue
            passed = [c.args[index] for c in calls if c.meta and c.name == impl.name]
            forms = f"COLC_FORMS_{impl.name}_{name}"
            if forms in asked and (spelled := _forms(passed, spell)) is not None:
                defined.append((forms, spelled))
            pieces = f"COLC_PIECES_{impl.name}_{name}"
            if pieces in asked and (spelled := _literal_pieces(passed, spell)) is not None:
                defined.append((pieces, spelled))
            made = f"COLC_MADE_{impl.name}_{name}"
            if made in asked and any(made_parts(arg) is not None for arg in passed):
                defined.append((made, 1))
            most = f"COLC_MOST_{impl.name}_{name}"
            if most in asked and (longest := _most_bytes(passed)) is not None:
                defined.append((most, longest))
            args = [_literal(arg) for arg in passed]
            if not args or None in args:
                continue
            texts = list(dict.fromkeys(args))          # distinct, in program order
            values: dict[str, int | str] = {
                "TEXTS": len(texts),
                "LONGEST": max(len(text.encode("utf-8")) for text in texts),
                # each text and its '\0', one after the other
                "LIST": " ".join(spell(text + "\0") for text in texts)}
            defined.extend((f"COLC_{what}_{impl.name}_{name}", value)
                           for what, value in values.items()
                           if f"COLC_{what}_{impl.name}_{name}" in asked)
    return sorted(defined)
