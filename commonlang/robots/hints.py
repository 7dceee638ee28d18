"""Hints that need the robot files: the declaration of a metamethod a script calls
but has not declared, with the signature the robots implement it with; and "did you
mean" for a robot kind or configuration name that no file has.

The checker runs before the robots are looked up, so it can only say
`meta void TurnRight(...);`; once they are known, that note is replaced by the
real declaration — from the robots the script targets, else from any robot kind
of the search path (the installed robot libraries among them). Diagnostics are
recognised by their code and fields (the name, the suggestions), never by their
English text.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Mapping
from dataclasses import replace
from typing import TYPE_CHECKING

from commonlang.diagnostics import Diagnostic, as_fields
from commonlang.frontend.checker import DECLARE_NOTE
from commonlang.robots.catalog import Catalog, read_catalog
from commonlang.robots.files import SearchPath

if TYPE_CHECKING:
    from commonlang.robots.model import Robot

# the codes this module completes (diagnostic_codes.py): an unknown metamethod, and a
# robot kind or configuration no file has
UNKNOWN_METAMETHOD, KIND_NOT_FOUND, CONFIGURATION_NOT_FOUND = "E0202", "E0401", "E0402"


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
    catalog = _catalog(folders, catalog_cache)
    for kind_name, entry in sorted(catalog.kinds.items()):
        impl = entry.robot.metamethods.get(name)
        if impl is not None:
            found.setdefault(impl.declaration, []).append(kind_name)
    return found


def _catalog(folders, catalog_cache):
    """The catalog of the search path, read once per call of with_declaration_hints."""
    if not catalog_cache:
        catalog_cache.append(read_catalog(folders))
    return catalog_cache[0]


def with_declaration_hints(diagnostics: Iterable[Diagnostic],
                           robots: Mapping[tuple[str, str], Robot],
                           folders: SearchPath | None) -> list[Diagnostic]:
    """The diagnostics, each unknown metamethod nothing is close to given the
    declaration the robots implement it with, and a robot name no file has given
    the closest name one has. They are recognised by their code and fields."""
    out: list[Diagnostic] = []
    catalog_cache: list[Catalog] = []      # (read on first need, by _catalog)
    for diag in diagnostics:
        if diag.code in (KIND_NOT_FOUND, CONFIGURATION_NOT_FOUND) and \
                isinstance(folders, SearchPath):
            diag = _closest_robot(diag, _catalog(folders, catalog_cache))
        elif diag.code == UNKNOWN_METAMETHOD and not diag.get("suggestions"):
            diag = _declared(diag, _implementations(diag.get("name"), robots, folders,
                                                    catalog_cache))
        out.append(diag)
    return out


def _closest_robot(diag, catalog):
    names = catalog.kinds if diag.code == KIND_NOT_FOUND else catalog.configurations
    close = difflib.get_close_matches(diag.get("name"), sorted(names), n=1, cutoff=0.75)
    if not close:
        return diag
    fields = dict(diag.fields, suggestions=close)
    return replace(diag, notes=(f"did you mean '{close[0]}'?",) + diag.notes,
                   fields=as_fields(fields))


def _declared(diag, found):
    """An unknown metamethod with no close name has one note, the checker's vague
    declaration; it becomes the declarations the robots implement."""
    name = diag.get("name")
    if not found:
        notes = (f"{DECLARE_NOTE} meta void {name}(...); (no robot kind found implements "
                 "it)",)
    else:
        notes = tuple(f"{DECLARE_NOTE} {declaration} (implemented by {', '.join(kinds)})"
                      for declaration, kinds in found.items())
    return replace(diag, notes=notes)
