"""`colc editor vscode -o DIR`, `colc editor vscode --install` and `colc editor
textmate -o FILE`: editor support files, and the packaged VS Code extension."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING

from commonlang.cli.main import UsageError
from commonlang.emit import write_files

if TYPE_CHECKING:
    from commonlang.console import Console
    from commonlang.platform.options import Subcommands


def register(sub: Subcommands) -> None:
    p = sub.add_parser("editor", help="write editor support (VS Code extension, TextMate "
                                      "grammar)",
                       description="Write editor support generated from colc's own "
                                   "grammar: a VS Code extension folder or a TextMate "
                                   "grammar.")
    kinds = p.add_subparsers(dest="editor", metavar="WHAT")
    kinds.required = True
    v = kinds.add_parser("vscode", help="a complete VS Code extension folder",
                         description="Write a VS Code extension folder: language, grammar, "
                                     "snippets, and a client that starts `colc lsp`.")
    v.add_argument("-o", "--output", default="commonlang-vscode", metavar="DIR",
                   help="the extension folder (default: ./commonlang-vscode)")
    v.add_argument("--install", action="store_true",
                   help="install the packaged extension that comes with colc into VS Code "
                        "(code --install-extension; no Node.js needed) instead of writing "
                        "the folder")
    v.add_argument("--code", metavar="COMMAND",
                   help="with --install: VS Code's command (default: code, codium or "
                        "code-insiders, the first on PATH)")
    v.set_defaults(func=run_vscode)
    t = kinds.add_parser("textmate", help="the TextMate grammar (.tmLanguage.json)",
                         description="Write the TextMate grammar of CommonLang as JSON.")
    t.add_argument("-o", "--output", default="commonlang.tmLanguage.json", metavar="FILE",
                   help="the grammar file (default: ./commonlang.tmLanguage.json)")
    t.set_defaults(func=run_textmate)


def run_vscode(args: argparse.Namespace, console: Console) -> int:
    from commonlang.editor.vscode import extension_files

    if args.install:
        return _install(args, console)
    if args.code:
        raise UsageError("--code names VS Code's command for --install")

    folder = Path(args.output)
    if folder.exists() and not folder.is_dir():
        raise UsageError(f"'{folder}' exists and is not a folder")
    files = extension_files()
    write_files({folder / rel: text for rel, text in files.items()})
    console.info(f"colc: wrote the VS Code extension to {folder}/ ({len(files)} files)")
    console.info(f"colc: next: cd {folder} && npm install && npx vsce package, then "
                 "install the .vsix (code --install-extension commonlang-*.vsix); or "
                 "install the package colc comes with: colc editor vscode --install")
    return 0


def _install(args, console) -> int:
    """`code --install-extension` with the .vsix installed with colc."""
    import subprocess

    from commonlang.editor.vsix import VsixError, install_command

    try:
        command = install_command(args.code)
    except VsixError as exc:
        raise UsageError(str(exc)) from None
    console.info(f"colc: {' '.join(command)}")
    done = subprocess.run(command, check=False)
    if done.returncode != 0:
        import sys

        print(f"colc: error: {command[0]} --install-extension failed (exit status "
              f"{done.returncode})", file=sys.stderr)
        return 1
    console.info("colc: installed the CommonLang extension; reload VS Code's window")
    return 0


def run_textmate(args: argparse.Namespace, console: Console) -> int:
    from commonlang.editor.textmate import grammar_json

    path = Path(args.output)
    if path.is_dir():
        raise UsageError(f"'{path}' is a folder; give the grammar file's name")
    write_files({path: grammar_json()})
    console.info(f"colc: wrote {path}")
    return 0
