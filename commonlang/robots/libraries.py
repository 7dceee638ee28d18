"""The installed robot libraries: Python packages registered under the entry-point
group `colc.robots`, whose `*.xml` files (next to the package's `__init__.py`) are
robot kinds and robot configurations.

colc's own libraries (each shipped platform's `robots` package) register the same way in
colc's pyproject.toml, so the core names no robot and a library installed with pip
works like the shipped one:

    [project.entry-points."colc.robots"]
    raspberrypi = "colc_raspberrypi"          # a package holding RaspberryPi.xml, ...

A name N is the file N.xml; it must be defined by at most one installed library
(robot_files.SearchPath reports a name two libraries define when it is looked up).
A library whose package cannot be found is not an error by itself: its problem is
kept and shown where it matters (a name not found, `colc robots`, `colc doc`).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from commonlang import plugins
from commonlang.plugins import ROBOTS, distribution_of, package_folder

ENTRY_POINT_GROUP = ROBOTS


@dataclass(frozen=True)
class RobotLibrary:
    """One installed robot library."""

    name: str               # the entry point's name, e.g. 'ev3dev'
    package: str            # the package it names, e.g. 'commonlang.platforms.ev3dev.robots'
    folder: Path            # where that package's robot files are
    distribution: str       # the distribution that registered it, e.g. 'colc 0.1.0'

    @property
    def shipped(self) -> bool:
        """Whether colc itself ships this library (one of its platforms' robots)."""
        return self.distribution.split(" ")[0] == "colc"

    def files(self) -> list:
        """The robot files of the library, by name."""
        return sorted(self.folder.glob("*.xml"))

    def __str__(self) -> str:
        return f"{self.package} ({self.distribution})" if self.distribution else self.package


@dataclass(frozen=True)
class LibraryProblem:
    """An entry point of the group that names no usable package."""

    entry_point: str        # 'name = value'
    distribution: str
    message: str

    def __str__(self) -> str:
        source = f" of {self.distribution}" if self.distribution else ""
        return f"robot library entry point '{self.entry_point}'{source}: {self.message}"


@lru_cache(maxsize=1)
def installed_libraries() -> tuple:
    """(libraries, problems): every robot library the entry points name, sorted by
    package name, and the entry points that name none. Read once per process
    (`refresh()` reads them again, e.g. after a pip install in a long-lived server)."""
    libraries, problems, folders = [], [], set()
    for entry_point in plugins.registered(ENTRY_POINT_GROUP):
        package = entry_point.module
        distribution = distribution_of(entry_point)
        folder, problem = package_folder(package)
        if folder is None:
            problems.append(LibraryProblem(f"{entry_point.name} = {entry_point.value}",
                                           distribution, problem or ""))
            continue
        folder = folder.resolve()
        if folder in folders:
            continue            # one package registered twice is still one library
        folders.add(folder)
        libraries.append(RobotLibrary(entry_point.name, package, folder, distribution))
    libraries.sort(key=lambda lib: (lib.package, lib.name))
    return tuple(libraries), tuple(problems)


def refresh() -> None:
    """Forget what was read, so the next call sees the libraries installed now."""
    installed_libraries.cache_clear()
    plugins.refresh()


def definitions(libraries: Iterable[RobotLibrary]) -> dict[str, list[tuple[RobotLibrary, Path]]]:
    """{name: [(library, path), ...]}: which libraries define each robot file name."""
    found: dict[str, list[tuple[RobotLibrary, Path]]] = {}
    for library in libraries:
        for path in library.files():
            found.setdefault(path.stem, []).append((library, path))
    return found
