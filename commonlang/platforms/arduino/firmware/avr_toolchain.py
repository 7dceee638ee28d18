"""avr-gcc and its tools: finding one installation and a fingerprint of its compiler
for the core cache (core_cache.py)."""

from __future__ import annotations

import hashlib
import os
from dataclasses import dataclass
from pathlib import Path

from commonlang.platform.toolchain import find_tools, run_tool

# Debian package of each tool, for the "install ..." hint
AVR_PACKAGES = {"avr-gcc": "gcc-avr", "avr-g++": "gcc-avr", "avr-gcc-ar": "gcc-avr",
                "avr-objcopy": "binutils-avr", "avr-size": "binutils-avr",
                "avrdude": "avrdude"}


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


def avr_toolchain(platform: Path | None = None) -> AvrToolchain:
    """Find avr-gcc and friends (first those installed with the core `platform` by an
    Arduino IDE or arduino-cli, then on PATH, then in any Arduino data folder:
    arduino_tools.py); a CompileError saying what to install if any is missing."""
    from commonlang.platforms.arduino.firmware.arduino_tools import tool_dirs

    first, after = tool_dirs("avr-gcc", platform)
    tools = find_tools("avr-gcc", "avr-g++", "avr-gcc-ar", "avr-objcopy", "avr-size",
                       packages=AVR_PACKAGES, first=first, after=after)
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
