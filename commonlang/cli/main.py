"""The `colc` command line: parses arguments, runs the pipeline, prints, exits.

Only this module prints diagnostics and picks exit codes (0 = done, 1 = errors in
the input, 2 = wrong usage); every other module raises or returns diagnostics.
Each subcommand lives in its own module of this package with a `register(sub)`
function, so adding a command never touches the others.
"""

from __future__ import annotations

import argparse
import os
import sys

from commonlang import __version__
from commonlang.diagnostics import CompileError, Severity, render, use_colour
# wrong usage, raised by commands here and by platforms' commands and deployers
from commonlang.platform.errors import UsageError

EXIT_OK, EXIT_INPUT, EXIT_USAGE = 0, 1, 2


class Console:
    """Where the CLI writes: diagnostics to stderr with source lines, info to stdout."""

    def __init__(self, verbose=False, out=None, err=None):
        self.verbose = verbose
        self.out = out or sys.stdout
        self.err = err or sys.stderr
        self.colour = use_colour(self.err)
        self._lines_cache = {}

    def _lines(self, path):
        if path not in self._lines_cache:
            try:
                with open(path, encoding="utf-8", errors="replace") as handle:
                    self._lines_cache[path] = handle.read().split("\n")
            except OSError:
                self._lines_cache[path] = None
        return self._lines_cache[path]

    def diagnostics(self, diagnostics, failed_note="nothing was written"):
        for diag in diagnostics:
            lines = self._lines(diag.file) if diag.file and diag.line else None
            print(render(diag, lines, self.colour), file=self.err)
        errors = sum(1 for d in diagnostics if d.severity is Severity.ERROR)
        warnings = sum(1 for d in diagnostics if d.severity is Severity.WARNING)
        if errors:
            summary = f"{errors} error{'s' if errors != 1 else ''}"
            if warnings:
                summary += f" and {warnings} warning{'s' if warnings != 1 else ''}"
            print(f"colc: {summary}" + (f"; {failed_note}" if failed_note else ""),
                  file=self.err)

    def info(self, text):
        print(text, file=self.out)

    def detail(self, text):
        """Printed only with -v."""
        if self.verbose:
            print(text, file=self.err)


# The core's commands and the module of each. A command given on the command line
# needs only its own module's parser, so a start imports just that one; --help, no
# command or any other word (a plug-in's, a typo) reads them all.
_CORE_COMMANDS = {"build": "build", "check": "build", "flash": "flash", "sim": "sim",
                  "robots": "robots", "doc": "doc", "editor": "editor", "lsp": "lsp",
                  "migrate": "migrate", "fmt": "fmt", "new": "new", "fleet": "fleet",
                  "plan": "plan"}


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

    from commonlang import plugins

    words = [a for a in (sys.argv[1:] if argv is None else argv) if not a.startswith("-")]
    if words and words[0] in _CORE_COMMANDS:
        return [importlib.import_module(f"commonlang.cli.{_CORE_COMMANDS[words[0]]}")]
    names = list(dict.fromkeys(_CORE_COMMANDS.values()))
    modules = [importlib.import_module(f"commonlang.cli.{name}") for name in names]
    for entry_point in plugins.registered(plugins.COMMANDS):
        try:
            modules.append(entry_point.load())
        except Exception as exc:  # noqa: BLE001 -- an outside package's import failed
            print(f"colc: warning: the commands of {entry_point.value} "
                  f"({plugins.distribution_of(entry_point)}) cannot be loaded: "
                  f"{type(exc).__name__}: {exc}", file=sys.stderr)
    return modules


def _mistyped_command(parser, argv):
    """`colc biuld`: the message with the command meant, or None."""
    import difflib

    words = [a for a in argv if not a.startswith("-")]
    if not words or any(a in ("-h", "--help", "--version") for a in argv[:1]):
        return None
    commands = next(a.choices for a in parser._actions
                    if isinstance(a, argparse._SubParsersAction))
    word = words[0]
    if word in commands or argv.index(word) != 0:
        return None
    close = difflib.get_close_matches(word, list(commands), n=1, cutoff=0.6)
    hint = f"; did you mean '{close[0]}'?" if close else \
        f" (commands: {', '.join(sorted(commands))})"
    return f"unknown command '{word}'{hint}"


def main(argv=None) -> int:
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
    console = Console(verbose=getattr(args, "verbose", False))
    try:
        return int(args.func(args, console) or EXIT_OK)
    except UsageError as exc:   # a deployer's DeployUsageError too
        print(f"colc: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except CompileError as exc:
        # a command that writes files says so on failure; flash, sim... do not
        console.diagnostics(exc.diagnostics, getattr(args, "failed_note", None))
        return EXIT_INPUT
    except BrokenPipeError:
        # the reader went away (colc robots | head): stop quietly, as other tools do
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_INPUT
    except KeyboardInterrupt:
        print("colc: interrupted", file=sys.stderr)
        return 130
