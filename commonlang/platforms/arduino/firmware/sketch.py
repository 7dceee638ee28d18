"""A sketch folder as the Arduino tools define it: `X/X.ino`, any other .ino files
(joined after the main one, alphabetically), and .c/.cpp/.S files at the top and
below `src/`."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from commonlang.platform.errors import firmware_error

_OTHER_SOURCES = (".c", ".cpp", ".cc", ".cxx", ".S")


@dataclass(frozen=True)
class Sketch:
    """The files of one sketch folder."""

    folder: Path
    name: str
    inos: tuple[Path, ...]          # the main .ino first
    sources: tuple[Path, ...]       # the other translation units

    @property
    def main(self) -> Path:
        return self.inos[0]


def find_sketch(path: str | Path) -> Sketch:
    """The sketch in folder `path` (or whose main .ino is `path`)."""
    path = Path(path).expanduser().resolve()
    if path.suffix == ".ino" and path.is_file():
        path = path.parent
    if not path.is_dir():
        raise firmware_error(f"no sketch folder '{path}'")
    main = path / f"{path.name}.ino"
    if not main.is_file():
        raise firmware_error(f"'{path}' is not a sketch folder: it has no {main.name}",
                             notes=["a sketch is a folder X holding X.ino"], file=path)
    others = sorted(p for p in path.glob("*.ino") if p != main)
    sources = sorted(p for p in path.iterdir() if p.is_file() and p.suffix in _OTHER_SOURCES)
    src = path / "src"
    if src.is_dir():
        sources += sorted(p for p in src.rglob("*") if p.is_file() and p.suffix in _OTHER_SOURCES)
    return Sketch(path, path.name, (main, *others), tuple(sources))


def joined_inos(sketch: Sketch) -> str:
    """One translation unit of all .ino files; `#line` keeps every message pointing at
    its own file (and a generated sketch's own `#line`s still win inside it)."""
    parts = []
    for ino in sketch.inos:
        try:
            text = ino.read_text(encoding="utf-8", errors="replace")
        except OSError as exc:
            raise firmware_error(f"cannot read {ino}: {exc.strerror}", file=ino)
        quoted = str(ino).replace("\\", "\\\\").replace('"', '\\"')
        parts.append(f'#line 1 "{quoted}"\n{text}\n')
    return "".join(parts)
