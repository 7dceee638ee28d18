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

import importlib.util
from functools import lru_cache
from importlib.metadata import entry_points
from pathlib import Path

ROBOTS = "colc.robots"
TARGETS = "colc.targets"
BACKENDS = "colc.backends"
DEPLOYERS = "colc.deployers"
SIMULATORS = "colc.simulators"
COMMANDS = "colc.commands"


class PluginError(Exception):
    """A plug-in that is named but cannot be used; the message says which and why."""


def distribution_of(entry_point) -> str:
    """'colc 0.1.0': the distribution that registered an entry point, or ''."""
    dist = getattr(entry_point, "dist", None)
    if dist is None:
        return ""
    return f"{dist.metadata['Name'] or dist.name} {dist.version}".strip()


def package_folder(package: str):
    """(folder, None) of an importable package, or (None, the reason there is none).
    Only find_spec: the package's parents are imported, its own code is not run."""
    try:
        spec = importlib.util.find_spec(package)
    except (ImportError, ValueError) as exc:
        return None, f"package '{package}' cannot be imported ({exc})"
    except Exception as exc:  # noqa: BLE001 -- a parent package's own import failed
        return None, f"package '{package}' cannot be imported ({type(exc).__name__}: {exc})"
    if spec is None:
        return None, f"package '{package}' is not installed"
    if not spec.submodule_search_locations:
        return None, (f"'{package}' is a module, not a package (its data files sit next "
                      "to a package's __init__.py)")
    if spec.origin and spec.origin.endswith("__init__.py"):
        return Path(spec.origin).parent, None
    return Path(list(spec.submodule_search_locations)[0]), None


@lru_cache(maxsize=1)
def _every_entry_point() -> dict:
    """{group: [entry points]} of colc's groups. Reading the installed distributions'
    entry points costs milliseconds per call, so it is done once per process (the
    result, on every Python colc supports, answers select(group=...) cheaply)."""
    every = entry_points()
    groups = (ROBOTS, TARGETS, BACKENDS, DEPLOYERS, SIMULATORS, COMMANDS)
    return {group: list(every.select(group=group)) for group in groups}


def registered(group: str) -> list:
    """The entry points of a group, by name (the first of a name wins; see `named`)."""
    return sorted(_every_entry_point()[group], key=lambda ep: ep.name)


@lru_cache(maxsize=None)
def named(group: str, name: str):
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
    except Exception as exc:  # noqa: BLE001 -- an outside package's import failed
        raise PluginError(f"{group} plug-in '{name}' = {entry_point.value} "
                          f"({distribution_of(entry_point)}) cannot be loaded: "
                          f"{type(exc).__name__}: {exc}") from exc
    return value() if isinstance(value, type) else value


def refresh():
    """Forget loaded plug-ins (after a pip install in a long-lived process)."""
    _every_entry_point.cache_clear()
    named.cache_clear()
