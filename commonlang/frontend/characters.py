"""Characters a CommonLang text may not hold where they stand.

Between tokens only the whitespace of lexicon.WHITESPACE may stand; any other
character that starts no token (a no-break space, a form feed, a letter with an
accent, a bidirectional control...) is an error at that character, named by its
code point and Unicode name, since most of them look like a space or like nothing.
Both parsers' paths report it before any syntax error (parser.py), so a file gets
the same diagnostic whichever path reads it, instead of a syntax error at some
earlier place the parser gave up on.

Inside comments and strings any character may stand, but a bidirectional control
there is warned about: it can make the text display in another order than colc
reads it (Trojan Source, CVE-2021-42574).
"""

from __future__ import annotations

import re
import unicodedata
from typing import Any

from commonlang.diagnostics import Diagnostic, Severity
from commonlang.frontend import lexicon
from commonlang.frontend.source import SourceFile

# Unicode gives the C0 controls and DEL no name, only aliases (NameAliases.txt)
_CONTROL_NAMES = (
    "NULL", "START OF HEADING", "START OF TEXT", "END OF TEXT", "END OF TRANSMISSION",
    "ENQUIRY", "ACKNOWLEDGE", "ALERT", "BACKSPACE", "CHARACTER TABULATION", "LINE FEED",
    "LINE TABULATION", "FORM FEED", "CARRIAGE RETURN", "SHIFT OUT", "SHIFT IN",
    "DATA LINK ESCAPE", "DEVICE CONTROL ONE", "DEVICE CONTROL TWO", "DEVICE CONTROL THREE",
    "DEVICE CONTROL FOUR", "NEGATIVE ACKNOWLEDGE", "SYNCHRONOUS IDLE",
    "END OF TRANSMISSION BLOCK", "CANCEL", "END OF MEDIUM", "SUBSTITUTE", "ESCAPE",
    "INFORMATION SEPARATOR FOUR", "INFORMATION SEPARATOR THREE",
    "INFORMATION SEPARATOR TWO", "INFORMATION SEPARATOR ONE")
_BIDI = re.compile("[" + "".join(sorted(lexicon.BIDI_CONTROLS)) + "]")
_TROJAN_SOURCE = ("a bidirectional control character can make the text display in "
                  "another order than colc reads it (Trojan Source, CVE-2021-42574)")
_WHITESPACE_NAMES = "space, tab, carriage return and line feed"


def describe(ch: str) -> str:
    """`U+00A0 NO-BREAK SPACE`; a visible character also as itself."""
    code = ord(ch)
    if code < len(_CONTROL_NAMES):
        name = _CONTROL_NAMES[code]
    elif code == 0x7F:
        name = "DELETE"
    else:
        name = unicodedata.name(ch, "<unnamed>")
    described = f"U+{code:04X} {name}"
    if ch.isprintable() and not ch.isspace():
        return f"'{ch}' ({described})"
    return described


def _notes(ch: str) -> tuple:
    """What to do about one unexpected character."""
    if ch in lexicon.BIDI_CONTROLS:
        return (_TROJAN_SOURCE + "; delete it",)
    if ch.isspace():
        return (f"only {_WHITESPACE_NAMES} may stand between tokens: replace it with a space",)
    if unicodedata.category(ch) in ("Cf", "Cc", "Cn", "Co", "Cs"):
        return ("it is invisible in most editors: delete it",)
    if unicodedata.category(ch) in ("Pi", "Pf"):
        return ("a string is written between straight quotes, \" or '",)
    if ch == "&" or ch == "|":
        return (f"'{ch}{ch}' is the logical operator; '{ch}' alone is none",)
    return ()


def unexpected_characters(source: SourceFile) -> list:
    """An error for each run of one character, outside comments and strings, that
    starts no token; [] when there is none."""
    out = []
    run: list[Any] | None = None        # [character, offset, count] of a run
    for kind, text, offset in lexicon.scan(source.text):
        if kind == "other" and run is not None and text == run[0] and offset == run[1] + run[2]:
            run[2] += 1
            continue
        if run is not None:
            out.append(_unexpected(source, *run))
            run = None
        if kind == "other":
            run = [text, offset, 1]
    if run is not None:
        out.append(_unexpected(source, *run))
    return out


def _unexpected(source, ch, offset, count):
    line, col = source.position(offset)
    return Diagnostic(Severity.ERROR, f"unexpected character {describe(ch)}", source.path,
                      line, col, count, _notes(ch), code="E0115")


_BIDI_WARNING = "holds the bidirectional control character"


def is_bidi_warning(diagnostic: Diagnostic) -> bool:
    """Whether a diagnostic is one of bidi_warnings'."""
    return diagnostic.code == "W0102"


def bidi_warnings(source: SourceFile) -> list:
    """A warning for each comment or string that holds a bidirectional control, at
    the first one; [] when there is none (found without scanning, the usual case)."""
    text = source.text
    if text.isascii() or _BIDI.search(text) is None:     # (isascii: 50 times faster)
        return []
    out = []
    for kind, token, offset in lexicon.scan(text):
        if kind not in lexicon.NOISE_KINDS:
            continue
        found = _BIDI.search(token)
        if found is None:
            continue
        where = "comment" if "comment" in kind else "string literal"
        controls = ", ".join(describe(ch) for ch in dict.fromkeys(_BIDI.findall(token)))
        line, col = source.position(offset + found.start())
        notes = [_TROJAN_SOURCE]
        if where == "string literal":
            notes.append(f"if the string needs it, write it as an escape: "
                         f"\\u{ord(found.group()):04x}")
        out.append(Diagnostic(Severity.WARNING, f"{where} {_BIDI_WARNING} {controls}",
                              source.path, line, col, 1, tuple(notes), code="W0102"))
    return out
