"""Mutated inputs for the fuzz suite: scripts and robot files from the repository's own
examples and test corpora, changed a few times each.

Every mutator takes a `pick`, an object whose `below(n)` returns an int in [0, n):
hypothesis drives it in CI (tests/fuzz/test_fuzz.py), atheris or hypothesis in long
runs (bench/fuzz.py), so one input is one sequence of choices and can be replayed.

Scripts are changed like text (spans deleted, repeated or moved, tokens inserted or
replaced, lines spliced from other files) with tokens that have broken compilers
before: reserved words of every target, library names, huge and edge integers,
escapes, brackets, comment markers. Robot files are changed like XML: a name
attribute, a constant's value, an element removed or doubled, or the text itself.
Native code (metamethod bodies, helpers, native constants) is never changed: what
the robot author writes there is C++ or Python colc passes through.
"""

from __future__ import annotations

import random
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PLATFORMS = ROOT / "commonlang" / "platforms"
SCRIPTS = sorted([*ROOT.glob("examples/*.commonlang"), *ROOT.glob("tests/errors/*.commonlang"),
                  *ROOT.glob("tests/fixtures/lowering/*.commonlang"),
                  *ROOT.glob("tests/fixtures/semantics/*.commonlang")])
# where the corpus scripts find their robots (after their own folder)
ROBOT_FOLDERS = (ROOT / "tests" / "errors" / "robots", ROOT / "tests" / "fixtures" / "semantics",
                 ROOT / "tests" / "fixtures" / "lowering")
# the robot files mutated, and the script that uses them all
ROBOTS = ("ArduinoShieldBot", "ShieldBot1", "LegoMindstormsEV3", "EV3_1")
ROBOT_SCRIPTS = sorted(ROOT.glob("examples/*.commonlang"))

WORDS = [
    # the language
    "script", "targets", "meta", "metamethodscollection", "int", "boolean", "string", "void",
    "if", "else", "while", "for", "return", "true", "false", "setup", "loop",
    # C++ and Python keywords, builtins, libraries, colc's runtime
    "class", "None", "True", "lambda", "def", "import", "yield", "not", "and", "main",
    "delete", "new", "template", "operator", "auto", "register", "this", "typename",
    "print", "str", "len", "sys", "os", "time", "sleep", "_wrap", "_fault", "_c_div", "_t1",
    "delay", "millis", "Serial", "String", "HIGH", "PI", "F", "A0", "min", "max", "abs",
    "scanf", "printf", "putchar", "isdigit", "cli", "sei", "timer0_millis", "memcpy_P",
    "colcDiv", "colcFault", "int32_t", "uint8_t", "NULL", "EOF", "errno", "std",
    "MoveForward", "Log", "Delay", "ReadSensors", "Touching", "LightOn",
    # literals
    "0", "1", "-1", "2147483647", "2147483648", "-2147483648", "4294967296", "46341",
    "0000000000000", "9" * 30, '""', '"a"', '"\\n"', '"\\q"', '"\\"', '"*/"', '"??/"',
    '"%d %s"', '"\\\\"', '"\u00e9\u4e2d"', '"\\t\\"\\\\"', "'a'", "0x10", "1e3", "1.5",
    # punctuation
    "(", ")", "{", "}", "[", "]", ";", ",", ".", "=", "==", "!=", "+=", "-=", "*=", "/=",
    "++", "--", "+", "-", "*", "/", "%", "<", ">", "<=", ">=", "&&", "||", "!", "!&&",
    "!||", "//", "/*", "*/", "#", "\\", "\n", "\t", "\x00", "\u00a0", "\r", "\ufeff",
]
NAMES = [w for w in WORDS if re.fullmatch(r"[A-Za-z_]\w*", w)]
_IDENTIFIER = re.compile(r"[A-Za-z_]\w*")
_TOKEN = re.compile(r"[A-Za-z_]\w*|\d+|\"(?:\\.|[^\"\\\n])*\"|\S")


class Seeded:
    """A `pick` from a seed (for replaying an input by its number)."""

    def __init__(self, seed):
        self.random = random.Random(seed)

    def below(self, n: int) -> int:
        return self.random.randrange(n) if n > 0 else 0


def _span(pick, text, longest=40):
    start = pick.below(len(text) + 1)
    return start, min(len(text), start + 1 + pick.below(longest))


def _delete(pick, text):
    start, end = _span(pick, text)
    return text[:start] + text[end:]


def _repeat(pick, text):
    # a few times, or thousands (nesting and length limits)
    start, end = _span(pick, text, 12)
    times = (2, 3, 10, 70, 300, 2000)[pick.below(6)]
    return text[:start] + text[start:end] * times + text[end:]


def _insert(pick, text):
    at = pick.below(len(text) + 1)
    word = WORDS[pick.below(len(WORDS))]
    return f"{text[:at]} {word} {text[at:]}"


def _replace_token(pick, text):
    tokens = list(_TOKEN.finditer(text))
    if not tokens:
        return _insert(pick, text)
    token = tokens[pick.below(len(tokens))]
    word = WORDS[pick.below(len(WORDS))]
    return text[:token.start()] + word + text[token.end():]


def _rename(pick, text):
    """One identifier renamed everywhere: the program stays valid, with a name that
    may be reserved by some target."""
    names = sorted(set(_IDENTIFIER.findall(text)))
    if not names:
        return text
    old = names[pick.below(len(names))]
    new = NAMES[pick.below(len(NAMES))]
    if pick.below(2):
        new = new[0].lower() + new[1:] if old[0].islower() else new[0].upper() + new[1:]
    return re.sub(rf"\b{re.escape(old)}\b", new, text)


def _splice(pick, text):
    other = SCRIPTS[pick.below(len(SCRIPTS))].read_text(encoding="utf-8").splitlines()
    lines = text.splitlines()
    piece = other[pick.below(len(other))] if other else ""
    at = pick.below(len(lines) + 1)
    return "\n".join(lines[:at] + [piece] + lines[at:]) + "\n"


def _swap_lines(pick, text):
    lines = text.splitlines()
    if len(lines) < 2:
        return text
    a, b = pick.below(len(lines)), pick.below(len(lines))
    lines[a], lines[b] = lines[b], lines[a]
    return "\n".join(lines) + "\n"


# renaming keeps programs valid (most other changes make them errors): it counts twice
TEXT_MUTATORS = (_delete, _repeat, _insert, _replace_token, _rename, _rename, _splice,
                 _swap_lines)


def mutate_text(pick, text: str, rounds: int | None = None) -> str:
    """`text` changed 1-3 times (or `rounds` times)."""
    for _ in range(rounds or 1 + pick.below(3)):
        text = TEXT_MUTATORS[pick.below(len(TEXT_MUTATORS))](pick, text)
    return text


def script_input(pick) -> tuple:
    """(corpus file, mutated text) of one mutated script."""
    source = SCRIPTS[pick.below(len(SCRIPTS))]
    return source, mutate_text(pick, source.read_text(encoding="utf-8"))


# ----- robot files -------------------------------------------------------------------

# the names colc itself writes into programs (a simulator input's name, say, is the
# name of a native variable, which colc does not check)
_DECLARATION = re.compile(r'(?:<(?:assign|helper|metamethod|param|parameter)\s+name'
                          r'|<import\b[^>]*\bas)="([^"]*)"')
_NAME_ATTRIBUTE = re.compile(r'\b(name|as|kind|target|board|role|max-length)="([^"]*)"')
_CONSTANT = re.compile(r'(<assign name="[^"]*"(?: type="(?:int|boolean|string)")?>)([^<]*)(</assign>)')
_ELEMENT = re.compile(r"[ \t]*<(assign|param|parameter|import|metamethod|helper)\b[\s\S]*?"
                      r"(?:/>|</\1>)\n?")
STRING_VALUES = ["", " ", "a\"b", "a\\b", "*/ int x; /*", "\"); system(\"rm -rf /\"); (\"",
                 "\\n", "line\nbreak", "%s%n", "&amp;", "&lt;", "\u00e9", "\u202e", "${x}",
                 "{{ x }}", "??/", "'''", '"""', "\\", "\\\"", "\x01", "\t"]
BAD_VALUES = ["2147483648", "-2147483649", "9" * 5000, "maybe", "", " ", "1x", "0x10", "1.5",
              "\u0661", "1_000", "+", "truee"]


def _rename_declared(pick, files):
    """A name a robot file declares (a constant, metamethod, parameter, helper...)
    renamed in every robot file and the script, so the native code that uses it
    follows: the program stays valid unless the new name is one a target reserves."""
    declared = sorted({m.group(1) for text in files.values() for m in _DECLARATION.finditer(text)
                       if _IDENTIFIER.fullmatch(m.group(1))})
    if not declared:
        return files
    old = declared[pick.below(len(declared))]
    new = NAMES[pick.below(len(NAMES))]
    if any(re.search(rf"\b{re.escape(new)}\b", text) for text in files.values()):
        # not a rename but a merge of two names (a parameter `Serial` in a body that
        # calls Serial.println): the native code's meaning would change, not colc's
        return files
    return {name: re.sub(rf"\b{re.escape(old)}\b", new, text) for name, text in files.items()}


_ATTRIBUTE_VALUES = {
    # a kind's native code is written for its target: only targets colc lacks
    "target": ["cobol", "Arduino", "python-ev3", "", "arduino "],
    "board": ["zx81", "", "uno", "nano", "mega2560", "esp8266", "Uno"],
    "kind": ["ArduinoShieldBot", "LegoMindstormsEV3", "NoSuchKind", "", "x" * 300],
    "role": ["mqtt-topic", "mqtt-filter", "topic", ""],
    "max-length": ["0", "1", "31", "99999999999", "MQTT_TOPIC_LIMIT", "NoSuch", "-1", ""],
}


def _attribute(pick, text):
    """One attribute that only colc reads (the target, the board, a configuration's
    kind, a parameter's role) replaced where it stands; names and types are left to
    _rename_declared, as the native code depends on them."""
    found = [m for m in _NAME_ATTRIBUTE.finditer(text) if m.group(1) in _ATTRIBUTE_VALUES]
    if not found:
        return text
    match = found[pick.below(len(found))]
    pool = _ATTRIBUTE_VALUES[match.group(1)]
    value = pool[pick.below(len(pool))]
    return text[:match.start(2)] + value + text[match.end(2):]


def _constant_value(pick, text):
    """A constant's value replaced: a string constant by text that must come out
    escaped, any other by a value colc must refuse (a valid but unsuitable number,
    a negative queue size say, is the robot file's own business)."""
    found = list(_CONSTANT.finditer(text))
    if not found:
        return text
    match = found[pick.below(len(found))]
    pool = STRING_VALUES if 'type="string"' in match.group(1) else BAD_VALUES
    value = pool[pick.below(len(pool))]
    value = value.replace("&", "&amp;").replace("<", "&lt;") if pick.below(2) else value
    return text[:match.start(2)] + value + text[match.end(2):]


def _element(pick, text):
    """An element doubled, or a metamethod removed (removing what native code uses,
    a constant or a parameter, would break the native code, not colc)."""
    found = list(_ELEMENT.finditer(text))
    if not found:
        return text
    match = found[pick.below(len(found))]
    if match.group(1) == "metamethod" and pick.below(2):
        return text[:match.start()] + text[match.end():]
    return text[:match.end()] + match.group() + text[match.end():]


_NATIVE = re.compile(r"<(body|helper|globals|setup|main|fault)\b[^>]*>[\s\S]*?</\1>"
                     r'|<assign [^>]*type="native"[^>]*>[^<]*</assign>')


def _xml_text(pick, text):
    """A text mutation that breaks the XML, or leaves the native code and every
    declared name and type as they were (renaming a constant in one file breaks the
    native code of another, which is not colc's to repair)."""
    changed = mutate_text(pick, text, rounds=1)
    try:
        from lxml import etree

        etree.fromstring(changed.encode("utf-8", "surrogatepass"),
                         etree.XMLParser(resolve_entities=False, no_network=True))
    except Exception:              # noqa: BLE001 -- broken XML: what this is for
        return changed
    return changed if _contract(changed) == _contract(text) else text


def _contract(text):
    """What native code relies on: its own text, and the declared names and types."""
    return ([m.group(0) for m in _NATIVE.finditer(text)],
            _DECLARED.findall(text))


_DECLARED = re.compile(r'\b(?:name|as|type|returns)="[^"]*"')


XML_MUTATORS = (_attribute, _constant_value, _element, _xml_text)


def robot_input(pick) -> tuple:
    """({robot name: XML}, script text): the shipped Shield-Bot and EV3 robot files
    and an example script using them, with robot-file mutations."""
    files = {name: next(PLATFORMS.glob(f"*/robots/{name}.xml")).read_text(encoding="utf-8")
             for name in ROBOTS}
    files["script"] = ROBOT_SCRIPTS[pick.below(len(ROBOT_SCRIPTS))].read_text(encoding="utf-8")
    for _ in range(1 + pick.below(3)):
        if pick.below(3) == 0:
            files = _rename_declared(pick, files)
        else:
            name = ROBOTS[pick.below(len(ROBOTS))]
            files[name] = XML_MUTATORS[pick.below(len(XML_MUTATORS))](pick, files[name])
    script = files.pop("script")
    return files, script
