"""`colc explain [CODE]`: what a diagnostic code means, with an example of the
mistake and its mend (as `rustc --explain` does); no code lists them all."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from commonlang.console import Console
    from commonlang.platform.options import Subcommands


def register(sub: Subcommands) -> None:
    p = sub.add_parser("explain", help="explain a diagnostic code (E0201), or list them",
                       description="Print the explanation of a diagnostic code, the "
                                   "E0201 of `error[E0201]: unknown variable 'cnt'`, "
                                   "with an example of the mistake and its mend. "
                                   "Without a code, list every code with its title.")
    p.add_argument("code", nargs="?", metavar="CODE", help="a code such as E0201")
    p.set_defaults(func=run_explain)


def run_explain(args: argparse.Namespace, console: Console) -> int:
    from commonlang import diagnostic_codes
    from commonlang.cli.main import UsageError

    if args.code is None:
        for code in diagnostic_codes.codes():
            console.info(f"{code}  {diagnostic_codes.title(code)}")
        return 0
    try:
        found = diagnostic_codes.explanation(args.code)
    except diagnostic_codes.UnknownCode as exc:
        raise UsageError(str(exc)) from None
    console.info(found.text.rstrip("\n"))
    return 0
