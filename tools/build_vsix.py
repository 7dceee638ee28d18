"""Build the VS Code extension package that ships inside colc
(commonlang/editor/commonlang.vsix), with the real `@vscode/vsce`.

    python tools/build_vsix.py

Copies editors/vscode/ (what `colc editor vscode` writes, kept equal to it by
tests/editor/test_vscode_package.py) to a scratch folder, runs `npm ci` and `vsce
package` there (vsce's prepublish step bundles the language client with esbuild),
and puts the package into the colc package, so that `colc editor vscode --install`
and `code --install-extension` need no Node.js on the user's machine. Run it after
changing the extension; the same test fails while the shipped package is stale.
Needs Node.js 20 and npm (and the npm registry) here, never on a user's machine.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
FOLDER = ROOT / "editors" / "vscode"
SHIPPED = ROOT / "commonlang" / "editor" / "commonlang.vsix"


def build(destination: Path = SHIPPED) -> Path:
    """Package a clean copy of editors/vscode/ into `destination`."""
    npm = shutil.which("npm")
    if npm is None:
        raise SystemExit("build_vsix: npm is needed to build the package (Node.js 20)")
    with tempfile.TemporaryDirectory() as scratch:
        copy = Path(scratch) / "vscode"
        shutil.copytree(FOLDER, copy, ignore=shutil.ignore_patterns(
            "node_modules", "dist", "*.vsix"))
        for command in (["ci", "--no-audit", "--no-fund"],
                        ["exec", "--", "vsce", "package", "--allow-missing-repository",
                         "-o", str(copy / "commonlang.vsix")]):
            done = subprocess.run([npm, *command], cwd=copy, capture_output=True, text=True)
            if done.returncode != 0:
                raise SystemExit(f"build_vsix: npm {' '.join(command)} failed:\n"
                                 f"{done.stdout}{done.stderr}")
        shutil.copy(copy / "commonlang.vsix", destination)
    return destination


if __name__ == "__main__":
    print(f"build_vsix: wrote {build(Path(sys.argv[1]) if len(sys.argv) > 1 else SHIPPED)}")
