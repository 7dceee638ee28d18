"""Hints that need the robot files: the declaration of a metamethod a script calls
but has not declared, with the signature the robots implement it with; and "did you
mean" for a robot kind or configuration name that no file has.

The checker runs before the robots are looked up, so it can only say
`meta void TurnRight(...);`; once they are known, that note is replaced by the
real declaration — from the robots the script targets, else from any robot kind
of the search path (the installed robot libraries among them).
"""

from __future__ import annotations

import difflib
import re
from dataclasses import replace

from commonlang.robots.catalog import read_catalog
from commonlang.robots.files import SearchPath

_UNKNOWN = re.compile(r"unknown metamethod '([A-Za-z_][A-Za-z0-9_]*)'")
_VAGUE = "declare it in metamethodscollection:"
_NOT_FOUND = re.compile(r"robot (kind|configuration) '([A-Za-z_][A-Za-z0-9_]*)' not found")


def _implementations(name, robots, folders, catalog_cache):
    """{declaration: [robot kind]} of `name`: the targeted kinds', else the catalog's."""
    found = {}
    for robot in robots.values():
        impl = robot.kind.metamethods.get(name)
        if impl is not None:
            kinds = found.setdefault(impl.declaration, [])
            if robot.kind.name not in kinds:
                kinds.append(robot.kind.name)
    if found or not isinstance(folders, SearchPath):
        return found
    if not catalog_cache:
        catalog_cache.append(read_catalog(folders))
    for kind_name, entry in sorted(catalog_cache[0].kinds.items()):
        impl = entry.robot.metamethods.get(name)
        if impl is not None:
            found.setdefault(impl.declaration, []).append(kind_name)
    return found


def with_declaration_hints(diagnostics, robots, folders) -> list:
    """The diagnostics, each unknown metamethod's vague note made its declaration, and
    a robot name no file has given the closest name one has."""
    out, catalog_cache = [], []
    for diag in diagnostics:
        missing = _NOT_FOUND.match(diag.message)
        if missing is not None and isinstance(folders, SearchPath):
            if not catalog_cache:
                catalog_cache.append(read_catalog(folders))
            catalog = catalog_cache[0]
            names = catalog.kinds if missing.group(1) == "kind" else catalog.configurations
            close = difflib.get_close_matches(missing.group(2), list(names), n=1, cutoff=0.75)
            if close:
                diag = replace(diag, notes=(f"did you mean '{close[0]}'?",) + diag.notes)
            out.append(diag)
            continue
        unknown = _UNKNOWN.match(diag.message)
        if unknown is None or not any(n.startswith(_VAGUE) for n in diag.notes):
            out.append(diag)
            continue
        found = _implementations(unknown.group(1), robots, folders, catalog_cache)
        if not found:
            notes = [n if not n.startswith(_VAGUE) else
                     n + " (no robot kind found implements it)" for n in diag.notes]
        else:
            notes = [n for n in diag.notes if not n.startswith(_VAGUE)]
            for declaration, kinds in found.items():
                notes.append(f"{_VAGUE} {declaration} (implemented by {', '.join(kinds)})")
        out.append(replace(diag, notes=tuple(notes)))
    return out
