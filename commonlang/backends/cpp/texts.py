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
configuration's limit).
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterable
from dataclasses import fields, is_dataclass
from typing import TYPE_CHECKING

from commonlang.middle import ir

if TYPE_CHECKING:
    from commonlang.robots.model import MetamethodImpl

_ASKED = re.compile(r"\bCOLC_(TEXTS|LONGEST|LIST)_(\w+)")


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


def asked_sizes(program: ir.Program, spell: Callable[[str], str]) -> list[tuple[str, int | str]]:
    """[(macro, value)]: what the program's helpers ask about the script (above),
    sorted by name so that the sketch is the same on every run; `spell` writes a
    string literal."""
    asked = set()
    for helper in program.helpers:
        # (preprocessor lines count: `#ifdef COLC_LIST_Subscribe_topic` is how a helper asks)
        asked |= {m.group(0) for m in _ASKED.finditer(helper.code.text or "")}
    if not asked:
        return []
    calls = program_calls(program)
    defined: list[tuple[str, int | str]] = []     # (macro, its value)
    for impl in program.metamethods:
        for index, (kind, name) in enumerate(impl.params):
            macros = {f"COLC_{what}_{impl.name}_{name}" for what in ("TEXTS", "LONGEST", "LIST")}
            if kind != "string" or not macros & asked:
                continue
            args = [_literal(c.args[index]) for c in calls if c.meta and c.name == impl.name]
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
