"""Where a micro:bit is: plugged in by USB, it shows a drive called MICROBIT (its
interface chip's, with DETAILS.TXT on it); a .hex copied there is flashed. Found
from the mounted file systems (Linux: /proc/mounts; macOS: /Volumes)."""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path

LABEL = "MICROBIT"
MARK = "DETAILS.TXT"


def mounted() -> list:
    """Every mount point of this machine (Linux, else macOS's volumes)."""
    mounts = Path("/proc/mounts")
    if mounts.is_file():
        points = []
        for line in mounts.read_text(encoding="utf-8", errors="replace").splitlines():
            fields = line.split()
            if len(fields) > 1:
                points.append(Path(fields[1].replace("\\040", " ")))
        return points
    volumes = Path("/Volumes")
    return sorted(volumes.iterdir()) if volumes.is_dir() else []


def microbit_drives(points: Iterable[Path] | None = None) -> list[Path]:
    """The mounted micro:bit drives: named MICROBIT, with DETAILS.TXT on them."""
    return [p for p in (mounted() if points is None else points)
            if p.name.upper() == LABEL and (p / MARK).is_file()]


def writable(folder: Path) -> bool:
    return os.access(folder, os.W_OK)
