"""Emit: the only stage that writes files. All or nothing, each file atomically.

Every file is first written to a temporary name next to its destination; only
when all were written are they renamed into place (os.replace is atomic), so a
failure leaves no half-written file and nothing that existed before is lost.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Collection, Mapping
from pathlib import Path

from commonlang.diagnostics import CompileError, Diagnostic, Severity


def _fail(path: Path, exc: OSError) -> CompileError:
    reason = exc.strerror or str(exc)
    return CompileError([Diagnostic(Severity.ERROR, f"cannot write output '{path}': {reason}",
                                    str(path), code="E0006")])


def write_files(files: Mapping[Path, str],
                executable: Collection[Path] = ()) -> None:
    """Write {Path: text}; paths in `executable` get mode 0755."""
    staged = []
    try:
        for path, text in files.items():
            path = Path(path)
            try:
                path.parent.mkdir(parents=True, exist_ok=True)
                fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp",
                                           dir=path.parent)
            except OSError as exc:
                raise _fail(path, exc)
            staged.append((tmp, path))
            try:
                with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as handle:
                    handle.write(text)
                os.chmod(tmp, 0o755 if path in executable else 0o644)
            except OSError as exc:
                raise _fail(path, exc)
            if path.is_dir():
                raise CompileError([Diagnostic(
                    Severity.ERROR, f"cannot write output '{path}': it is a directory",
                    str(path), code="E0006")])
        for tmp, path in staged:
            try:
                os.replace(tmp, path)
            except OSError as exc:
                raise _fail(path, exc)
        staged = []
    finally:
        for tmp, _ in staged:
            try:
                os.unlink(tmp)
            except OSError:
                pass
