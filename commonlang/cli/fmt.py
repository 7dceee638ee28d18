"""`colc fmt`: format CommonLang files in place, or check that they are formatted."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING

from commonlang.diagnostics import CompileError, Diagnostic, Severity

if TYPE_CHECKING:
    from commonlang.console import Console
    from commonlang.platform.options import Subcommands


def register(sub: Subcommands) -> None:
    p = sub.add_parser("fmt", help="format .commonlang files (in place, or --check)",
                       description="Format CommonLang files: one statement per line, "
                                   "indentation by block, spaces around operators; "
                                   "comments stay. A file that does not parse is left "
                                   "as it is and its error shown.")
    p.add_argument("files", nargs="+", metavar="FILE", help=".commonlang files")
    p.add_argument("--check", action="store_true",
                   help="change nothing; list the files that would change and exit 1 "
                        "when there is one")
    p.add_argument("--indent", type=int, default=4, metavar="N",
                   help="spaces per level (default 4)")
    p.set_defaults(func=run_fmt, failed_note="no file was changed")


def run_fmt(args: argparse.Namespace, console: Console) -> int:
    from commonlang.emit import write_files
    from commonlang.frontend.formatter import FormatError, format_text
    from commonlang.frontend.source import read_source

    changed, problems = {}, []
    for name in args.files:
        try:
            source = read_source(name, "CommonLang file")
            formatted = format_text(source.text, name, " " * args.indent)
        except CompileError as exc:
            problems += exc.diagnostics
            continue
        except FormatError as exc:
            problems += exc.diagnostics or [Diagnostic(Severity.ERROR, str(exc), name,
                                                       code="E0113")]
            continue
        with open(name, encoding="utf-8", newline="") as handle:
            if handle.read() != formatted:
                changed[Path(name)] = formatted
    if problems:
        raise CompileError(problems)
    if args.check:
        for path in changed:
            console.info(f"would reformat {path}")
        if changed:
            console.info(f"colc: {len(changed)} of {len(args.files)} file"
                         f"{'s' if len(args.files) != 1 else ''} would be reformatted")
        return 1 if changed else 0
    # every file is checked before any is written, and each is replaced atomically
    write_files(changed)
    for path in changed:
        console.info(f"formatted {path}")
    return 0
