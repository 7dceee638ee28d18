"""Finding, validating and reading robot kind and robot configuration XML files.

Lookup of a name N is the file N.xml in, in order: the script's folder, each
--config-path, each entry of COLC_PATH, then the installed robot libraries
(robot_libraries.py: the shipped one and every package registered under the
`colc.robots` entry point). The first folder that has the file wins, so a file
next to the script overrides a library's on purpose; among the installed
libraries a name must be defined once, and a name two of them define is an error
that names both. Every file is parsed with entity expansion and network access
off and validated against schema/robot.xsd with xmlschema before anything in it
is used; a file that passed is remembered by content hash in the user cache, so
an unchanged file is not validated again on every build.
"""

from __future__ import annotations

import hashlib
import os
import textwrap
from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from commonlang.diagnostics import Diagnostic, Severity
from commonlang.resources import data_dir
from commonlang.robots.libraries import LibraryProblem, RobotLibrary, installed_libraries
from commonlang.robots.model import (
    Constant,
    FactDecl,
    Helper,
    Import,
    MetamethodImpl,
    NativeCode,
    Parameter,
    ParamRole,
    RobotConfiguration,
    RobotFileError,
    RobotKind,
    Setting,
)

if TYPE_CHECKING:
    from lxml.etree import _Element


class AmbiguousRobotName(Exception):
    """A robot file name that two or more installed robot libraries define."""

    def __init__(self, name, candidates) -> None:
        self.name = name
        self.candidates = list(candidates)       # [(RobotLibrary, Path)]
        distributions = ", ".join(library.distribution.split(" ")[0] or library.package
                                  for library, _ in self.candidates)
        self.notes = [f"pip uninstall one of them ({distributions}), or put the file you "
                      "mean next to the script or in a --config-path folder (those come "
                      "first)"]
        super().__init__(self.describe())

    def describe(self, what: str = "robot kind or configuration") -> str:
        both = " and ".join(f"{library.package} of {library.distribution or '?'} ({path})"
                            for library, path in self.candidates)
        return f"{what} '{self.name}' is defined by more than one installed robot " \
               f"library: {both}"


@dataclass(frozen=True)
class SearchPath:
    """Where robot files are looked up: `folders` in order (the script's, each
    --config-path, COLC_PATH), then the installed `libraries`. Iterating gives every
    folder in lookup order."""

    folders: tuple[Path, ...]
    libraries: tuple[RobotLibrary, ...] = ()
    problems: tuple[LibraryProblem, ...] = ()

    def __iter__(self) -> Iterator[Path]:
        yield from self.folders
        for library in self.libraries:
            if library.folder not in self.folders:
                yield library.folder

    def find(self, name: str) -> Path | None:
        """The file N.xml that defines `name`, or None; raises AmbiguousRobotName
        when it is in no folder and two installed libraries define it."""
        for folder in self.folders:
            candidate = folder / f"{name}.xml"
            if _is_file(candidate):
                return candidate
        found = [(library, library.folder / f"{name}.xml") for library in self.libraries]
        found = [(library, path) for library, path in found if _is_file(path)]
        if len(found) > 1:
            raise AmbiguousRobotName(name, found)
        return found[0][1] if found else None

    def describe(self) -> str:
        """The places searched, for a message: folders, then the libraries by package."""
        places = [str(folder) for folder in self.folders]
        if self.libraries:
            places.append("the installed robot libraries ("
                          + ", ".join(lib.package for lib in self.libraries) + ")")
        else:
            # e.g. an editable install made before colc registered its own library
            places.append("the installed robot libraries (none is installed: installing "
                          "colc with pip registers the shipped one)")
        return ", ".join(places)


def _is_file(path: Path) -> bool:
    """Whether `path` is a file; a name the system refuses (longer than a file name
    may be) is no file, so a long robot name is "not found", not a traceback."""
    try:
        return path.is_file()
    except OSError:
        return False


def search_path(script_path: str | Path | None, config_paths: Iterable[str | Path] = (),
                environ: Mapping[str, str] | None = None,
                libraries: Iterable[RobotLibrary] | None = None) -> SearchPath:
    """The robot file search path of a script, in lookup order. `libraries` defaults
    to the installed robot libraries (robot_libraries.installed_libraries)."""
    environ = os.environ if environ is None else environ
    folders = [Path(script_path).resolve().parent] if script_path is not None else []
    folders += [Path(p) for p in config_paths]
    folders += [Path(p) for p in environ.get("COLC_PATH", "").split(os.pathsep) if p]
    unique = []
    for folder in folders:
        if folder not in unique:
            unique.append(folder)
    problems = ()
    if libraries is None:
        libraries, problems = installed_libraries()
    return SearchPath(tuple(unique), tuple(libraries), tuple(problems))


def find(name: str, folders: SearchPath | Iterable[Path]) -> Path | None:
    """The N.xml that defines `name` in a SearchPath (or the first in a list of
    folders), or None."""
    if isinstance(folders, SearchPath):
        return folders.find(name)
    for folder in folders:
        candidate = folder / f"{name}.xml"
        if _is_file(candidate):
            return candidate
    return None


def _error(message, file, line=0, *, code):
    return RobotFileError([Diagnostic(Severity.ERROR, message, str(file), line, code=code)])


# ----- XML reading and validation ------------------------------------------------

_schema = None


def _schema_path():
    return data_dir("schema") / "robot.xsd"


def _validator():
    global _schema
    if _schema is None:
        import xmlschema

        _schema = xmlschema.XMLSchema(str(_schema_path()))
    return _schema


def _cache_marker(data: bytes):
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    digest = hashlib.sha256(_schema_path().read_bytes() + b"\0" + data).hexdigest()
    return Path(base) / "colc" / "validated" / digest


def load_xml(path: Path) -> _Element:
    """Parse and validate one robot file; returns the lxml root element."""
    from lxml import etree

    from commonlang.frontend.source import MAX_SOURCE_BYTES

    try:
        with open(path, "rb") as handle:
            data = handle.read(MAX_SOURCE_BYTES + 1)
    except OSError as exc:
        raise _error(f"cannot read robot file: {exc.strerror}", path, code="E0003")
    if len(data) > MAX_SOURCE_BYTES:
        raise _error(f"robot file is larger than {MAX_SOURCE_BYTES // (1024 * 1024)} MiB, "
                     "the most colc reads", path, code="E0004")
    parser = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False,
                             huge_tree=False)
    try:
        root = etree.fromstring(data, parser, base_url=str(path))
    except etree.XMLSyntaxError as exc:
        line = exc.position[0] if exc.position else 0
        raise _error(f"malformed XML: {exc.msg}", path, line, code="E0411")
    tree = root.getroottree()
    if tree.docinfo.doctype:
        raise _error("a DOCTYPE is not allowed in robot files (entities are never expanded)",
                     path, 1, code="E0412")
    _refuse_original(root, path, data)
    marker = _cache_marker(data)
    if not marker.exists():
        problems = [
            Diagnostic(Severity.ERROR, f"robot file does not match the schema: {err.reason}"
                       + (f" (at {err.path})" if err.path else ""),
                       str(path), getattr(err, "sourceline", None) or 0, code="E0407")
            for err in _validator().iter_errors(tree)
        ]
        if problems:
            raise RobotFileError(problems)
        try:
            marker.parent.mkdir(parents=True, exist_ok=True)
            marker.touch()
        except OSError:
            pass  # a read-only cache only costs time
    return root


def _refuse_original(root, path: Path, data: bytes):
    """A robot file of the original CommonLang is an error that says so and gives the
    `colc migrate` command, not a schema error. It is not skipped in favour of a
    library's robot of the same name: a file next to a script is there on purpose,
    and its pins and bodies are what the author means the robot to run."""
    if root.tag in ("robot-kind", "robot-configuration"):
        return          # today's format (and no need to load the migration code)
    from commonlang.robots.migration.original import looks_original, migrate_command

    if not looks_original(root):
        return
    line = root.sourceline or 1
    text = data.decode("utf-8", errors="replace").split("\n")
    col = text[line - 1].find(f"<{root.tag}") + 1 if line <= len(text) else 0
    raise RobotFileError([Diagnostic(
        Severity.ERROR, f"'{path.name}' is a robot file of the original CommonLang (root "
        f"<{root.tag}>), which colc reads only once it is migrated", str(path), line,
        max(col, 0), len(root.tag) + 1,
        (f"migrate it (the original is kept as {path.name}.orig): "
         f"{migrate_command(path)}",), code="E0408")])


def _native(element, path) -> NativeCode:
    """The text of an element as native code, dedented, with its first line number."""
    raw = element.text or ""
    leading = raw[: len(raw) - len(raw.lstrip("\n\r \t"))]
    line = element.sourceline + leading.count("\n")
    text = textwrap.dedent(raw.strip("\n").rstrip())
    # strip('\n') keeps the indentation of the first line so dedent sees it
    return NativeCode(text.strip("\n"), str(path), line)


def _doc(element):
    doc = element.find("doc")
    return " ".join((doc.text or "").split()) if doc is not None else ""


def _root(path: Path, tag: str, what: str, expected_name: str):
    """The validated root element of a robot file that must be a <tag> named expected_name."""
    root = load_xml(path)
    if root.tag != tag:
        raise _error(f"'{path.name}' is a <{root.tag}>, but a {what} was expected for "
                     f"'{expected_name}'", path, root.sourceline, code="E0413")
    name = root.get("name")
    if name != expected_name:
        raise _error(f"{what} file '{path.name}' is named '{name}' inside; "
                     f"expected '{expected_name}'", path, root.sourceline, code="E0413")
    return root


# what reading each robot file gave, with the bytes it was read from: the language
# server checks a script again on every edit, and parsing and validating its robot
# files again was a quarter of that; a file whose bytes changed is read again
_READ: dict = {}
_READ_KEPT = 64


def _remembered(reader):
    """`reader(path, name)`, whose result is reused while the file's bytes are the
    same (the robot model is never changed once read)."""
    def read(path, expected_name):
        from commonlang.frontend.source import MAX_SOURCE_BYTES

        try:
            with open(path, "rb") as handle:
                data = handle.read(MAX_SOURCE_BYTES + 1)
        except OSError:
            return reader(path, expected_name)     # it says why
        key = (reader.__name__, str(path), expected_name)
        found = _READ.get(key)
        if found is not None and found[0] == data:
            return found[1]
        value = reader(path, expected_name)
        if len(_READ) >= _READ_KEPT:
            _READ.clear()
        _READ[key] = (data, value)
        return value
    read.__name__, read.__doc__ = reader.__name__, reader.__doc__
    return read


@_remembered
def read_kind(path: Path, expected_name: str) -> RobotKind:
    """Read a robot kind file (validated) into a RobotKind."""
    return _kind(_root(path, "robot-kind", "robot kind", expected_name), path, expected_name)


def read_robot_file(path: Path) -> RobotKind | RobotConfiguration:
    """Read any robot file (validated), named after its file: a RobotKind or a
    RobotConfiguration, whichever its root element says."""
    root = load_xml(path)
    if root.tag not in _READERS:
        raise _error(f"'{path.name}' is a <{root.tag}>, not a robot kind or robot "
                     "configuration", path, root.sourceline, code="E0413")
    what, reader = _READERS[root.tag]
    if root.get("name") != path.stem:
        raise _error(f"{what} file '{path.name}' is named '{root.get('name')}' inside; "
                     f"expected '{path.stem}'", path, root.sourceline, code="E0413")
    return reader(root, path, path.stem)


def _kind(root, path: Path, expected_name: str) -> RobotKind:
    kind = RobotKind(name=expected_name, target=root.get("target"), file=str(path), doc=_doc(root),
                     extension=root.get("extension"), board=root.get("board"))
    for element in root:
        tag = element.tag
        if tag == "import":
            names = tuple(n.strip() for n in (element.get("names") or "").split(",") if n.strip())
            kind.imports.append(Import((element.text or "").strip(), names,
                                       element.get("as") or "", element.sourceline))
        elif tag == "parameter":
            kind.parameters.append(Parameter(
                element.get("name"), element.get("type", "string"), element.get("default"),
                element.get("required", "false") in ("true", "1"), _doc(element), str(path),
                element.sourceline, element.get("embed", "")))
        elif tag == "setting":
            kind.settings.append(Setting(
                element.get("name"), element.get("type", "int"),
                _optional_int(element.get("min")), _optional_int(element.get("max")),
                tuple((element.get("one-of") or "").split()), _doc(element), str(path),
                element.sourceline))
        elif tag in ("globals", "setup", "main", "fault"):
            setattr(kind, tag, _native(element, path))
        elif tag == "helper":
            kind.helpers.append(Helper(element.get("name"), _native(element, path),
                                       element.sourceline))
        elif tag == "world":
            for fact in element.findall("fact"):
                kind.facts[fact.get("name")] = FactDecl(
                    fact.get("name"), tuple((fact.get("args") or "").split()), _doc(fact),
                    str(path), fact.sourceline, fact.get("of") == "robot")
        elif tag == "metamethod":
            params = [(p.get("type"), p.get("name")) for p in element.findall("param")]
            roles = {index: ParamRole(p.get("role"), p.get("max-length"), str(path),
                                      p.sourceline)
                     for index, p in enumerate(element.findall("param")) if p.get("role")}
            objects = {index: p.get("object")
                       for index, p in enumerate(element.findall("param")) if p.get("object")}
            texts = frozenset(index for index, p in enumerate(element.findall("param"))
                              if p.get("pass") == "text")
            impl = MetamethodImpl(
                element.get("name"), element.get("returns", "void"), params,
                _native(element.find("body"), path), _doc(element), str(path),
                element.sourceline, roles, objects, texts=texts)
            if element.find("action") is not None:
                from commonlang.robots.actions import read_action

                impl.action = read_action(element, impl, path)
            kind.metamethods[element.get("name")] = impl
    if any(m.action for m in kind.metamethods.values()):
        from commonlang.robots.actions import check_actions

        check_actions(kind)
    return kind


def _optional_int(text):
    return None if text is None else int(text)     # the schema made it an integer


@_remembered
def read_configuration(path: Path, expected_name: str) -> RobotConfiguration:
    """Read a robot configuration file (validated) into a RobotConfiguration."""
    root = _root(path, "robot-configuration", "robot configuration", expected_name)
    return _configuration(root, path, expected_name)


def _configuration(root, path: Path, expected_name: str) -> RobotConfiguration:
    config = RobotConfiguration(expected_name, root.get("kind"), str(path), root.sourceline,
                                _doc(root))
    for element in root:
        if element.tag == "assign":
            config.constants.append(_constant(element, path))
        elif element.tag == "helper":
            config.helpers.append(Helper(element.get("name"), _native(element, path),
                                         element.sourceline))
    return config


# root element -> (what it is, its reader)
_READERS: dict[str, tuple[str, Callable[[_Element, Path, str], RobotKind | RobotConfiguration]]] = {
    "robot-kind": ("robot kind", _kind),
    "robot-configuration": ("robot configuration", _configuration)}


def _constant(element: Any, path: str | Path) -> Constant:
    kind = element.get("type", "int")
    text = element.text or ""
    name = element.get("name")
    value: int | bool | str
    if kind == "int":
        try:
            value = int(text.strip())
        except ValueError:
            raise _error(f"constant '{name}' is declared int but its value is '{text.strip()}'",
                         path, element.sourceline, code="E0414")
        if not -(2 ** 31) <= value < 2 ** 31:
            raise _error(f"constant '{name}' = {value} does not fit in a 32-bit int",
                         path, element.sourceline, code="E0414")
    elif kind == "boolean":
        if text.strip() not in ("true", "false"):
            raise _error(f"constant '{name}' is declared boolean; its value must be true or "
                         f"false, not '{text.strip()}'", path, element.sourceline, code="E0414")
        value = text.strip() == "true"
    elif kind == "native":
        value = text.strip()
        if not value:
            raise _error(f"native constant '{name}' has no value", path, element.sourceline,
                         code="E0414")
    else:
        value = text
    return Constant(name, kind, value, str(path), element.sourceline)
