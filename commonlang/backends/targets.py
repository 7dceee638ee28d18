"""Targets: the folders under targets/ that say how a program is written out.

A target folder holds only what differs between targets: `target.toml` (language,
file layout, type names, reserved words) and its Jinja templates. The code that
spells expressions and statements is per language (cpp_code.py, python_code.py),
so a new robot family on an existing language is a new folder and no Python.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path

from commonlang.resources import data_dir

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib


@dataclass(frozen=True)
class Target:
    name: str
    description: str
    language: str
    extension: str
    layout: str             # 'sketch-folder' or 'file'
    template: str
    folder: Path
    types: dict
    reserved: frozenset     # every name a user identifier must not take
    executable: bool = False
    # LANGUAGE.md §4 on this target: "wraps" when its ints already wrap in 32 bits
    # (C++ with -fwrapv), "unbounded" when lowering must wrap (Python ints)
    int_overflow: str = "wraps"
    # "unspecified" when the compiler may evaluate operands and arguments in any
    # order (C++): lowering then hoists them into temporaries, left to right
    operand_order: str = "left-to-right"
    # the language's keywords, and the names colc's generated code defines (subsets of
    # `reserved`): what even a local name (a metamethod's parameter) cannot be
    keywords: frozenset = frozenset()
    generated: frozenset = frozenset()

    def output_path(self, program_name: str, extension: str | None = None) -> str:
        """Relative path of a program's file, e.g. 'MyScriptShieldBot1/MyScriptShieldBot1.ino'."""
        filename = f"{program_name}.{extension or self.extension}"
        if self.layout == "sketch-folder":
            return f"{program_name}/{filename}"
        return filename


_cache: dict = {}
_SEMANTICS = {"int_overflow": ("wraps", "unbounded"),
              "operand_order": ("left-to-right", "unspecified")}


def _semantics(table: dict, folder: Path) -> dict:
    """The [semantics] table of a target.toml, checked (a typo must not silently
    change what programs mean)."""
    out = {}
    for key, value in table.items():
        if key not in _SEMANTICS or value not in _SEMANTICS[key]:
            choices = ", ".join(f"{k} = {'|'.join(v)}" for k, v in _SEMANTICS.items())
            raise ValueError(f"{folder / 'target.toml'}: [semantics] {key} = {value!r} is "
                             f"not one of: {choices}")
        out[key] = value
    return out


def _names_files(folder: Path, files) -> frozenset:
    """The names listed in a target's name files (one a line, `#` starts a comment
    line): lists too long to keep by hand, generated from the target's own tools."""
    names = set()
    for name in files:
        with open(folder / name, encoding="utf-8") as handle:
            names.update(line.strip() for line in handle
                         if line.strip() and not line.startswith("#"))
    return frozenset(names)


def available() -> list:
    """Names of every target folder shipped with colc."""
    root = data_dir("targets")
    return sorted(p.name for p in root.iterdir() if (p / "target.toml").is_file())


def load(name: str) -> Target:
    """The target called `name` (a folder under targets/)."""
    if name not in _cache:
        folder = data_dir("targets") / name
        with open(folder / "target.toml", "rb") as handle:
            data = tomllib.load(handle)
        table = data["reserved"]
        # names even a local cannot take: keywords, and (C++) macros without parameters
        keywords = frozenset(table.get("keywords", [])) | \
            _names_files(folder, table.get("keyword_files", []))
        generated = frozenset(table.get("generated", []))
        reserved = keywords | generated | frozenset(table.get("builtins", [])) | \
            _names_files(folder, table.get("files", []))
        _cache[name] = Target(data["name"], data["description"], data["language"],
                              data["extension"], data["layout"], data["template"], folder,
                              dict(data["types"]), reserved, bool(data.get("executable")),
                              **_semantics(data.get("semantics", {}), folder),
                              keywords=keywords, generated=generated)
    return _cache[name]
