"""The external programs a platform drives (SDK): finding them, naming the Debian
package that provides a missing one, and running them.

Every tool runs with LC_ALL=C so that its messages are plain ASCII in one known wording
(gcc otherwise quotes with typographic quotes in a UTF-8 locale), which the message
parsers rely on.
"""

from __future__ import annotations

import os
import shutil
import subprocess
from collections.abc import Iterable, Mapping, Sequence

from commonlang.platform.errors import firmware_error

# Debian package of the tools the SDK itself uses, for the "install ..." hint; a
# platform passes its own tools' packages to find_tools.
DEBIAN_PACKAGES = {"ssh": "openssh-client", "scp": "openssh-client"}


def install_hint(packages: Iterable[str]) -> str:
    """The note telling which Debian packages to install."""
    names = sorted(set(packages))
    plural = "s" if len(names) > 1 else ""
    return (f"install the Debian package{plural} {', '.join(names)} "
            f"(apt-get install {' '.join(names)})")


def find_tools(*names: str, packages: Mapping[str, str] | None = None,
               first: Iterable[str | os.PathLike[str]] = (),
               after: Iterable[str | os.PathLike[str]] = ()) -> dict[str, str]:
    """Absolute paths of `names`: in the folders `first` (a platform's own tools, say
    those installed with its core), then on PATH, then in the folders `after`; one
    CompileError naming every missing one and the Debian packages to install
    (`packages`: tool -> package, beyond the SDK's own)."""
    found: dict[str, str] = {}
    missing: list[str] = []
    for name in names:
        path = (shutil.which(name, path=os.pathsep.join(map(str, first))) if first else None) \
            or shutil.which(name) \
            or (shutil.which(name, path=os.pathsep.join(map(str, after))) if after else None)
        if path:
            found[name] = path
        else:
            missing.append(name)
    if missing:
        known = {**DEBIAN_PACKAGES, **(packages or {})}
        wanted = [known.get(name, name) for name in missing]
        raise firmware_error(f"{', '.join(missing)} not found on PATH",
                             notes=[install_hint(wanted)], code="E0803")
    return found


def tool_environment() -> dict[str, str]:
    """The environment every tool runs in (C locale, no gcc colours)."""
    env = dict(os.environ)
    env["LC_ALL"] = "C"
    env.pop("GCC_COLORS", None)
    return env


def run_tool(argv: Sequence[str], timeout: float | None = None,
             cwd: str | os.PathLike[str] | None = None) -> subprocess.CompletedProcess[str]:
    """Run one tool, capturing its output as text; failing to start it, or it not
    finishing within `timeout` seconds, is a CompileError."""
    try:
        return subprocess.run(argv, check=False, capture_output=True, text=True, errors="replace",
                              timeout=timeout, cwd=cwd, env=tool_environment(),
                              stdin=subprocess.DEVNULL)
    except subprocess.TimeoutExpired:
        raise firmware_error(f"{os.path.basename(argv[0])} did not finish within "
                             f"{timeout:g} s and was stopped")
    except OSError as exc:
        raise firmware_error(f"cannot run {argv[0]}: {exc.strerror}")
