"""Resolving the target pairs of scripts to robots, and the checks that need them.

For each `(Kind, Config)` pair: find and read both files (robot_files.py), check
that the configuration belongs to that kind and that the kind's target exists;
then check that every metamethod the kind implements with a name from
metamethodscollection has the declared signature.
"""

from __future__ import annotations

from commonlang.diagnostics import CompileError
from commonlang.robot_files import find, read_configuration, read_kind
from commonlang.robots import Robot


def resolve(program, folders, reporter, known_targets, console=None):
    """Map (kind, config) -> Robot for every target pair that resolves.

    Problems are reported at the pair's position in the script (not found, other
    kind) or in the XML file (malformed, schema violation), once per file.
    """
    loader = _Loader(folders, reporter, console)
    where = ", ".join(str(f) for f in folders)
    robots = {}
    for script in program.scripts:
        for pair in script.targets:
            key = (pair.kind, pair.config)
            if key in robots:
                continue
            kind = loader.get(pair.kind, read_kind, "robot kind")
            if kind is _MISSING:
                reporter.error(f"robot kind '{pair.kind}' not found (no {pair.kind}.xml in "
                               f"{where})", program.file, pair.line, pair.kind_col,
                               len(pair.kind),
                               notes=["add the folder that has it with --config-path or "
                                      "COLC_PATH"])
            config = loader.get(pair.config, read_configuration, "robot configuration")
            if config is _MISSING:
                reporter.error(f"robot configuration '{pair.config}' not found (no "
                               f"{pair.config}.xml in {where})", program.file, pair.line,
                               pair.config_col, len(pair.config))
            if kind in (_MISSING, _BROKEN) or config in (_MISSING, _BROKEN):
                continue
            if kind.target not in known_targets:
                reporter.error(f"robot kind '{kind.name}' asks for target '{kind.target}', "
                               f"which colc does not have (known: {', '.join(known_targets)})",
                               program.file, pair.line, pair.kind_col, len(pair.kind),
                               notes=[f"see {kind.file}"])
                continue
            if config.kind != kind.name:
                reporter.error(f"robot configuration '{pair.config}' belongs to robot kind "
                               f"'{config.kind}', not '{kind.name}'", program.file, pair.line,
                               pair.config_col, len(pair.config),
                               notes=[f"see {config.file}:{config.line}"])
                continue
            robots[key] = Robot(kind, config)
    return robots


_MISSING, _BROKEN = "missing", "broken"


class _Loader:
    """Reads each robot file once per run; remembers files that are missing or broken."""

    def __init__(self, folders, reporter, console):
        self.folders = folders
        self.reporter = reporter
        self.console = console
        self.cache = {}

    def get(self, name, reader, what):
        if name in self.cache:
            value = self.cache[name]
            # a missing file is reported at every pair naming it; a broken one once
            return _BROKEN if value is _BROKEN else value
        path = find(name, self.folders)
        if path is None:
            self.cache[name] = _MISSING
            return _MISSING
        if self.console is not None:
            self.console.detail(f"colc: {what} '{name}': {path}")
        try:
            self.cache[name] = reader(path, name)
        except CompileError as exc:
            self.reporter.extend(exc.diagnostics)
            self.cache[name] = _BROKEN
        return self.cache[name]


def check_signatures(program, robots, reporter):
    """A kind implementing a declared metamethod must use the declared signature."""
    declared = {m.name: m for m in program.metamethods}
    seen_kinds = set()
    for robot in robots.values():
        kind = robot.kind
        if kind.name in seen_kinds:
            continue
        seen_kinds.add(kind.name)
        for impl in kind.metamethods.values():
            decl = declared.get(impl.name)
            if decl is None:
                continue
            if (impl.return_type, [t for t, _ in impl.params]) != \
                    (decl.return_type, [p.type for p in decl.params]):
                reporter.error(
                    f"robot kind '{kind.name}' implements '{impl.signature}', but "
                    f"metamethodscollection declares '{decl.signature}'",
                    program.file, decl.line, decl.name_col, len(decl.name),
                    notes=[f"the implementation is at {impl.file}:{impl.line}"])
