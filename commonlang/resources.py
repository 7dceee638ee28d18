"""Where the shipped data lives: grammar, target folders, robot library, schema.

In a wheel these folders are installed inside the package (see pyproject.toml); in a
checkout or an editable install they are the top-level folders of the repository.
Robot files are not looked up here: the shipped robot library is the package
`commonlang.metamethods`, found through its `colc.robots` entry point like any
other (robot_libraries.py).
"""

from __future__ import annotations

from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent


def data_dir(name: str) -> Path:
    """The folder `name` ('grammar', 'targets', 'metamethods', 'schema')."""
    inside = _PACKAGE / name
    if inside.is_dir():
        return inside
    return _PACKAGE.parent / name
