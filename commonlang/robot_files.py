"""Finding, validating and reading robot kind and robot configuration XML files.

Lookup of a name N is the file N.xml in, in order: the script's folder, each
--config-path, each entry of COLC_PATH, the shipped library (metamethods/).
Every file is parsed with entity expansion and network access off and validated
against schema/robot.xsd with xmlschema before anything in it is used; a file
that passed is remembered by content hash in the user cache, so an unchanged file
is not validated again on every build.
"""

from __future__ import annotations

import hashlib
import os
import textwrap
from pathlib import Path

from commonlang.diagnostics import CompileError, Diagnostic, Severity
from commonlang.resources import data_dir
from commonlang.robots import (Constant, Helper, Import, MetamethodImpl, NativeCode,
                               Parameter, ParamRole, RobotConfiguration, RobotKind)


def search_path(script_path, config_paths=(), environ=None):
    """The folders searched for robot files, in lookup order."""
    environ = os.environ if environ is None else environ
    folders = [Path(script_path).resolve().parent]
    folders += [Path(p) for p in config_paths]
    folders += [Path(p) for p in environ.get("COLC_PATH", "").split(os.pathsep) if p]
    folders.append(data_dir("metamethods"))
    unique = []
    for folder in folders:
        if folder not in unique:
            unique.append(folder)
    return unique


def find(name, folders):
    """The first N.xml in `folders`, or None."""
    for folder in folders:
        candidate = folder / f"{name}.xml"
        if candidate.is_file():
            return candidate
    return None


class RobotFileError(CompileError):
    pass


def _error(message, file, line=0):
    return RobotFileError([Diagnostic(Severity.ERROR, message, str(file), line)])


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


def load_xml(path: Path):
    """Parse and validate one robot file; returns the lxml root element."""
    from lxml import etree

    try:
        data = path.read_bytes()
    except OSError as exc:
        raise _error(f"cannot read robot file: {exc.strerror}", path)
    parser = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False,
                             huge_tree=False)
    try:
        root = etree.fromstring(data, parser, base_url=str(path))
    except etree.XMLSyntaxError as exc:
        line = exc.position[0] if exc.position else 0
        raise _error(f"malformed XML: {exc.msg}", path, line)
    tree = root.getroottree()
    if tree.docinfo.doctype:
        raise _error("a DOCTYPE is not allowed in robot files (entities are never expanded)",
                     path, 1)
    marker = _cache_marker(data)
    if not marker.exists():
        problems = [
            Diagnostic(Severity.ERROR, f"robot file does not match the schema: {err.reason}"
                       + (f" (at {err.path})" if err.path else ""),
                       str(path), getattr(err, "sourceline", None) or 0)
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
                     f"'{expected_name}'", path, root.sourceline)
    name = root.get("name")
    if name != expected_name:
        raise _error(f"{what} file '{path.name}' is named '{name}' inside; "
                     f"expected '{expected_name}'", path, root.sourceline)
    return root


def read_kind(path: Path, expected_name: str) -> RobotKind:
    """Read a robot kind file (validated) into a RobotKind."""
    root = _root(path, "robot-kind", "robot kind", expected_name)
    kind = RobotKind(name=expected_name, target=root.get("target"), file=str(path), doc=_doc(root),
                     extension=root.get("extension"), board=root.get("board"))
    for element in root:
        tag = element.tag
        if tag == "import":
            names = tuple(n.strip() for n in (element.get("names") or "").split(",") if n.strip())
            kind.imports.append(Import((element.text or "").strip(), names,
                                       element.get("as") or ""))
        elif tag == "parameter":
            kind.parameters.append(Parameter(
                element.get("name"), element.get("type", "string"), element.get("default"),
                element.get("required", "false") in ("true", "1"), _doc(element), str(path),
                element.sourceline))
        elif tag in ("globals", "setup", "main", "fault"):
            setattr(kind, tag, _native(element, path))
        elif tag == "helper":
            kind.helpers.append(Helper(element.get("name"), _native(element, path)))
        elif tag == "metamethod":
            params = [(p.get("type"), p.get("name")) for p in element.findall("param")]
            roles = {index: ParamRole(p.get("role"), p.get("max-length"), str(path),
                                      p.sourceline)
                     for index, p in enumerate(element.findall("param")) if p.get("role")}
            kind.metamethods[element.get("name")] = MetamethodImpl(
                element.get("name"), element.get("returns", "void"), params,
                _native(element.find("body"), path), _doc(element), str(path),
                element.sourceline, roles)
    return kind


def read_configuration(path: Path, expected_name: str) -> RobotConfiguration:
    """Read a robot configuration file (validated) into a RobotConfiguration."""
    root = _root(path, "robot-configuration", "robot configuration", expected_name)
    config = RobotConfiguration(expected_name, root.get("kind"), str(path), root.sourceline,
                                _doc(root))
    for element in root:
        if element.tag == "assign":
            config.constants.append(_constant(element, path))
        elif element.tag == "helper":
            config.helpers.append(Helper(element.get("name"), _native(element, path)))
    return config


def _constant(element, path) -> Constant:
    kind = element.get("type", "int")
    text = element.text or ""
    name = element.get("name")
    if kind == "int":
        try:
            value = int(text.strip())
        except ValueError:
            raise _error(f"constant '{name}' is declared int but its value is '{text.strip()}'",
                         path, element.sourceline)
        if not -(2 ** 31) <= value < 2 ** 31:
            raise _error(f"constant '{name}' = {value} does not fit in a 32-bit int",
                         path, element.sourceline)
    elif kind == "boolean":
        if text.strip() not in ("true", "false"):
            raise _error(f"constant '{name}' is declared boolean; its value must be true or "
                         f"false, not '{text.strip()}'", path, element.sourceline)
        value = text.strip() == "true"
    elif kind == "native":
        value = text.strip()
        if not value:
            raise _error(f"native constant '{name}' has no value", path, element.sourceline)
    else:
        value = text
    return Constant(name, kind, value, str(path), element.sourceline)
