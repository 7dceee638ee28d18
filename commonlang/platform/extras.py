"""Optional dependencies: which Python module an optional feature imports, and the
extra that brings it (`pip install 'colc[sim]'`; a platform's own, e.g.
`colc-raspberrypi[sim]`, with `package=`).

The extras themselves are declared once, in pyproject.toml; this module reads them
back from the installed package's metadata, so the message a missing module gets
always names the extra that really holds it. Library code calls `require` before
work that needs a module (a simulation of minutes, a server); the CLI prints the
MissingExtra it raises as one line, and turns a ModuleNotFoundError of a module
named here that slipped through into the same line (`missing_extra`).
"""

from __future__ import annotations

import importlib.util
import re
from importlib import metadata

# (the exit-status policy's own, below the SDK, as UsageError is)
from commonlang.exit_status import MissingExtra

__all__ = ["DISTRIBUTIONS", "MissingExtra", "extra_of", "message", "missing_extra", "require"]

# import name -> the distribution on the package index that provides it
DISTRIBUTIONS = {
    "dask": "dask", "distributed": "dask",       # colc sweep on Dask (its [distributed])
    "ev3dev2": "python-ev3dev2",
    "matplotlib": "matplotlib",
    "psutil": "psutil",
    "starlette": "starlette",
    "uvicorn": "uvicorn",
    "websockets": "websockets",
}
_REQUIREMENT = re.compile(r"^\s*([A-Za-z0-9][A-Za-z0-9._-]*).*;\s*extra\s*==\s*['\"]([^'\"]+)")


def _normalized(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def extra_of(distribution: str, package: str = "colc") -> str | None:
    """The first extra of the installed `package` that requires `distribution` (not
    counting `test`, a developer's extra, or `all`), or None."""
    try:
        requirements = metadata.requires(package) or []
    except metadata.PackageNotFoundError:
        return None
    extras = [match.group(2) for match in map(_REQUIREMENT.match, requirements)
              if match and _normalized(match.group(1)) == _normalized(distribution)]
    return next((e for e in extras if e not in ("test", "all")), extras[0] if extras else None)


def message(module: str, needed_for: str, package: str = "colc") -> str:
    """`<needed_for> needs <distribution>, which is not installed: pip install ...`"""
    distribution = DISTRIBUTIONS.get(module, module)
    extra = extra_of(distribution, package)
    if extra:
        return (f"{needed_for} needs {distribution}, which is not installed: "
                f"pip install '{package}[{extra}]'")
    return f"{needed_for} needs {distribution}, which is not installed: pip install " \
           f"{distribution}"


def require(module: str, needed_for: str, package: str = "colc") -> None:
    """Raise MissingExtra unless `module` can be imported; `needed_for` says what
    wants it ("colc studio", "colc sim of an ev3dev brick"), `package` whose extra
    brings it."""
    try:
        found = importlib.util.find_spec(module) is not None
    except (ImportError, ValueError):
        found = False
    if not found:
        raise MissingExtra(message(module, needed_for, package), module)


def missing_extra(exc: ImportError, needed_for: str) -> MissingExtra | None:
    """The MissingExtra for an ImportError of one of the modules named here, or None
    when the import that failed is not an optional dependency (a real bug)."""
    name = (getattr(exc, "name", None) or "").split(".")[0]
    if name not in DISTRIBUTIONS:
        return None
    return MissingExtra(message(name, needed_for), name)
