"""Resolving the target pairs of scripts to robots, and the checks that need them.

For each `(Kind, Config)` pair: find and read both files (files.py: the
script's folder, --config-path, COLC_PATH, then the installed robot libraries), check
that the configuration belongs to that kind and that the kind's target exists;
then check that every metamethod the kind implements with a name from
metamethodscollection has the declared signature, and that every constant
argument whose <param> has a role (an MQTT topic) is one the robot can use.
"""

from __future__ import annotations

from collections.abc import Collection, Iterable, Iterator, Mapping
from pathlib import Path
from typing import TYPE_CHECKING

from commonlang.diagnostics import CompileError
from commonlang.frontend import syntax as s
from commonlang.frontend.constant_eval import ConstantError, NotConstant, evaluate
from commonlang.messaging.topics import byte_length, filter_problem, topic_problem
from commonlang.robots.files import AmbiguousRobotName, find, read_configuration, read_kind
from commonlang.robots.model import Robot, RobotConfiguration, RobotKind

if TYPE_CHECKING:
    from commonlang.diagnostics import Reporter
    from commonlang.robots.files import SearchPath

# a robot file a compile read: ('kind' or 'configuration', the name, the file)
RobotFileUse = tuple[str, str, Path]


def resolve(program: s.Program, folders: SearchPath | Iterable[Path], reporter: Reporter,
            known_targets: Collection[str], used_files: list[RobotFileUse] | None = None
            ) -> dict[tuple[str, str], Robot]:
    """Map (kind, config) -> Robot for every target pair that resolves.

    `used_files`, when given, is a list that gets (what, name, path) for every robot
    file read (`colc build -v` says which were used).

    Problems are reported at the pair's position in the script (not found, other
    kind) or in the XML file (malformed, schema violation), once per file.
    """
    loader = _Loader(folders, reporter, used_files)
    where = folders.describe() if hasattr(folders, "describe") else \
        ", ".join(str(f) for f in folders)
    # an installed library that could not be loaded may be the one a name is in
    broken = [str(problem) for problem in getattr(folders, "problems", ())]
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
                                      "COLC_PATH, or pip install the robot library that "
                                      "has it", *broken], code="E0401",
                               fields={"name": pair.kind})
            elif isinstance(kind, AmbiguousRobotName):
                reporter.error(kind.describe("robot kind"), program.file, pair.line,
                               pair.kind_col, len(pair.kind), notes=kind.notes, code="E0403")
            config = loader.get(pair.config, read_configuration, "robot configuration")
            if config is _MISSING:
                reporter.error(f"robot configuration '{pair.config}' not found (no "
                               f"{pair.config}.xml in {where})", program.file, pair.line,
                               pair.config_col, len(pair.config), notes=broken, code="E0402",
                               fields={"name": pair.config})
            elif isinstance(config, AmbiguousRobotName):
                reporter.error(config.describe("robot configuration"), program.file,
                               pair.line, pair.config_col, len(pair.config),
                               notes=config.notes, code="E0403")
            if not isinstance(kind, RobotKind) or not isinstance(config, RobotConfiguration):
                continue
            if kind.target not in known_targets:
                reporter.error(f"robot kind '{kind.name}' asks for target '{kind.target}', "
                               f"which colc does not have (known: {', '.join(known_targets)})",
                               program.file, pair.line, pair.kind_col, len(pair.kind),
                               notes=[f"see {kind.file}", *_target_hint(kind.target)], code="E0506")
                continue
            if config.kind != kind.name:
                reporter.error(f"robot configuration '{pair.config}' belongs to robot kind "
                               f"'{config.kind}', not '{kind.name}'", program.file, pair.line,
                               pair.config_col, len(pair.config),
                               notes=[f"see {config.file}:{config.line}"], code="E0405")
                continue
            robots[key] = Robot(kind, config)
    return robots


def _target_hint(target):
    """Where a target colc does not have comes from, when colc knows."""
    if target == "python_pi":
        return ["the Raspberry Pi target python_pi comes with the Raspberry Pi plug-in "
                "(colc migrate gives the original fork's Raspberry Pi robots this target)"]
    return []


_MISSING, _BROKEN = "missing", "broken"


class _Loader:
    """Reads each robot file once per run; remembers files that are missing or broken."""

    def __init__(self, folders, reporter, used_files) -> None:
        self.folders = folders
        self.reporter = reporter
        self.used_files = used_files
        self.cache: dict[str, object] = {}   # name -> what reading it gave (or _MISSING...)

    def get(self, name, reader, what):
        if name in self.cache:
            value = self.cache[name]
            # a missing file is reported at every pair naming it; a broken one once
            return _BROKEN if value is _BROKEN else value
        try:
            path = find(name, self.folders)
        except AmbiguousRobotName as exc:
            # reported at every pair naming it, like a missing file
            self.cache[name] = exc
            return exc
        if path is None:
            self.cache[name] = _MISSING
            return _MISSING
        if self.used_files is not None:
            self.used_files.append((what, name, path))
        try:
            self.cache[name] = reader(path, name)
        except CompileError as exc:
            self.reporter.extend(exc.diagnostics)
            self.cache[name] = _BROKEN
        return self.cache[name]


def check_signatures(program: s.Program, robots: Mapping[tuple[str, str], Robot],
                     reporter: Reporter) -> None:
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
                    notes=[f"the implementation is at {impl.file}:{impl.line}"], code="E0406")


# role -> (what the argument must be, the check of its text)
_ROLE_CHECKS = {
    "mqtt-filter": ("a valid MQTT topic filter", filter_problem),
    "mqtt-topic": ("a topic that can be published to", topic_problem),
}


def check_parameter_roles(program: s.Program, robots: Mapping[tuple[str, str], Robot],
                          reporter: Reporter) -> None:
    """A constant argument of a metamethod whose <param> has a role must suit it on
    every robot its script targets: a valid filter, a topic without wildcards, no
    longer than the robot's max-length. Arguments computed at run time are the
    robot's to check. Each problem is reported once, at the argument."""
    reported = set()

    def report(message, file, line, col=0, length=1, notes=(), *, code) -> None:
        key = (file, line, col, message)
        if key not in reported:
            reported.add(key)
            reporter.error(message, file, line, col, length, notes=notes, code=code)

    for script in program.scripts:
        pairs = dict.fromkeys((p.kind, p.config) for p in script.targets)
        targeted = [robots[pair] for pair in pairs if pair in robots]
        with_roles = {impl.name for robot in targeted
                      for impl in robot.kind.metamethods.values() if impl.roles}
        if not with_roles & {m.name for m in program.metamethods}:
            continue   # no declared metamethod has an argument with a role: no walk
        calls = [c for m in script.methods for c in calls_in(m.body)
                 if isinstance(c.callee, s.MetamethodDecl)]
        for robot in targeted:
            for call in calls:
                impl = robot.kind.metamethods.get(call.name)
                if impl is None or len(call.args) != len(impl.params):
                    continue
                for index, role in sorted(impl.roles.items()):
                    _check_argument(program.file, call.args[index], role, robot, report)


def _check_argument(file, arg, role, robot, report) -> None:
    try:
        value = evaluate(arg)
    except (NotConstant, ConstantError):
        return                    # computed at run time: the robot checks it
    if not isinstance(value, str) or role.role not in _ROLE_CHECKS:
        return
    length = getattr(arg, "length", 1)
    wanted, problem_of = _ROLE_CHECKS[role.role]
    problem = problem_of(value)
    if problem:
        report(f"{_shown(value)} is not {wanted}: {problem}", file, arg.line, arg.col, length,
               code="E0409")
        return
    limit = _limit(role, robot, report)
    if limit is not None and byte_length(value) > limit:
        note = f"{role.file}:{role.line} limits this argument to {role.max_length}"
        robot_name = f"robot kind '{robot.kind.name}'"
        if not role.max_length.isdigit():      # the configuration's constant
            note += f", which {robot.config.file} assigns {limit}"
            robot_name = f"robot '{robot.config.name}'"
        report(f"topic {_shown(value)} is {byte_length(value)} bytes, longer than {robot_name} "
               f"takes ({limit} bytes)", file, arg.line, arg.col, length, notes=[note],
               code="E0410")


def _shown(text, limit=40):
    """A topic quoted for a message: shortened, control characters escaped."""
    shown = text if len(text) <= limit else text[:limit - 3] + "..."
    return "'" + "".join(ch if ch.isprintable() else f"\\u{ord(ch):04x}" for ch in shown) + "'"


def _limit(role, robot, report):
    """The max-length of a role on one robot, in bytes (None: no limit)."""
    if role.max_length is None:
        return None
    if role.max_length.isdigit():
        return int(role.max_length)
    for constant in robot.config.constants:
        if constant.name == role.max_length and constant.type == "int":
            return constant.value
    report(f"max-length names '{role.max_length}', but robot configuration "
           f"'{robot.config.name}' assigns no int constant of that name", role.file, role.line,
           notes=[f"see {robot.config.file}"], code="E0415")
    return None


def calls_in(node: s.Node) -> Iterator[s.Call]:
    """Every call in a statement or expression tree, outermost first."""
    # a loop with a stack, not recursive generators: a 2,000-line script has tens
    # of thousands of nodes, and the language server walks them after every edit
    stack: list[object] = [node]       # nodes, and lists of them
    while stack:
        item = stack.pop()
        if isinstance(item, list):
            stack.extend(reversed(item))
            continue
        if isinstance(item, s.Call):
            yield item
        if isinstance(item, s.Node):
            stack.extend(reversed([value for key, value in vars(item).items()
                                   if key not in ("callee", "symbol", "type")
                                   and isinstance(value, (s.Node, list))]))
