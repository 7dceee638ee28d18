"""The studio's Build and Flash buttons: the code of `colc build` and `colc flash`,
run for the page (Simulate is simulation.py).

Build and flash run the command itself (its own argument parser and run function)
with a Console whose lines go to the page as they come, so the page shows what the
terminal would.
"""

from __future__ import annotations

import argparse
import importlib
from collections.abc import Callable

from commonlang.console import Console
from commonlang.exit_status import EXIT_OK, EXIT_USAGE, ending


class _Lines:
    """A text stream that hands each complete line to `emit(stream, line)`."""

    def __init__(self, emit, stream) -> None:
        self.emit, self.stream, self.pending = emit, stream, ""

    def write(self, text):
        self.pending += text
        while "\n" in self.pending:
            line, self.pending = self.pending.split("\n", 1)
            self.emit(self.stream, line)
        return len(text)

    def flush(self) -> None:
        if self.pending:
            self.emit(self.stream, self.pending)
            self.pending = ""

    def isatty(self) -> bool:
        return False


def run_command(argv: list[str], emit: Callable[[str, str], None]) -> int:
    """Run one colc command (`argv[0]` names its module in commonlang.cli) the way the
    `colc` entry point does; its output goes line by line to emit(stream, line).
    Returns the exit status."""
    out, err = _Lines(emit, "out"), _Lines(emit, "err")
    parser = argparse.ArgumentParser(prog="colc", exit_on_error=False)
    sub = parser.add_subparsers(dest="command")
    importlib.import_module(f"commonlang.cli.{argv[0]}").register(sub)
    try:
        args = parser.parse_args(argv)
    except (argparse.ArgumentError, SystemExit) as exc:
        emit("err", f"colc: error: {exc}")
        return EXIT_USAGE
    console = Console(out=out, err=err)
    console.colour = False
    try:
        status = int(args.func(args, console) or EXIT_OK)
    except Exception as exc:
        end = ending(exc)
        if end is None:
            raise
        console.ended(end, getattr(args, "failed_note", None))
        status = end.status
    out.flush()
    err.flush()
    return status
