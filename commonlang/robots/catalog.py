"""Every robot kind and robot configuration a search path offers, read at once: what
`colc robots`, `colc doc` and the editor show of the robot libraries.

A build looks up only the names its script names (lookup.py); the catalog
reads every robot file of the same search path (robot_files.SearchPath), with the
same rules: a file in an earlier folder hides a later one of that name, and a name
two installed libraries define is an error. In the explicit folders (the script's,
--config-path, COLC_PATH) well-formed XML whose root is not a robot element is
skipped, since such a folder may hold other XML; in a library every `*.xml` is a
robot file.

`script_capabilities` matches one script against every configuration: which of the
metamethods it calls each robot implements, with which signature.
"""

from __future__ import annotations

from collections.abc import Collection
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING, Generic, TypeVar

from commonlang.diagnostics import CompileError, Diagnostic, Severity
from commonlang.frontend import syntax as s
from commonlang.robots.files import AmbiguousRobotName, read_robot_file
from commonlang.robots.libraries import RobotLibrary, definitions
from commonlang.robots.lookup import calls_in
from commonlang.robots.model import MetamethodImpl, RobotConfiguration, RobotKind

if TYPE_CHECKING:
    from commonlang.robots.files import SearchPath

_ROBOT_TAGS = ("robot-kind", "robot-configuration")


# what an entry holds: a robot kind or a robot configuration
Robot = TypeVar("Robot", RobotKind, RobotConfiguration)


@dataclass(frozen=True)
class Entry(Generic[Robot]):
    """One robot kind or configuration and where it comes from."""

    robot: Robot
    source: str             # the library's package, or the folder
    library: RobotLibrary | None = None     # None for a folder

    @property
    def name(self) -> str:
        return self.robot.name


@dataclass
class Catalog:
    kinds: dict[str, Entry[RobotKind]] = field(default_factory=dict)          # by name
    configurations: dict[str, Entry[RobotConfiguration]] = field(default_factory=dict)
    libraries: tuple[RobotLibrary, ...] = ()
    diagnostics: list[Diagnostic] = field(default_factory=list)  # broken files, twice a name

    def configurations_of(self, kind_name: str) -> list[Entry[RobotConfiguration]]:
        return [e for e in self.configurations.values() if e.robot.kind == kind_name]

    def metamethods(self) -> dict:
        """{metamethod name: [(kind Entry, MetamethodImpl)]}, kinds in name order."""
        found: dict[str, list[tuple[Entry[RobotKind], MetamethodImpl]]] = {}
        for entry in self.kinds.values():
            for impl in entry.robot.metamethods.values():
                found.setdefault(impl.name, []).append((entry, impl))
        return dict(sorted(found.items()))

    @property
    def errors(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if d.severity is Severity.ERROR]


# read files, by (path, mtime, size): a long-lived language server reads each once
_read_cache: dict = {}


def _read(path: Path):
    stat = path.stat()
    key = (str(path), stat.st_mtime_ns, stat.st_size)
    if key not in _read_cache:
        _read_cache[key] = read_robot_file(path)
    return _read_cache[key]


def _root_tag(path: Path):
    """The root element's tag of an XML file, without reading the rest (None when it
    is not well-formed XML)."""
    from lxml import etree

    try:
        for _, element in etree.iterparse(str(path), events=("start",),
                                          resolve_entities=False, no_network=True,
                                          load_dtd=False):
            return element.tag
    except (etree.XMLSyntaxError, OSError):
        return None
    return None


def read_catalog(search: SearchPath) -> Catalog:
    """Read every robot file of a robot_files.SearchPath into a Catalog; problems
    become its diagnostics (never raised)."""
    catalog = Catalog(libraries=tuple(search.libraries))
    for problem in search.problems:
        catalog.diagnostics.append(Diagnostic(Severity.WARNING, str(problem), code="W0402"))
    taken = set()
    for folder in search.folders:
        for path in sorted(Path(folder).glob("*.xml")):
            tag = _root_tag(path)
            if tag in ("robot", "assignments") and path.stem not in taken:
                # what a build would find under that name: not the library's robot
                taken.add(path.stem)
                _original(catalog, path)
                continue
            # other XML is skipped; a malformed file may be a robot's, and a build
            # would stop at it too
            if path.stem in taken or (tag is not None and tag not in _ROBOT_TAGS):
                continue
            taken.add(path.stem)
            _add(catalog, path, str(folder), None)
    for name, found in sorted(definitions(search.libraries).items()):
        if name in taken:
            continue            # a file of that name in a folder overrides the libraries
        if len(found) > 1:
            ambiguous = AmbiguousRobotName(name, found)
            what = {"robot-kind": "robot kind", "robot-configuration": "robot configuration"}
            message = ambiguous.describe(what.get(_root_tag(found[0][1]), "robot file"))
            catalog.diagnostics.append(Diagnostic(Severity.ERROR, message,
                                                  notes=tuple(ambiguous.notes),
                                                  code="E0403"))
            continue
        library, path = found[0]
        _add(catalog, path, library.package, library)
    return catalog


def _original(catalog, path) -> None:
    """An original CommonLang robot file in a folder: a build would stop at it (with
    the migrate command); listing the robots goes on, with that as a warning."""
    from commonlang.robots.files import load_xml

    try:
        load_xml(path)
    except CompileError as exc:
        catalog.diagnostics.extend(replace(d, severity=Severity.WARNING)
                                   for d in exc.diagnostics)


def _add(catalog, path, source, library) -> None:
    try:
        robot = _read(path)
    except CompileError as exc:
        catalog.diagnostics.extend(exc.diagnostics)
        return
    table = catalog.kinds if isinstance(robot, RobotKind) else catalog.configurations
    table[robot.name] = Entry(robot, source, library)


# ----- a script against every robot --------------------------------------------------

OK, MISSING, DIFFERS = "ok", "missing", "differs"


@dataclass
class Capability:
    """What one robot configuration can do of a script."""

    configuration: Entry
    kind: Entry | None                  # None: its kind is not in the catalog
    status: dict[str, str]              # declared metamethod name -> OK / MISSING / DIFFERS
    lacks: list[str]                    # called metamethods it does not implement
    conflicts: list[tuple[str, str]]    # (declaration, implementation) signatures that differ
    target_known: bool = True

    @property
    def runs(self) -> bool:
        """True when colc builds the script for this robot (a lacking metamethod is
        left out or gives its default, docs/language.md#missing-metamethods; a differing
        signature is an error, as is a kind or target colc does not have)."""
        return self.kind is not None and self.target_known and not self.conflicts

    @property
    def complete(self) -> bool:
        return self.runs and not self.lacks


def called_metamethods(program: s.Program) -> list[str]:
    """The names of the declared metamethods a program's scripts call, in
    declaration order."""
    called = {call.name for script in program.scripts for method in script.methods
              for call in calls_in(method.body) if isinstance(call.callee, s.MetamethodDecl)}
    return [m.name for m in program.metamethods if m.name in called]


def script_capabilities(program: s.Program, catalog: Catalog, known_targets: Collection[str]
                        ) -> list[Capability]:
    """[Capability] of a checked program for every configuration of the catalog, in
    name order."""
    declared: dict[str, s.MetamethodDecl] = {}
    for meta in program.metamethods:
        declared.setdefault(meta.name, meta)
    called = set(called_metamethods(program))
    out = []
    for _, entry in sorted(catalog.configurations.items()):
        kind_entry = catalog.kinds.get(entry.robot.kind)
        status, lacks, conflicts = {}, [], []
        for meta_name, decl in declared.items():
            impl = kind_entry.robot.metamethods.get(meta_name) if kind_entry else None
            if impl is None:
                status[meta_name] = MISSING
                if meta_name in called:
                    lacks.append(meta_name)
            elif (impl.return_type, [t for t, _ in impl.params]) != \
                    (decl.return_type, [p.type for p in decl.params]):
                status[meta_name] = DIFFERS
                conflicts.append((decl.signature, impl.signature))
            else:
                status[meta_name] = OK
        known = kind_entry is not None and kind_entry.robot.target in known_targets
        out.append(Capability(entry, kind_entry, status, lacks, conflicts, known))
    return out
