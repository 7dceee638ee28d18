"""`colc docs [PAGE]`: where colc's documentation and examples are on this computer.

The wheel carries docs/ and examples/ inside the package (resources.py finds them,
or the checkout's folders in an editable install), so a newcomer who installed colc
with pip reads the same pages the repository has, offline. Without PAGE it lists
the pages with their titles; with PAGE (`getting-started`, `cli.md`) it prints that
page's path, for `less $(colc docs troubleshooting)`.
"""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

from commonlang.cli.main import UsageError

if TYPE_CHECKING:
    from pathlib import Path

    from commonlang.console import Console
    from commonlang.platform.options import Subcommands


def register(sub: Subcommands) -> None:
    p = sub.add_parser("docs", help="say where colc's documentation and examples are",
                       description="Print the folders holding colc's documentation and "
                                   "its examples, and every page with its title; with "
                                   "PAGE, only that page's path.")
    p.add_argument("page", nargs="?", metavar="PAGE",
                   help="a page's name, e.g. getting-started or troubleshooting.md")
    p.set_defaults(func=run_docs, failed_note=None)


def pages() -> dict[str, Path]:
    """{name without .md: path} of the installed documentation."""
    from commonlang.resources import data_dir

    return {path.stem: path for path in sorted(data_dir("docs").glob("*.md"))}


def _title(path) -> str:
    for line in path.read_text(encoding="utf-8").splitlines():
        if line.startswith("# "):
            return line[2:].strip()
    return ""


def run_docs(args: argparse.Namespace, console: Console) -> int:
    from commonlang.resources import data_dir

    found = pages()
    if args.page is not None:
        name = args.page.removesuffix(".md")
        if name not in found:
            import difflib

            close = difflib.get_close_matches(name, list(found), n=1)
            hint = f"; did you mean '{close[0]}'?" if close else \
                f" (pages: {', '.join(found)})"
            raise UsageError(f"no documentation page '{args.page}'{hint}")
        console.info(str(found[name]))
        return 0
    console.info(f"colc docs: {data_dir('docs')}")
    console.info(f"colc examples: {data_dir('examples')}")
    width = max(len(name) for name in found)
    for name, path in found.items():
        console.info(f"  {name:<{width}}  {_title(path)}")
    console.info("start with: colc docs getting-started")
    return 0
