"""Where the core's shipped data lives: the grammar and the robot-file schema.

In a wheel these folders are installed inside the package (see pyproject.toml); in a
checkout or an editable install they are the top-level folders of the repository.
Robot files and target folders are not looked up here: they belong to the platforms
(commonlang/platforms/*), found through their `colc.robots` and `colc.targets`
entry points like any other (robots/libraries.py, targets.py).
"""

from __future__ import annotations

import os
from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent


def data_dir(name: str) -> Path:
    """The folder `name` ('grammar', 'schema', 'docs', 'examples')."""
    inside = _PACKAGE / name
    if inside.is_dir():
        return inside
    return _PACKAGE.parent / name


def cache_root(cache_dir: str | Path | None = None) -> Path:
    """colc's cache folder: `cache_dir`, else $XDG_CACHE_HOME/colc, else ~/.cache/colc.
    What is kept there (built Arduino cores, the simulator's harness, compiled
    templates) is keyed by everything it was made from, so a stale entry is never
    used; deleting the folder is always safe."""
    if cache_dir:
        return Path(cache_dir)
    xdg = os.environ.get("XDG_CACHE_HOME")
    # The XDG spec says a relative value is invalid and must be ignored.
    if xdg and os.path.isabs(xdg):
        return Path(xdg) / "colc"
    return Path.home() / ".cache" / "colc"
