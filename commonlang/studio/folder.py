"""The folder the studio was started in: the only place it reads and writes.

A path from the page is a relative name of a `.commonlang` file (or, for a
scenario, a `.toml` file) inside that folder; anything else (absolute paths, `..`,
a symbolic link that leads outside, another extension) is refused with
FolderError before any file is opened. Saving goes through colc's emit step, so a
file is replaced atomically.
"""

from __future__ import annotations

from pathlib import Path, PurePosixPath

from commonlang.emit import write_files

SCRIPT_SUFFIX = ".commonlang"
SCENARIO_SUFFIX = ".toml"
# folders a listing does not walk into: outputs and tools' own
_SKIPPED = {"build", "node_modules", ".git", "__pycache__", ".venv", "venv"}
MAX_FILE_BYTES = 2_000_000


class FolderError(Exception):
    """A path the studio will not touch; the message says why."""


class Folder:
    def __init__(self, root) -> None:
        self.root = Path(root).resolve()

    def resolve(self, name: str, suffix: str = SCRIPT_SUFFIX) -> Path:
        """The file a relative name means, checked to lie inside the folder."""
        if not isinstance(name, str) or not name or "\0" in name or "\\" in name:
            raise FolderError("a file name is a non-empty relative path with '/'")
        pure = PurePosixPath(name)
        if pure.is_absolute() or ".." in pure.parts or name.startswith("~"):
            raise FolderError(f"'{name}' is outside the studio's folder {self.root}")
        if pure.suffix != suffix:
            raise FolderError(f"'{name}': the studio opens only {suffix} files")
        path = (self.root / pure).resolve()
        if path != self.root and self.root not in path.parents:
            raise FolderError(f"'{name}' leads outside the studio's folder {self.root}")
        return path

    def name_of(self, path: Path) -> str:
        return Path(path).resolve().relative_to(self.root).as_posix()

    def listing(self, suffix: str = SCRIPT_SUFFIX) -> list[str]:
        """The relative names of the folder's files with that suffix, sorted."""
        found = []
        for path in sorted(self.root.rglob(f"*{suffix}")):
            relative = path.relative_to(self.root)
            if any(part in _SKIPPED or part.startswith(".") for part in relative.parts[:-1]):
                continue
            try:
                self.resolve(relative.as_posix(), suffix)
            except FolderError:
                continue            # a link out of the folder
            if path.is_file():
                found.append(relative.as_posix())
        return found

    def read(self, name: str, suffix: str = SCRIPT_SUFFIX) -> str:
        path = self.resolve(name, suffix)
        if not path.is_file():
            raise FileNotFoundError(name)
        if path.stat().st_size > MAX_FILE_BYTES:
            raise FolderError(f"'{name}' is larger than {MAX_FILE_BYTES} bytes")
        return path.read_text(encoding="utf-8", errors="replace")

    def save(self, name: str, text: str) -> None:
        if not isinstance(text, str):
            raise FolderError("the text to save is not a string")
        if len(text.encode("utf-8")) > MAX_FILE_BYTES:
            raise FolderError(f"the text is larger than {MAX_FILE_BYTES} bytes")
        path = self.resolve(name)
        if not path.parent.is_dir():
            raise FolderError(f"the folder of '{name}' does not exist")
        write_files({path: text})
