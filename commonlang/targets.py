"""Targets: folders holding a `target.toml` and its templates, found in the packages
registered under the entry-point group `colc.targets` (colc's own, `targets/` of
the repository, registers like any other).

A target holds only what differs between targets: its back end, deployer and
simulator (by plug-in name), file layout, type names beyond the back end's,
reserved names of its platform (the Arduino API, ...), the [semantics] it gives
CommonLang's ints and operands, and its Jinja templates. A new robot family on an
existing language is a new folder and no Python.
"""

from __future__ import annotations

import sys
from collections.abc import Iterable
from dataclasses import dataclass, field
from functools import cache, lru_cache
from pathlib import Path
from typing import Any

from commonlang import plugins

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib


@dataclass(frozen=True)
class Target:
    name: str
    description: str
    backend: str            # a colc.backends plug-in name, e.g. 'cpp'
    extension: str
    layout: str             # 'sketch-folder' or 'file'
    template: str
    folder: Path
    types: dict[str, str]   # CommonLang type -> the language's spelling
    reserved: frozenset[str]    # every name a user identifier must not take
    executable: bool = False
    deployer: str | None = None     # a colc.deployers plug-in name, e.g. 'avrdude'
    simulator: str | None = None    # a colc.simulators plug-in name, e.g. 'simavr'
    # docs/language.md#integers-wrap on this target: "wraps" when its ints already wrap in 32 bits
    # (C++ with -fwrapv), "unbounded" when lowering must wrap (Python ints)
    int_overflow: str = "wraps"
    # "unspecified" when the compiler may evaluate operands and arguments in any
    # order (C++): lowering then hoists them into temporaries, left to right
    operand_order: str = "left-to-right"
    # the language's keywords, and the names colc's generated code defines (subsets of
    # `reserved`): what even a local name (a metamethod's parameter) cannot be
    keywords: frozenset[str] = frozenset()
    generated: frozenset[str] = frozenset()
    package: str = field(default="", compare=False)   # the package it came from
    # the oldest version of the target's language its programs must run on ("3.5":
    # the EV3 brick's Python); "" when the back end's own default holds
    language_version: str = ""

    def output_path(self, program_name: str, extension: str | None = None) -> str:
        """Relative path of a program's file, e.g. 'MyScriptShieldBot1/MyScriptShieldBot1.ino'."""
        filename = f"{program_name}.{extension or self.extension}"
        if self.layout == "sketch-folder":
            return f"{program_name}/{filename}"
        return filename

    # Any: the plug-in protocols live in backends/ and platform/, layers above this one
    def backend_plugin(self) -> Any:
        """The Backend object this target names."""
        return plugins.named(plugins.BACKENDS, self.backend)

    def deployer_plugin(self) -> Any:
        """The Deployer object this target names, or None."""
        return plugins.named(plugins.DEPLOYERS, self.deployer) if self.deployer else None

    def simulator_plugin(self) -> Any:
        """The Simulator object this target names, or None."""
        return plugins.named(plugins.SIMULATORS, self.simulator) if self.simulator else None


class TargetError(ValueError):
    """A target.toml colc cannot use; the message names the file."""


_SEMANTICS = {"int_overflow": ("wraps", "unbounded"),
              "operand_order": ("left-to-right", "unspecified")}
_LAYOUTS = ("sketch-folder", "file")


def _semantics(table: dict, file: Path) -> dict:
    """The [semantics] table of a target.toml, checked (a typo must not silently
    change what programs mean)."""
    out = {}
    for key, value in table.items():
        if key not in _SEMANTICS or value not in _SEMANTICS[key]:
            choices = ", ".join(f"{k} = {'|'.join(v)}" for k, v in _SEMANTICS.items())
            raise TargetError(f"{file}: [semantics] {key} = {value!r} is not one of: "
                              f"{choices}")
        out[key] = value
    return out


@lru_cache(maxsize=1)
def _folders() -> dict:
    """{target name: (folder, package)} over every installed target package; the
    first package (by entry-point name) that has a name wins."""
    found: dict[str, tuple[Path, str]] = {}
    for entry_point in plugins.registered(plugins.TARGETS):
        folder, _problem = plugins.package_folder(entry_point.module)
        if folder is None:
            continue        # reported by `colc robots`; a target of it is just unknown
        for sub in sorted(folder.iterdir()):
            if (sub / "target.toml").is_file():
                found.setdefault(sub.name, (sub, entry_point.module))
    return found


def _names_files(folder: Path, files: Iterable[str]) -> frozenset[str]:
    """The names listed in a target's name files (one a line, `#` starts a comment
    line): lists too long to keep by hand, generated from the target's own tools."""
    names: set[str] = set()
    for name in files:
        with open(folder / name, encoding="utf-8") as handle:
            names.update(line.strip() for line in handle
                         if line.strip() and not line.startswith("#"))
    return frozenset(names)


def available() -> list:
    """Names of every installed target."""
    return sorted(_folders())


@cache
def load(name: str) -> Target:
    """The target called `name`; TargetError if it is not installed or unusable."""
    folders = _folders()
    if name not in folders:
        raise TargetError(f"no installed target is called '{name}' (installed: "
                          f"{', '.join(sorted(folders)) or 'none'})")
    folder, package = folders[name]
    file = folder / "target.toml"
    with open(file, "rb") as handle:
        data = tomllib.load(handle)
    try:
        backend = plugins.named(plugins.BACKENDS, data["backend"])
        layout = data.get("layout", "file")
        if layout not in _LAYOUTS:
            raise TargetError(f"{file}: layout = {layout!r} is not one of "
                              f"{', '.join(_LAYOUTS)}")
        table = data.get("reserved", {})
        # names even a local cannot take: the language's keywords, the target's (C++:
        # macros without parameters), and the names colc's generated code defines
        keywords = frozenset(backend.keywords) | frozenset(table.get("keywords", [])) | \
            _names_files(folder, table.get("keyword_files", []))
        generated = frozenset(table.get("generated", []))
        reserved = keywords | generated | frozenset(table.get("builtins", [])) | \
            _names_files(folder, table.get("files", []))
        types = {**backend.types, **data.get("types", {})}
        return Target(data.get("name", name), data.get("description", name),
                      data["backend"], data["extension"], layout, data["template"], folder,
                      types, reserved, bool(data.get("executable")),
                      data.get("deployer"), data.get("simulator"),
                      **_semantics(data.get("semantics", {}), file),
                      keywords=keywords, generated=generated, package=package,
                      language_version=str(data.get("language_version", "")))
    except KeyError as exc:
        raise TargetError(f"{file}: the key {exc.args[0]!r} is missing") from None
    except OSError as exc:
        raise TargetError(f"{file}: a names file cannot be read: {exc}") from None
    except plugins.PluginError as exc:
        raise TargetError(f"{file}: {exc}") from None


def refresh() -> None:
    """Forget what was read (after a pip install in a long-lived process)."""
    _folders.cache_clear()
    load.cache_clear()
