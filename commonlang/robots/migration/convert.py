"""Original robot files (original.py) to today's (document.py): the conversion itself.

What is kept: every native body (metamethods, helper methods, setup code), every
import and global; what changes form: `parsertype`/`extension` become a target,
<assignments> become <assign>s, hard-coded network settings and secrets become
<parameter>s of the kind (secrets.py), helper methods become whole <helper>
functions. Every change is reported (`Report`), so `colc migrate --check` can say
what a migration would do before it writes anything.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

from commonlang.diagnostics import Reporter
from commonlang.robots.migration import bodies as b
from commonlang.robots.migration.document import (
    NewConfiguration,
    NewKind,
    NewMetamethod,
    NewParameter,
)
from commonlang.robots.migration.original import OldConfig, OldKind, OldMethod, SourceLines
from commonlang.robots.migration.secrets import (
    SETTINGS,
    Found,
    is_secret_word,
    setting_for,
    take_settings,
)

_CAPITAL = re.compile(r"[A-Z][A-Za-z0-9_]*$")
_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*$")
_INT = re.compile(r"-?\d+$")
# today's metamethod types from the original's spellings
_TYPES = {"int": "int", "bool": "boolean", "boolean": "boolean", "string": "string",
          "String": "string"}
_RETURNS = dict(_TYPES, void="void")
PI_MODULES = ("RPi", "gpiozero", "pigpio", "smbus", "spidev")
# python-ev3dev 1.x's `ev3dev.ev3` gathered what python-ev3dev2 splits into modules
EV3DEV2_MODULES = {
    "ev3dev2.motor": ("LargeMotor", "MediumMotor", "Motor", "DcMotor", "ServoMotor",
                      "MoveTank", "MoveSteering", "OUTPUT_A", "OUTPUT_B", "OUTPUT_C",
                      "OUTPUT_D"),
    "ev3dev2.sensor.lego": ("TouchSensor", "ColorSensor", "UltrasonicSensor", "GyroSensor",
                            "InfraredSensor", "SoundSensor", "LightSensor"),
    "ev3dev2.sensor": ("Sensor", "INPUT_1", "INPUT_2", "INPUT_3", "INPUT_4"),
    "ev3dev2.button": ("Button",),
    "ev3dev2.sound": ("Sound",),
    "ev3dev2.led": ("Leds",),
    "ev3dev2.power": ("PowerSupply",),
}


@dataclass
class Report:
    """What migrating one input does, line by line, for the console."""

    source: Path
    output: Path | None = None
    title: str = ""
    items: list[str] = field(default_factory=list)
    semicolons: int = 0     # C lines ended with `;`, counted rather than listed

    def add(self, text: str, line: int = 0) -> None:
        self.items.append(f"line {line}: {text}" if line else text)


@dataclass
class _KindWork:
    old: OldKind
    new: NewKind
    language: str           # cpp or python
    found: list[Found] = field(default_factory=list)     # secrets and settings
    report: Report | None = None
    ev3_alias: str = ""     # `import ev3dev.ev3 as ALIAS`


class Converter:
    """Converts one batch of original files; problems go to `reporter`."""

    def __init__(self, olds, sources, reporter: Reporter, kind_name=None, target=None,
                 pairs=None) -> None:
        self.olds = olds                    # [OldKind | OldConfig]
        self.sources = sources              # path -> SourceLines
        self.reporter = reporter
        self.kind_name = kind_name
        self.target = target
        self.pairs = pairs or {}            # configuration -> kind, from scripts (--script)
        self._python_global_names: list[str] = []   # the Python kind's declared globals
        self.kinds: dict[str, _KindWork] = {}       # by kind name
        self.reports: list[Report] = []
        self.secrets: list[tuple[Found, Path]] = []

    # ----- helpers ----------------------------------------------------------------

    # E1005 / W1002: what of an original robot file cannot be carried over as it is
    def error(self, path: Path, line: int, message: str, needle: str = "",
              notes: Sequence[str] = (), code: str = "E1005") -> None:
        source = self.sources.get(path)
        col = source.column(line, needle) if source and line else 0
        self.reporter.error(message, str(path), line, col, max(1, len(needle)), notes=notes,
                            code=code)

    def warning(self, path: Path, line: int, message: str, needle: str = "",
                notes: Sequence[str] = (), code: str = "W1002") -> None:
        source = self.sources.get(path)
        col = source.column(line, needle) if source and line else 0
        self.reporter.warning(message, str(path), line, col, max(1, len(needle)),
                              notes=notes, code=code)

    # ----- kinds ------------------------------------------------------------------

    def run(self):
        for old in self.olds:
            if isinstance(old, OldKind):
                self._kind(old)
        configurations = [self._configuration(old) for old in self.olds
                          if isinstance(old, OldConfig)]
        for work in self.kinds.values():
            if work.ev3_alias:
                self._ev3dev2(work, [c for c in configurations if c and c[0].kind ==
                                     work.new.name])
        return self.kinds, [c for c in configurations if c]

    def _target(self, old: OldKind, modules):
        if old.parsertype == "C":
            return "arduino"
        if self.target:
            return self.target
        roots = {module.split(".")[0] for module in modules}
        if roots & set(PI_MODULES):
            return "python_pi"
        if "ev3dev" in roots or "ev3dev2" in roots:
            return "python_ev3"
        self.error(old.path, old.line, f"cannot tell which robot the Python kind "
                   f"'{old.name}' is for: it imports neither ev3dev (EV3) nor RPi.GPIO/"
                   "gpiozero (Raspberry Pi)", "<robot",
                   notes=["give the target: --target python_ev3 or --target python_pi"])
        return None

    def _kind(self, old: OldKind) -> None:
        report = Report(old.path)
        self.reports.append(report)
        if not _CAPITAL.match(old.name):
            self.error(old.path, old.line, f"robot kind name '{old.name}' (the file name) must "
                       "start with a capital letter and hold only letters, digits and _ "
                       "today", "<robot", notes=["rename the file, and the name in scripts"])
            return
        language = "cpp" if old.parsertype == "C" else "python"
        imports, global_lines = (self._c_globals if language == "cpp" else
                                 self._python_globals)(old, report)
        target = self._target(old, [module for module, _, _ in imports])
        if target is None:
            return
        board = None
        if language == "cpp":
            board = "esp8266" if any(m.upper().startswith("ESP8266") for m, _, _ in imports) \
                else "uno"
        report.title = (f"original robot kind (parsertype {old.parsertype}, extension "
                        f"{old.extension}) -> robot kind {old.name}, target {target}"
                        + (f", board {board}" if board else ""))
        new = NewKind(old.name, target, board,
                      f"Robot kind {old.name}, migrated by colc migrate from the original "
                      f"CommonLang file {old.path.name}\n(parsertype {old.parsertype}). Native "
                      "code is as it was there; see docs/migrate.md.",
                      f"{old.name} (migrated from the original CommonLang)")
        new.imports = imports
        work = _KindWork(old, new, language, report=report)
        self.kinds[old.name] = work
        for module, _names, alias in imports:
            if module == "ev3dev.ev3" and alias and target == "python_ev3":
                work.ev3_alias = alias
        work_lines, found = take_settings(global_lines, language)
        self._found(work, found, old.path)
        new.globals = b.native_text(work_lines)
        declarations = [line for line in global_lines
                        if not line.text.startswith(("from ", "import "))]
        if declarations:
            report.add(f"{len(declarations)} global declaration"
                       f"{'s' if len(declarations) != 1 else ''} -> <globals>")
        if old.setup is not None:
            report.add("setup code kept -> <setup>", old.setup.line)
            lines = self._statements(old.path, old.setup, language, report)
            lines, found = take_settings(lines, language)
            self._found(work, found, old.path)
            new.setup = b.native_text(lines)
        if language == "python":
            # the original ended every program with a call of main(), which the
            # configuration defined: every migrated configuration has one (a helper)
            new.main = 'if __name__ == "__main__":\n    original_main()'
        for method in old.methods:
            text, found = self._helper(old.path, method, language, report)
            if text is not None:
                self._found(work, found, old.path)
                new.helpers.append((method.name, text))
        for method in old.metamethods:
            self._metamethod(work, method)
        if old.metamethods:
            report.add(f"{len(old.metamethods)} metamethods -> <metamethod> with <param>s and "
                       "<body>")
        _semicolons(report)

    def _c_globals(self, old, report):
        imports, lines = [], []
        for entry in old.globals:
            if entry.type == "#include":
                module = entry.name.strip().strip("<>\"").strip()
                imports.append((module, (), ""))
                report.add(f"#include {entry.name} -> <import>{module}</import>", entry.line)
                continue
            text = f"{entry.type} {entry.name}".strip()
            if not text.startswith("#") and not text.endswith(";"):
                text += ";"
            lines.append(b.Line(entry.line, text))
        return imports, lines

    def _python_globals(self, old, report):
        imports, lines = [], []
        self._python_global_names = []
        for entry in old.globals:
            if entry.type == "import":
                for piece in entry.name.split(","):
                    words = piece.split()
                    if len(words) == 3 and words[1] == "as":
                        imports.append((words[0], (), words[2]))
                    elif len(words) == 1:
                        imports.append((words[0], (), ""))
                    else:
                        lines.append(b.Line(entry.line, f"import {piece.strip()}"))
                        continue
                    report.add(f"import {piece.strip()} -> <import>", entry.line)
                continue
            if entry.type == "from":
                module, _, names = entry.name.partition(" import ")
                if names and " as " not in names and "*" not in names:
                    imports.append((module.strip(), tuple(n.strip() for n in names.split(",")),
                                    ""))
                    report.add(f"from {entry.name} -> <import names=...>", entry.line)
                else:
                    # an alias (`sleep as _sleep`) has no <import> form: kept as code
                    lines.append(b.Line(entry.line, f"from {entry.name}"))
                    report.add(f"from {entry.name} -> kept as a line of <globals>", entry.line)
                continue
            declared = b.declared_python_global(entry.type, entry.name)
            if declared:
                self._python_global_names.append(entry.name)
                report.add(f"{entry.type} {entry.name} -> {declared} (Python declares a global "
                           "by assigning it)", entry.line)
                lines.append(b.Line(entry.line, declared))
                continue
            lines.append(b.Line(entry.line, f"{entry.type} {entry.name}".strip()))
        return imports, lines

    def _statements(self, path, method, language, report):
        lines = b.body_lines(method.body, method.line)
        if language == "cpp":
            lines, changes = b.c_statements(lines)
        else:
            lines, changes = b.python_statements(lines)
            lines, declared = b.python_global_statements(lines, self._python_global_names)
            if declared:
                report.add(f"{method.name}: 'global {', '.join(declared)}' added (it assigns "
                           "the declared global; without it the name would be a local)",
                           method.line)
            problem = b.python_problem(lines)
            if problem:
                self.warning(path, problem[0], f"'{method.name}' is not valid Python 3 here "
                             f"({problem[1]}); it is kept as it was, and `colc build` refuses it "
                             "(E0418) until it is edited in the migrated file")
        if language == "cpp":
            report.semicolons += len(changes)
        else:
            for change in changes:
                report.add(f"{method.name}: {change.what}", change.line)
        return lines

    def _helper(self, path, method, language, report):
        """A helper method as a whole native function, or None when it cannot be."""
        if not _IDENTIFIER.match(method.name):
            self.error(path, method.line, f"helper method name '{method.name}' is not a name "
                       "native code can call", f"<{method.name}")
            return None, []
        lines = self._statements(path, method, language, report)
        lines, found = take_settings(lines, language)
        if language == "cpp":
            return b.c_function(method.name, method.returns, method.params, lines), found
        return b.python_function(method.name, method.params, lines), found

    def _metamethod(self, work, method) -> None:
        path = work.old.path
        if not _CAPITAL.match(method.name):
            self.error(path, method.line, f"metamethod '{method.name}' must start with a "
                       "capital letter today (scripts call it by that name)", f"<{method.name}")
            return
        params = []
        for type_, name in method.params:
            if type_ not in _TYPES:
                self.error(path, method.line, f"metamethod '{method.name}': parameter type "
                           f"'{type_}' is none of int, boolean, string", type_)
                return
            params.append((_TYPES[type_], name))
        if method.returns not in _RETURNS:
            self.error(path, method.line, f"metamethod '{method.name}': return type "
                       f"'{method.returns}' is none of void, int, boolean, string",
                       method.returns)
            return
        lines = self._statements(path, method, work.language, work.report)
        lines, found = take_settings(lines, work.language)
        self._found(work, found, path)
        signature = ", ".join(f"{t} {n}" for t, n in params)
        work.new.metamethods.append(NewMetamethod(
            method.name, _RETURNS[method.returns], params, b.native_text(lines) or
            ("pass" if work.language == "python" else ""),
            f"{method.name}({signature}) as the original {path.name} defined it"))

    def _found(self, work, found, path, report=None) -> None:
        """Turn found settings into parameters of the kind, and remember secrets."""
        for item in found:
            setting = SETTINGS[item.setting]
            parameter = work.new.parameters.get(setting.name)
            if parameter is None:
                default = None if setting.secret else item.value
                work.new.parameters[setting.name] = NewParameter(
                    setting.name, setting.type, default, setting.secret or default is None,
                    setting.doc)
                how = "its value is not copied: build with -D " \
                      f"{setting.name}=... or set COLC_{setting.name}" if setting.secret \
                    else f"default {item.value}, -D {setting.name}=... to change it"
                what = setting.doc.split(" (")[0]
                (report or work.report).add(f"hard-coded {what} -> build parameter "
                                            f"{setting.name} ({how})", item.line)
            if setting.secret:
                self.secrets.append((item, path))

    # ----- configurations -----------------------------------------------------------

    def _kind_of(self, old: OldConfig):
        """(kind name, _KindWork or None) of a configuration, or None when unknown."""
        if self.kind_name:
            return self.kind_name, self.kinds.get(self.kind_name)
        if old.name in self.pairs:
            # a script's target pair (Kind, Config) says it, as the original compiler read it
            kind = self.pairs[old.name]
            return kind, self.kinds.get(kind)
        here = [work for work in self.kinds.values()
                if work.old.path.parent == old.path.parent]
        if len(here) == 1:
            return here[0].old.name, here[0]
        if here:
            # an original project's folder held several kinds: the one whose language
            # the configuration's helper methods are written in
            language = b.language_of(method.body for method in old.methods)
            speaking = [work for work in here if work.language == language]
            if len(speaking) == 1:
                return speaking[0].old.name, speaking[0]
        candidates = [w.old.name for w in here] or _kind_files_beside(old.path)
        if len(candidates) == 1:
            return candidates[0], self.kinds.get(candidates[0])
        what = (f"more than one robot kind is in its folder ({', '.join(candidates)})"
                if candidates else "no original robot kind file (one with <setup>) is in its "
                "folder")
        how = "--script SCRIPT.commonlang (its target pairs pair them) or --kind KIND"
        self.error(old.path, old.line, f"cannot tell which robot kind configuration "
                   f"'{old.name}' belongs to: {what}", "<",
                   notes=[f"name it: {how}" if here else
                          f"name it: {how}, or give the kind's file in the same run"])
        return None

    def _configuration(self, old: OldConfig):
        report = Report(old.path)
        self.reports.append(report)
        if not _IDENTIFIER.match(old.name):
            self.error(old.path, old.line, f"robot configuration name '{old.name}' (the file "
                       "name) must hold only letters, digits and _", "<")
            return None
        owner = self._kind_of(old)
        if owner is None:
            return None
        kind_name, work = owner
        language = work.language if work else _language_beside(old.path, kind_name)
        if language is None:
            self.error(old.path, old.line, f"cannot tell whether configuration '{old.name}' "
                       f"holds C or Python: robot kind '{kind_name}' is not in this run",
                       "<", notes=[f"give {kind_name}.xml in the same run"])
            return None
        report.title = f"original robot configuration -> robot configuration {old.name} " \
                       f"of kind {kind_name}"
        new = NewConfiguration(old.name, kind_name,
                               f"Robot configuration {old.name}, migrated by colc migrate from "
                               f"the original CommonLang file {old.path.name}.\nNative code "
                               "is as it was there; see docs/migrate.md.",
                               f"{old.name} (migrated from the original CommonLang)")
        converted: list[tuple[OldMethod | None, str]] = []  # None: the made main()
        for method in old.methods:
            if language == "python" and method.name == "main":
                report.add("main() kept as the helper original_main, which the program "
                           "runs (main is a name colc's programs keep for themselves)",
                           method.line)
            text, found = self._helper(old.path, method, language, report)
            if text is None:
                continue
            if found:
                if work is None:
                    self._needs_kind(old, kind_name, found[0].line)
                else:
                    self._found(work, found, old.path, report)
            converted.append((method, text))
        if language == "python" and not any(m is not None and m.name == "main"
                                            for m, _ in converted):
            converted.append((None, "def main():\n    setup()\n    while True:\n        loop()"))
            report.add("no main(): the helper original_main runs setup() and then loop() "
                       "forever")
        if language == "cpp":
            converted = _callees_first(converted)
        new.helpers = [_renamed_main(method.name if method else "main", text, language)
                       for method, text in converted]
        self._assignments(old, new, work, language, report)
        taken = {}
        for name, *_ in new.assigns + new.helpers:
            if name in taken:
                self.error(old.path, old.line, f"'{name}' is both an assignment and a helper "
                           "method: today they share one namespace", "<")
            taken[name] = True
        return new, old, report

    def _needs_kind(self, old, kind_name, line) -> None:
        self.error(old.path, line, f"configuration '{old.name}' holds a secret or a network "
                   f"setting, which becomes a build parameter of robot kind '{kind_name}'; "
                   "that kind is not in this run", "",
                   notes=[f"give {kind_name}.xml in the same run"])

    def _assignments(self, old, new, work, language, report) -> None:
        texts = [text for _, text in new.helpers]
        if work:
            texts += [work.new.globals, work.new.setup] + \
                     [m.body for m in work.new.metamethods] + [t for _, t in work.new.helpers]
        for item in old.assignments:
            value = item.value
            if is_secret_word(item.word):
                setting = setting_for(item.word)
                assert setting is not None      # (a secret word always names one)
                if work is None:
                    self._needs_kind(old, new.kind, item.line)
                    continue
                work.new.parameters.setdefault(item.word, NewParameter(
                    item.word, "string", None, True,
                    f"{SETTINGS[setting].doc.split(' (')[0]} (was assigned in {old.path.name})"))
                self.secrets.append((Found(setting, value.strip("\"'"), item.line), old.path))
                report.add(f"<{item.word}> is a secret -> build parameter {item.word} of kind "
                           f"{new.kind} (its value is not copied: -D {item.word}=... or "
                           f"COLC_{item.word})", item.line)
                continue
            in_string = any(f'"{item.word}"' in t or f"'{item.word}'" in t for t in texts)
            if _INT.match(value.strip()) and -(2 ** 31) <= int(value) < 2 ** 31:
                kind, shown = "int", value.strip()
            elif value.strip() in ("true", "false"):
                kind, shown = "boolean", value.strip()
            elif len(value) >= 2 and value[0] == value[-1] and value[0] in "\"'":
                kind, shown = "string", value[1:-1]
            elif in_string:
                kind, shown = "string", value
            else:
                kind, shown = "native", value
            if in_string:
                self._unquote_word(item.word, new, work)
                report.add(f"'{item.word}' was replaced inside a string literal: the literal "
                           f"is now the constant {item.word}", item.line)
            new.assigns.append((item.word, kind, shown))
        if old.assignments:
            plural = "s" if len(old.assignments) != 1 else ""
            report.add(f"{len(old.assignments)} assignment{plural} -> <assign>s (names kept)")
        _semicolons(report)

    def _unquote_word(self, word, new, work) -> None:
        """A string literal that was just an assignment's word becomes its constant."""
        pattern = re.compile(rf"([\"']){re.escape(word)}\1")
        new.helpers = [(name, pattern.sub(word, text)) for name, text in new.helpers]
        if work:
            kind = work.new
            kind.globals, kind.setup = pattern.sub(word, kind.globals), \
                pattern.sub(word, kind.setup)
            kind.helpers = [(name, pattern.sub(word, text)) for name, text in kind.helpers]
            for method in kind.metamethods:
                method.body = pattern.sub(word, method.body)

    # ----- python-ev3dev 1.x -----------------------------------------------------------

    def _ev3dev2(self, work, configurations) -> None:
        """`import ev3dev.ev3 as ev3` has no python-ev3dev2 module: bind the names the
        bodies use from where python-ev3dev2 has them, in a class of that name."""
        alias = work.ev3_alias
        texts = [work.new.globals, work.new.setup] + [m.body for m in work.new.metamethods] + \
            [t for _, t in work.new.helpers] + \
            [t for config, _, _ in configurations for _, t in config.helpers]
        used = sorted({m.group(1) for text in texts
                       for m in re.finditer(rf"\b{re.escape(alias)}\.([A-Za-z_]\w*)", text)})
        where = {name: module for module, names in EV3DEV2_MODULES.items() for name in names}
        unknown = [name for name in used if name not in where]
        for name in unknown:
            self.warning(work.old.path, work.old.line, f"{alias}.{name} (python-ev3dev 1.x) "
                         "has no python-ev3dev2 counterpart colc knows: the lines using it are "
                         "kept, edit them in the migrated files", "<robot", code="W1003")
        work.new.imports = [imp for imp in work.new.imports if imp[0] != "ev3dev.ev3"]
        by_module: dict[str, list[str]] = {}
        for name in used:
            if name in where:
                by_module.setdefault(where[name], []).append(name)
        for module, names in by_module.items():
            work.new.imports.append((module, tuple(names), ""))
        members = "\n".join(f"    {name} = {name}" for name in used if name in where) or \
            "    pass"
        preamble = (f"# The bodies below use python-ev3dev 1.x's module ev3dev.ev3 as "
                    f"`{alias}`; python-ev3dev2\n# has the same classes in other modules, "
                    f"bound here under that name.\nclass {alias}(object):\n{members}")
        work.new.globals = preamble + ("\n\n" + work.new.globals if work.new.globals else "")
        work.report.add(f"import ev3dev.ev3 as {alias} (python-ev3dev 1.x) -> the same classes "
                        f"from python-ev3dev2 ({', '.join(by_module) or 'none used'})")


def _semicolons(report) -> None:
    if report.semicolons:
        report.add(f"{report.semicolons} C line{'s' if report.semicolons != 1 else ''} ended "
                   "with ';', as the original compiler ended them")


def _callees_first(converted):
    """C helpers in an order where each comes after the helpers it calls (C++ needs a
    declaration before a call); a helper in a cycle gets prototypes of the rest."""
    names = {method.name: (method, text) for method, text in converted if method}
    calls = {name: [other for other in names if other != name and
                    re.search(rf"\b{re.escape(other)}\s*\(", text)]
             for name, (_, text) in names.items()}
    order, state = [], {}

    def visit(name, stack) -> None:
        if state.get(name) == "done":
            return
        state[name] = "visiting"
        for callee in calls[name]:
            if state.get(callee) == "visiting":
                stack.add((name, callee))
            else:
                visit(callee, stack)
        state[name] = "done"
        order.append(name)

    cycles = set()
    for name in names:
        visit(name, cycles)
    out = []
    for name in order:
        method, text = names[name]
        prototypes = [b.c_prototype(callee, names[callee][0].returns, names[callee][0].params)
                      for caller, callee in sorted(cycles) if caller == name]
        out.append((method, "\n".join(prototypes + [text])))
    return out


def _kind_files_beside(path: Path):
    """Names of the original robot kind files in a configuration's folder."""
    names = []
    for other in sorted(path.parent.glob("*.xml")):
        if other != path and _original_kind_file(other):
            names.append(other.stem)
    return names


def _original_kind_file(path: Path) -> str | None:
    """The parsertype of an original robot kind file on disk, or None."""
    from lxml import etree

    try:
        root = etree.parse(str(path), etree.XMLParser(resolve_entities=False, no_network=True,
                                                      load_dtd=False)).getroot()
    except (OSError, etree.XMLSyntaxError):
        return None
    parsertype = root.find("setup/parsertype") if root.tag == "robot" else None
    if parsertype is None and root.tag == "robot":
        # the earliest kind files: <extension> alone (original.py)
        extension = root.find("setup/extension")
        return {".ino": "C", ".py": "Python"}.get((extension.text or "").strip()) \
            if extension is not None else None
    return (parsertype.text or "").strip() if parsertype is not None else None


def _language_beside(path: Path, kind_name: str):
    parsertype = _original_kind_file(path.parent / f"{kind_name}.xml")
    return {"C": "cpp", "Python": "python"}.get(parsertype or "")


__all__ = ["Converter", "Report", "SourceLines"]


def _renamed_main(name, text, language):
    """(name, text) of a helper; a Python main() becomes original_main(), since main
    is among the names colc's generated programs define."""
    if language != "python" or name != "main":
        return name, text
    return "original_main", re.sub(r"^def main\(", "def original_main(", text, flags=re.M)
