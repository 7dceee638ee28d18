"""The packaged VS Code extension that ships inside colc (commonlang.vsix), built with
the real @vscode/vsce by tools/build_vsix.py from what `colc editor vscode` writes.

A .vsix is an Open Packaging Conventions zip: `extension.vsixmanifest` (the
identity, the VS Code engine, the assets), `[Content_Types].xml` (a MIME type per
file extension) and the extension's folder under `extension/`. Shipping it built
means VS Code installs it with `code --install-extension FILE`: no Node.js, no npm
on the user's machine.
"""

from __future__ import annotations

import shutil
from pathlib import Path

VSIX_PATH = Path(__file__).resolve().parent / "commonlang.vsix"
# the command-line launchers of VS Code and its open-source builds, in that order
CODE_COMMANDS = ("code", "codium", "code-insiders")


class VsixError(Exception):
    """The package or VS Code's command cannot be found."""


def shipped_vsix() -> Path:
    """The .vsix installed with colc."""
    if not VSIX_PATH.is_file():
        raise VsixError(f"the packaged extension is missing from this colc installation "
                        f"({VSIX_PATH}); write the folder with `colc editor vscode -o DIR` "
                        f"and package it with vsce")
    return VSIX_PATH


def install_command(code: str | None = None) -> list[str]:
    """The command that installs the shipped package into VS Code: `code` (a name on
    PATH or a path), else the first of CODE_COMMANDS on PATH."""
    vsix = shipped_vsix()
    candidates = [code] if code else list(CODE_COMMANDS)
    for name in candidates:
        found = shutil.which(name)
        if found:
            return [found, "--install-extension", str(vsix), "--force"]
    raise VsixError(f"VS Code's command line ({' or '.join(candidates)}) is not on PATH; "
                    f"install {vsix} from VS Code instead (Extensions view, '...' menu, "
                    f"Install from VSIX...), or name the command with --code")
