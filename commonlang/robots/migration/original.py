"""Reading robot files of the original CommonLang (both generations) into plain data.

The original Java/Xtext compiler (MagnarGya/CommonLanguageForRobots) and its fork
with MQTT and a Raspberry Pi robot (JonasBacker/RobotKommunikasjonCommonlang) kept a
robot as two files in one folder, src/<Kind>/:

- the kind file <Kind>.xml, root <robot> with a <setup> holding <parsertype> (C or
  Python; the earliest files had none, their <extension> said it), <extension>
  (.ino, .py), <globalvariables> (<e type=".." name=".."/>, each
  one line "type name" of the output: `#include <Servo.h>`, `Servo servoLeft;`,
  `import ev3dev.ev3 as ev3`) and <method><setup parameters="" return="void">, then
  <metamethods> with one element per metamethod, named after it, with `parameter`
  ("int time,int pin") and `return` attributes and the native body as text;
- a configuration file <Config>.xml, root <robot> with <methods> (helper methods,
  the same shape as metamethods) and <assignments> (<Word value=".."/>: every Word
  in the bodies was replaced by its value, textually, before generation).

The earliest configuration files were a bare <assignments> root, named
<Config>(standard).xml. Bodies were split
into lines; the C generator ended each line with `;`, the Python one indented each
line of a block by four spaces. Nothing here interprets a body: that is bodies.py.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from commonlang.diagnostics import Reporter

if TYPE_CHECKING:
    from lxml.etree import _Element

PARSERTYPES = ("C", "Python")
_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*$")
_STANDARD = re.compile(r"\(standard\)$")


@dataclass
class OldMethod:
    """A <setup>, metamethod or helper method of an original file."""

    name: str
    params: list[tuple[str, str]]   # (type, name) as written; a Python one's type too
    returns: str
    body: str               # the element's text, as written
    line: int               # of the start tag (where the body's first line is, too)


@dataclass
class OldGlobal:
    type: str
    name: str
    line: int


@dataclass
class OldAssignment:
    word: str
    value: str
    line: int


@dataclass
class OldKind:
    path: Path
    name: str
    parsertype: str
    extension: str
    line: int
    globals: list[OldGlobal] = field(default_factory=list)
    setup: OldMethod | None = None
    metamethods: list[OldMethod] = field(default_factory=list)
    methods: list[OldMethod] = field(default_factory=list)     # helpers kept in the kind file


@dataclass
class OldConfig:
    path: Path
    name: str
    line: int
    methods: list[OldMethod] = field(default_factory=list)
    assignments: list[OldAssignment] = field(default_factory=list)


class SourceLines:
    """The lines of an input file, to point a message at a column."""

    def __init__(self, text: str) -> None:
        self.lines = text.split("\n")

    def column(self, line: int, needle: str) -> int:
        """1-based column of `needle` on `line`, else of its first non-blank."""
        if not 0 < line <= len(self.lines):
            return 0
        text = self.lines[line - 1].expandtabs(1)
        at = text.find(needle) if needle else -1
        if at >= 0:
            return at + 1
        return len(text) - len(text.lstrip()) + 1


def looks_original(root: _Element) -> bool:
    """Whether a parsed root element is an original CommonLang robot file."""
    return isinstance(root.tag, str) and root.tag in ("robot", "assignments")


def read(path: Path, data: bytes, reporter: Reporter) -> OldKind | OldConfig | None:
    """An OldKind or OldConfig from an input file, or None (errors reported)."""
    from lxml import etree

    text = data.decode("utf-8", errors="replace")
    source = SourceLines(text)
    parser = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False)
    try:
        root = etree.fromstring(data, parser)
    except etree.XMLSyntaxError as exc:
        line, col = exc.position if exc.position else (0, 0)
        reporter.error(f"malformed XML: {exc.msg}", str(path), line, col, code="E0411")
        return None
    where = _Where(path, source, reporter)
    if root.tag in ("robot-kind", "robot-configuration"):
        where.error(f"'{path.name}' is already a colc robot file (<{root.tag}>): there is "
                    "nothing to migrate", root, f"<{root.tag}", code="E1006")
        return None
    if not looks_original(root):
        where.error(f"'{path.name}' is not a robot file of the original CommonLang: its root "
                    f"is <{root.tag}>, not <robot> (or <assignments>)", root, f"<{root.tag}",
                    code="E1006")
        return None
    # EV3_1.xml.orig is EV3_1 too; the earliest configuration files were named
    # "ShieldBot1(standard).xml", for the configuration ShieldBot1
    name = _STANDARD.sub("", path.name.split(".", 1)[0])
    if root.tag == "assignments":
        return OldConfig(path, name, root.sourceline, [], _assignments(root, where))
    setup = root.find("setup")
    if setup is not None:
        return _kind(root, setup, path, name, where)
    if root.find("methods") is None and root.find("assignments") is None:
        where.error(f"'{path.name}' has a <robot> root but neither <setup> (a robot kind "
                    "file) nor <methods>/<assignments> (a robot configuration file)",
                    root, "<robot")
        return None
    for child in _children(root):
        if child.tag not in ("methods", "assignments"):
            where.warning(f"<{child.tag}> is not part of an original robot configuration "
                          "file; it is left out", child, f"<{child.tag}")
    config = OldConfig(path, name, root.sourceline)
    for methods in root.findall("methods"):
        config.methods += _methods(methods, where, "helper method")
    for assignments in root.findall("assignments"):
        config.assignments += _assignments(assignments, where)
    return config


class _Where:
    """Reports problems of one input file at the element's line and column."""

    def __init__(self, path, source, reporter) -> None:
        self.path, self.source, self.reporter = path, source, reporter
        self.failed = False

    # E1007 / W1004: an original robot file that breaks the original format
    def error(self, message, element, needle="", notes=(), code="E1007") -> None:
        self.failed = True
        line = element.sourceline or 0
        self.reporter.error(message, str(self.path), line, self.source.column(line, needle),
                            max(1, len(needle)), notes=notes, code=code)

    def warning(self, message, element, needle="", code="W1004") -> None:
        line = element.sourceline or 0
        self.reporter.warning(message, str(self.path), line,
                              self.source.column(line, needle), max(1, len(needle)),
                              code=code)


def _children(element):
    """Child elements, skipping comments and processing instructions."""
    return [child for child in element if isinstance(child.tag, str)]


# the earliest kind files (May 2017) had no <parsertype>: <extension> alone said
# which generator a kind was for
_BY_EXTENSION = {".ino": "C", ".py": "Python"}


def _kind(root, setup, path, name, where) -> OldKind | None:
    parsertype = setup.find("parsertype")
    if parsertype is None:
        extension_element = setup.find("extension")
        extension = (extension_element.text or "").strip() \
            if extension_element is not None else ""
        if extension not in _BY_EXTENSION:
            where.error(f"robot kind file '{path.name}' has no <parsertype> in its <setup> (C "
                        "or Python), nor an <extension> of .ino or .py: cannot tell which "
                        "target it is for", setup, "<setup")
            return None
        kind_type = _BY_EXTENSION[extension]
    else:
        kind_type = (parsertype.text or "").strip()
    if kind_type not in PARSERTYPES and parsertype is not None:
        where.error(f"unknown <parsertype> '{kind_type}': the original compiler had C and "
                    "Python", parsertype, kind_type or "<parsertype")
        return None
    extension_element = setup.find("extension")
    extension = (extension_element.text or "").strip() if extension_element is not None else ""
    expected = {"C": ".ino", "Python": ".py"}[kind_type]
    if extension and extension != expected:
        where.error(f"<extension> '{extension}' does not go with parsertype {kind_type} "
                    f"(expected {expected})", extension_element, extension)
    kind = OldKind(path, name, kind_type, extension or expected, root.sourceline)
    for block in setup.findall("globalvariables"):
        for entry in _children(block):
            if entry.get("type") is None or entry.get("name") is None:
                where.error(f"<{entry.tag}> in <globalvariables> needs both a type and a "
                            "name attribute", entry, f"<{entry.tag}")
                continue
            kind.globals.append(OldGlobal(entry.get("type").strip(), entry.get("name").strip(),
                                          entry.sourceline))
    method = setup.find("method")
    found = method.find("setup") if method is not None else None
    if found is not None:
        kind.setup = OldMethod("setup", [], "void", "".join(found.itertext()), found.sourceline)
    for block in root.findall("assignments"):
        # the original read assignments only from configuration files: these did
        # nothing, and a pin that silently went missing is worse than a stop
        where.error(f"robot kind file '{path.name}' has <assignments>, which the original "
                    "compiler read only from configuration files", block, "<assignments",
                    notes=["move them into the configuration file, or delete them"])
    for child in _children(root):
        if child.tag not in ("setup", "metamethods", "methods", "assignments"):
            where.warning(f"<{child.tag}> is not part of an original robot kind file; it is "
                          "left out", child, f"<{child.tag}")
    for metamethods in root.findall("metamethods"):
        kind.metamethods += _methods(metamethods, where, "metamethod")
    for methods in root.findall("methods"):
        kind.methods += _methods(methods, where, "helper method")
    return None if where.failed else kind


def _methods(block, where, what) -> list:
    methods: list[OldMethod] = []
    seen: dict[str, int] = {}       # name -> the line it is first defined on
    for element in _children(block):
        name = element.tag
        if name in seen:
            where.error(f"{what} '{name}' is defined twice (first on line {seen[name]})",
                        element, f"<{name}")
            continue
        seen[name] = element.sourceline
        # the original read `parameter`; its <setup> wrote `parameters`
        text = element.get("parameter", element.get("parameters", ""))
        params = []
        for piece in text.split(","):
            piece = piece.strip()
            if not piece:
                continue
            match = re.match(r"(.*?)\s*\b([A-Za-z_][A-Za-z0-9_]*)$", piece)
            if match is None or not match.group(1).strip():
                where.error(f"parameter '{piece}' of {what} '{name}' is not 'type name'",
                            element, piece)
                continue
            params.append((match.group(1).strip(), match.group(2)))
        returns = (element.get("return") or "void").strip()
        methods.append(OldMethod(name, params, returns, "".join(element.itertext()),
                                 element.sourceline))
    return methods


def _assignments(block, where) -> list:
    out: list[OldAssignment] = []
    seen: dict[str, int] = {}       # name -> the line it is first defined on
    for element in _children(block):
        word = element.tag
        if element.get("value") is None:
            where.error(f"assignment <{word}> has no value attribute", element, f"<{word}")
            continue
        if not _IDENTIFIER.match(word):
            where.error(f"assignment <{word}>: '{word}' is not a name native code can use "
                        "(letters, digits, _)", element, f"<{word}")
            continue
        if word in seen:
            where.error(f"'{word}' is assigned twice (first on line {seen[word]})", element,
                        f"<{word}")
            continue
        seen[word] = element.sourceline
        out.append(OldAssignment(word, element.get("value"), element.sourceline))
    return out


def migrate_command(path: Path, script_dir: Path | None = None) -> str:
    """The `colc migrate` command that converts an original file found during lookup,
    with the other original robot files of its folder (its kind or configurations)."""
    import os

    folder = path.parent
    group = [path]
    for other in sorted(folder.glob("*.xml")):
        if other != path and _is_original(other):
            group.append(other)

    def shown(p):
        try:
            relative = os.path.relpath(p)
        except ValueError:
            return str(p)
        return relative if not relative.startswith("../../") else str(p)

    inputs = " ".join(_quoted(shown(p)) for p in sorted(group))
    return f"colc migrate {inputs} -o {_quoted(shown(folder))}"


def _quoted(text):
    import shlex

    return shlex.quote(text)


def _is_original(path: Path) -> bool:
    from lxml import etree

    try:
        root = etree.parse(str(path), etree.XMLParser(resolve_entities=False, no_network=True,
                                                      load_dtd=False)).getroot()
    except (OSError, etree.XMLSyntaxError):
        return False
    return looks_original(root)
