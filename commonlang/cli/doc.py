"""`colc doc -o site/`: a static HTML reference of every installed robot library.

The robots are those `colc robots` lists (robots/catalog.py); robots/doc.py renders
the pages and this command writes them through emit.write_files: atomically, and
nothing at all when a robot file has an error or two installed libraries define
one name. Open site/index.html in a browser; no server is needed.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING

from commonlang.cli.main import UsageError
from commonlang.diagnostics import CompileError

if TYPE_CHECKING:
    from commonlang.console import Console
    from commonlang.platform.options import Subcommands


def register(sub: Subcommands) -> None:
    p = sub.add_parser("doc", help="write an HTML reference of the installed robot libraries",
                       description="Write a static, searchable HTML reference of every "
                                   "installed robot kind and configuration: metamethods "
                                   "with signatures, docs and native bodies, parameters, "
                                   "pins and ports, which robot implements what.")
    p.add_argument("-o", "--output", default="site", metavar="DIR",
                   help="the folder to write (default: ./site)")
    p.add_argument("--config-path", action="append", default=[], metavar="DIR",
                   help="also document the robot files in DIR (may be repeated)")
    p.set_defaults(func=run_doc, failed_note="nothing was written")


def run_doc(args: argparse.Namespace, console: Console) -> int:
    from commonlang.emit import write_files
    from commonlang.robots.catalog import read_catalog
    from commonlang.robots.doc import site
    from commonlang.robots.files import search_path

    folder = Path(args.output)
    if folder.exists() and not folder.is_dir():
        raise UsageError(f"'{folder}' exists and is not a folder")
    catalog = read_catalog(search_path(None, args.config_path))
    if catalog.errors:
        raise CompileError(catalog.diagnostics)
    console.diagnostics(catalog.diagnostics, failed_note=None)
    pages = site(catalog)
    write_files({folder / name: text for name, text in pages.items()})
    console.info(f"colc: wrote {len(pages)} pages to {folder}/ ({len(catalog.kinds)} robot "
                 f"kinds, {len(catalog.configurations)} configurations); open "
                 f"{folder / 'index.html'}")
    return 0
