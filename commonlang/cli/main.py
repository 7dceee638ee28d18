"""The `colc` command line: parses arguments, runs the pipeline, prints, exits.

Only the command line (and the studio, for the page) prints diagnostics; every
other module raises or returns them. The exit status a failure gives (0 = done,
1 = errors in the input, 2 = wrong usage) is exit_status.ending's, the one policy
the studio follows too.
Each subcommand lives in its own module of this package with a `register(sub)`
function, so adding a command never touches the others.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence

from commonlang import __version__
from commonlang.console import Console
from commonlang.exit_status import EXIT_OK, EXIT_USAGE, UsageError, ending

__all__ = ["Console", "UsageError", "main"]


# The core's commands and the module of each. A command given on the command line
# needs only its own module's parser, so a start imports just that one; `--version`
# and a bare `colc` none; --help, or any other word (a plug-in's, a typo) reads them
# all.
_CORE_COMMANDS = {"build": "build", "check": "build", "flash": "flash", "sim": "sim",
                  "robots": "robots", "doc": "doc", "editor": "editor", "lsp": "lsp",
                  "migrate": "migrate", "fmt": "fmt", "new": "new", "fleet": "fleet",
                  "plan": "plan", "explain": "explain", "sweep": "sweep",
                  "docs": "docs", "goal": "goal"}


def _parser(argv=None):
    parser = argparse.ArgumentParser(
        prog="colc",
        description="colc — compile a CommonLang (.commonlang) script into the native "
                    "program of every robot it targets.")
    parser.add_argument("--version", action="version", version=f"colc {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for module in _command_modules(argv):
        module.register(sub)
    return parser


def _command_modules(argv=None):
    """The core's commands, then those installed packages add under the entry-point
    group `colc.commands` (each a module with `register(sub)`; the Arduino
    platform's `ports`, `boards`, `monitor` and `bridge`, and `studio`, register
    that way). Only the
    named command's module when argv names a core command."""
    import importlib

    given = list(sys.argv[1:] if argv is None else argv)
    words = [a for a in given if not a.startswith("-")]
    if words and words[0] in _CORE_COMMANDS:
        return [importlib.import_module(f"commonlang.cli.{_CORE_COMMANDS[words[0]]}")]
    if not words and not any(a in ("-h", "--help") or ("--help".startswith(a) and
                             len(a) > 2) for a in given):
        return []       # --version, or no command: argparse needs no command's parser
    from commonlang import plugins

    names = list(dict.fromkeys(_CORE_COMMANDS.values()))
    modules = [importlib.import_module(f"commonlang.cli.{name}") for name in names]
    for entry_point in plugins.registered(plugins.COMMANDS):
        try:
            modules.append(entry_point.load())
        except Exception as exc:
            print(f"colc: warning: the commands of {entry_point.value} "
                  f"({plugins.distribution_of(entry_point)}) cannot be loaded: "
                  f"{type(exc).__name__}: {exc}", file=sys.stderr)
    return modules


def _mistyped_command(parser, argv):
    """`colc biuld`: the message with the command meant, or None."""
    words = [a for a in argv if not a.startswith("-")]
    if not words or any(a in ("-h", "--help", "--version") for a in argv[:1]):
        return None
    commands = next(a.choices for a in parser._actions
                    if isinstance(a, argparse._SubParsersAction))
    word = words[0]
    if word in commands or argv.index(word) != 0:
        return None
    import difflib

    close = difflib.get_close_matches(word, list(commands), n=1, cutoff=0.6)
    hint = f"; did you mean '{close[0]}'?" if close else \
        f" (commands: {', '.join(sorted(commands))})"
    return f"unknown command '{word}'{hint}"


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the `colc` console script; returns the exit status."""
    parser = _parser(argv)
    mistyped = _mistyped_command(parser, sys.argv[1:] if argv is None else list(argv))
    if mistyped:
        print(f"colc: error: {mistyped}", file=sys.stderr)
        return EXIT_USAGE
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse exits 2 on bad usage, 0 on --help
        return int(exc.code or 0)
    except UsageError as exc:  # a value an option's own action refuses (a duration)
        print(f"colc: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    console = Console(verbose=getattr(args, "verbose", False))
    try:
        return int(args.func(args, console) or EXIT_OK)
    except BaseException as exc:
        if isinstance(exc, ModuleNotFoundError):
            # an optional dependency imported without a require() first: the one
            # line naming its extra, as require() would have said
            from commonlang.platform.extras import missing_extra

            exc = missing_extra(exc, f"colc {args.command}") or exc
        end = ending(exc)
        if end is None:
            raise
        if isinstance(exc, BrokenPipeError):
            # nothing more can be written to the pipe; flushing at exit must not fail
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        # a command that writes files says so on failure; flash, sim... do not
        console.ended(end, getattr(args, "failed_note", None))
        return end.status
