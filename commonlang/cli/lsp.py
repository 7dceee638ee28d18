"""`colc lsp`: the CommonLang language server on stdio (for VS Code and other editors)."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from commonlang.console import Console
    from commonlang.platform.options import Subcommands


def register(sub: Subcommands) -> None:
    p = sub.add_parser("lsp", help="run the language server on stdin/stdout",
                       description="Serve the Language Server Protocol on stdin/stdout "
                                   "for .commonlang files: diagnostics as you type, quick "
                                   "fixes, hovers, completion, signature help, "
                                   "go-to-definition, references, rename, formatting, "
                                   "folding, semantic tokens and the outline "
                                   "(docs/editor.md).")
    p.add_argument("--config-path", action="append", default=[], metavar="DIR",
                   help="also look for robot kind/configuration XML files in DIR (after "
                        "the script's folder; may be repeated)")
    # vscode-languageclient appends --stdio for its stdio transport; stdio is the
    # only transport, so the flag is accepted and changes nothing
    p.add_argument("--stdio", action="store_true", help=argparse.SUPPRESS)
    p.set_defaults(func=run_lsp)


def run_lsp(args: argparse.Namespace, console: Console) -> int:
    from commonlang.editor.language_server import serve

    # console stays unused: stdout carries the protocol
    serve(config_paths=args.config_path)
    return 0
