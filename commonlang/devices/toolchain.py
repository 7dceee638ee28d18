"""The external programs colc drives: finding them, naming the Debian package that
provides a missing one, running them, and identifying the compiler for the core cache.

Every tool runs with LC_ALL=C so that its messages are plain ASCII in one known wording
(gcc otherwise quotes with typographic quotes in a UTF-8 locale), which the message
parsers rely on.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
from dataclasses import dataclass

from commonlang.devices.errors import firmware_error

# Debian package of each tool, for the "install ..." hint.
DEBIAN_PACKAGES = {
    "avr-gcc": "gcc-avr", "avr-g++": "gcc-avr", "avr-gcc-ar": "gcc-avr",
    "avr-objcopy": "binutils-avr", "avr-size": "binutils-avr",
    "avrdude": "avrdude", "ssh": "openssh-client", "scp": "openssh-client",
}


def install_hint(packages) -> str:
    """The note telling which Debian packages to install."""
    packages = sorted(set(packages))
    plural = "s" if len(packages) > 1 else ""
    return (f"install the Debian package{plural} {', '.join(packages)} "
            f"(apt-get install {' '.join(packages)})")


def find_tools(*names) -> dict[str, str]:
    """Absolute paths of `names` on PATH; one CompileError naming every missing one."""
    found, missing = {}, []
    for name in names:
        path = shutil.which(name)
        if path:
            found[name] = path
        else:
            missing.append(name)
    if missing:
        packages = [DEBIAN_PACKAGES.get(name, name) for name in missing]
        raise firmware_error(f"{', '.join(missing)} not found on PATH",
                             notes=[install_hint(packages)], code="E0803")
    return found


def tool_environment() -> dict[str, str]:
    """The environment every tool runs in (C locale, no gcc colours)."""
    env = dict(os.environ)
    env["LC_ALL"] = "C"
    env.pop("GCC_COLORS", None)
    return env


def run_tool(argv, timeout=None, cwd=None) -> subprocess.CompletedProcess:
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


@dataclass(frozen=True)
class AvrToolchain:
    """The avr-gcc tools of one installation, and a fingerprint of its compiler."""

    gcc: str
    gxx: str
    ar: str
    objcopy: str
    size: str
    identity: str        # changes whenever the compiler is replaced or upgraded
    major_version: int


def _fingerprint(path: str) -> str:
    real = os.path.realpath(path)
    stat = os.stat(real)
    return f"{real}:{stat.st_size}:{stat.st_mtime_ns}"


def avr_toolchain() -> AvrToolchain:
    """Find avr-gcc and friends; a CompileError saying what to install if any is missing."""
    tools = find_tools("avr-gcc", "avr-g++", "avr-gcc-ar", "avr-objcopy", "avr-size")
    version = run_tool([tools["avr-gcc"], "--version"], timeout=30)
    dumped = run_tool([tools["avr-gcc"], "-dumpversion"], timeout=30).stdout.strip()
    try:
        major = int(dumped.split(".")[0])
    except ValueError:
        major = 0
    digest = hashlib.sha256()
    # The version text alone misses a rebuilt package of the same version; the size
    # and time of the installed driver binaries catch that.
    for part in (version.stdout, _fingerprint(tools["avr-gcc"]),
                 _fingerprint(tools["avr-g++"])):
        digest.update(part.encode() + b"\0")
    return AvrToolchain(gcc=tools["avr-gcc"], gxx=tools["avr-g++"], ar=tools["avr-gcc-ar"],
                        objcopy=tools["avr-objcopy"], size=tools["avr-size"],
                        identity=digest.hexdigest(), major_version=major)
