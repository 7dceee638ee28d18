"""colc's plug-in points: entry-point groups an installed distribution registers in.

    colc.robots      a package whose *.xml files are robot kinds and configurations
    colc.targets     a package whose sub-folders holding a target.toml are targets
    colc.backends    a Backend (backends/backend.py): how IR is spelt in a language
    colc.deployers   a Deployer (commonlang/platform/deployer.py): how a program gets onto a robot
    colc.simulators  a Simulator (commonlang/platform/simulator.py): how `colc sim` runs a program
    colc.commands    a module with `register(sub)`: more `colc` subcommands

colc registers its own robots, targets, back ends, deployers and simulators in its
pyproject.toml exactly as an outside package does, so the core names none of them.
A target's target.toml names its back end, deployer and simulator by their entry-point
names (docs/plugins.md).
"""

from __future__ import annotations

import importlib
import importlib.util
import json
import os
import re
import sys
from functools import cache, lru_cache
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    import importlib.metadata

ROBOTS = "colc.robots"
TARGETS = "colc.targets"
BACKENDS = "colc.backends"
DEPLOYERS = "colc.deployers"
SIMULATORS = "colc.simulators"
COMMANDS = "colc.commands"


class PluginError(Exception):
    """A plug-in that is named but cannot be used; the message says which and why."""


def distribution_of(entry_point: Registration | importlib.metadata.EntryPoint) -> str:
    """'colc 0.1.0': the distribution that registered an entry point, or ''."""
    if isinstance(entry_point, Registration):
        return entry_point.distribution
    dist = getattr(entry_point, "dist", None)
    if dist is None:
        return ""
    return f"{dist.metadata['Name'] or dist.name} {dist.version}".strip()


# importlib.metadata's reading of an entry point's value: `module[:attr.attr] [extras]`
_VALUE = re.compile(r"(?P<module>[\w.]+)\s*(:\s*(?P<attr>[\w.]+)\s*)?((?P<extras>\[.*\])\s*)?$")


class Registration:
    """One entry point as colc uses it: name, value, group, the distribution that
    registered it — plain data, so the scan can be kept in a file (`load` imports
    what it names, as importlib.metadata.EntryPoint.load does)."""

    __slots__ = ("distribution", "group", "name", "value")

    def __init__(self, name: str, value: str, group: str, distribution: str = "") -> None:
        self.name, self.value, self.group = name, value, group
        self.distribution = distribution

    @property
    def module(self) -> str:
        match = _VALUE.match(self.value)
        return match.group("module") if match else self.value

    @property
    def attr(self) -> str | None:
        match = _VALUE.match(self.value)
        return match.group("attr") if match else None

    def load(self) -> Any:   # what a plug-in registered: a module, class or object
        value = importlib.import_module(self.module)
        for part in (self.attr or "").split("."):
            if part:
                value = getattr(value, part)
        return value

    def __repr__(self) -> str:
        return f"Registration({self.name!r}, {self.value!r}, {self.group!r})"


def package_folder(package: str) -> tuple[Path, None] | tuple[None, str]:
    """(folder, None) of an importable package, or (None, the reason there is none).
    Only find_spec: the package's parents are imported, its own code is not run."""
    try:
        spec = importlib.util.find_spec(package)
    except (ImportError, ValueError) as exc:
        return None, f"package '{package}' cannot be imported ({exc})"
    except Exception as exc:
        return None, f"package '{package}' cannot be imported ({type(exc).__name__}: {exc})"
    if spec is None:
        return None, f"package '{package}' is not installed"
    if not spec.submodule_search_locations:
        return None, (f"'{package}' is a module, not a package (its data files sit next "
                      "to a package's __init__.py)")
    if spec.origin and spec.origin.endswith("__init__.py"):
        return Path(spec.origin).parent, None
    return Path(next(iter(spec.submodule_search_locations))), None


GROUPS = (ROBOTS, TARGETS, BACKENDS, DEPLOYERS, SIMULATORS, COMMANDS)
_CACHE_FORMAT = 2       # (1: one scan per file)


@lru_cache(maxsize=1)
def _every_entry_point() -> dict:
    """{group: [Registration]} of colc's groups. Reading every installed
    distribution's metadata costs more than the rest of a small build, so the
    result is kept in colc's cache folder, keyed by what the scan reads (see
    `installation_key`); an entry whose key differs, or that cannot be read, is
    never used, and the scan runs again."""
    key = installation_key()
    path = _cache_file()
    found = _read_cache(path, key)
    if found is None:
        found = _scan()
        _write_cache(path, key, found)
    return found


def _scan() -> dict:
    from importlib.metadata import entry_points

    every = entry_points()
    return {group: [Registration(ep.name, ep.value, group, distribution_of(ep))
                    for ep in every.select(group=group)] for group in GROUPS}


def installation_key() -> list:
    """What decides the entry points importlib.metadata finds: every folder on
    sys.path (the current one for ''), the distributions' metadata folders in it
    and when each one's entry_points.txt was written (pip writes a new one on every
    install, and an uninstall removes the folder); a zip or egg on the path by its
    own time stamp."""
    key = [_CACHE_FORMAT, sys.version, sys.prefix]
    for entry in sys.path:
        # ('' and the current folder's own name are the same place: `colc` and
        # `python -m commonlang` share the entry)
        folder = os.path.abspath(entry or os.curdir)
        try:
            names = sorted(n for n in os.listdir(folder)
                           if n.lower().endswith((".dist-info", ".egg-info")))
        except NotADirectoryError:
            key.append([folder, _stamp(folder)])
            continue
        except OSError:
            continue
        key.append([folder, [[n, _stamp(os.path.join(folder, n, "entry_points.txt"))
                             if os.path.isdir(os.path.join(folder, n))
                             else _stamp(os.path.join(folder, n))] for n in names]])
    return key


def _stamp(path: str) -> list[int] | None:
    try:
        found = os.stat(path)
    except OSError:
        return None
    return [found.st_mtime_ns, found.st_size]


def _cache_file() -> Path:
    """One file per Python installation (a venv's prefix), so that two of them used
    in turn do not overwrite each other's scan every time."""
    import zlib

    from commonlang.resources import cache_root

    tag = zlib.crc32(f"{sys.prefix}\0{sys.version}".encode())
    return cache_root() / f"entry-points-{tag:08x}.json"


_KEPT = 4     # scans per file: `colc` and `python -m commonlang` see different sys.paths


def _read_cache(path: Path, key: object) -> dict[str, list[Registration]] | None:
    """The groups of the kept scan whose key is `key`, or None."""
    try:
        with open(path, encoding="utf-8") as handle:
            data = json.load(handle)
        for entry in data["scans"]:
            if entry["key"] == key:
                return {group: [Registration(name, value, group, dist)
                                for name, value, dist in entry["groups"][group]]
                        for group in GROUPS}
    except (OSError, ValueError, KeyError, TypeError):
        pass
    return None


def _write_cache(path: Path, key: object, found: dict[str, list[Registration]]) -> None:
    """This scan first, then the others kept, atomically (a temporary file renamed),
    or not at all (no writable cache)."""
    scans = [{"key": key, "groups": {group: [[ep.name, ep.value, ep.distribution]
                                             for ep in found[group]] for group in GROUPS}}]
    try:
        with open(path, encoding="utf-8") as handle:
            kept = json.load(handle)["scans"]
        scans += [entry for entry in kept if isinstance(entry, dict)
                  and entry.get("key") != key][:_KEPT - 1]
    except (OSError, ValueError, KeyError, TypeError):
        pass
    temporary = path.with_name(f"{path.name}.{os.getpid()}.tmp")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        with open(temporary, "w", encoding="utf-8") as handle:
            json.dump({"scans": scans}, handle)
        os.replace(temporary, path)
    except OSError:
        try:
            os.unlink(temporary)
        except OSError:
            pass


def registered(group: str) -> list:
    """The entry points of a group, by name (the first of a name wins; see `named`)."""
    return sorted(_every_entry_point()[group], key=lambda ep: ep.name)


@cache
def named(group: str, name: str) -> Any:   # the group says what it is; plug-ins vary
    """The object the entry point `name` of `group` names, loaded (a class is
    instantiated); PluginError when there is none, two, or it fails to load."""
    every = _every_entry_point()[group]
    found = [ep for ep in every if ep.name == name]
    values = {ep.value for ep in found}
    if not found:
        known = ", ".join(sorted({ep.name for ep in every})) or "none"
        raise PluginError(f"no {group} plug-in is called '{name}' (installed: {known})")
    if len(values) > 1:
        owners = " and ".join(f"{ep.value} ({distribution_of(ep)})" for ep in found)
        raise PluginError(f"the {group} plug-in '{name}' is registered twice: {owners}")
    entry_point = found[0]
    try:
        value = entry_point.load()
    except Exception as exc:
        raise PluginError(f"{group} plug-in '{name}' = {entry_point.value} "
                          f"({distribution_of(entry_point)}) cannot be loaded: "
                          f"{type(exc).__name__}: {exc}") from exc
    return value() if isinstance(value, type) else value


def refresh() -> None:
    """Forget loaded plug-ins (after a pip install in a long-lived process)."""
    _every_entry_point.cache_clear()
    named.cache_clear()
