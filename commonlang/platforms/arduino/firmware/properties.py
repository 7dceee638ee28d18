"""Arduino property files (boards.txt, platform.txt): reading them and expanding `{key}`.

The format is one `key=value` per line, `#` comments, no quoting; values may refer to
other keys as `{key}`. Both files of an Arduino platform use it, and a board profile is
the subset of boards.txt keys under one board id, with one option of each menu merged in.
"""

from __future__ import annotations

import re
from pathlib import Path

from commonlang.platform.errors import firmware_error

_REFERENCE = re.compile(r"\{([A-Za-z0-9_.\-]+)\}")


def read_properties(path: str | Path) -> dict[str, str]:
    """Read a properties file into a dict; an unreadable file is a CompileError."""
    try:
        with open(path, encoding="utf-8", errors="replace") as handle:
            text = handle.read()
    except OSError as exc:
        raise firmware_error(f"cannot read {path}: {exc.strerror}")
    return parse_properties(text)


def parse_properties(text: str) -> dict[str, str]:
    """Parse `key=value` lines; later keys win, as in the Arduino tools."""
    result = {}
    for raw in text.splitlines():
        line = raw.strip()
        if not line or line.startswith("#") or "=" not in line:
            continue
        key, value = line.split("=", 1)
        result[key.strip()] = value.strip()
    return result


def subtree(properties: dict[str, str], prefix: str) -> dict[str, str]:
    """The keys below `prefix.` with that prefix removed (e.g. one board of boards.txt)."""
    head = prefix + "."
    return {key[len(head):]: value for key, value in properties.items()
            if key.startswith(head)}


def expand(value: str, properties: dict[str, str], depth: int = 0) -> str:
    """Replace `{key}` by its value, recursively; unknown keys become empty, as in
    arduino-cli (platform.txt refers to keys that only some tools define)."""
    if depth > 10:
        return value

    def replace(match):
        return expand(properties.get(match.group(1), ""), properties, depth + 1)

    return _REFERENCE.sub(replace, value)
