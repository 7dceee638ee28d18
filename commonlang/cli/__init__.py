"""The `colc` command line: one module per command, each with `register(sub)`;
main.py parses, dispatches and is the only place that prints."""

from commonlang.cli.main import Console, UsageError, main

__all__ = ["Console", "UsageError", "main"]
