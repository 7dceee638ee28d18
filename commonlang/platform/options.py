"""The command-line options every colc command spells the same way, for colc's own
commands and a platform's alike (docs/cli.md; tests/test_cli_conventions.py holds
every subcommand's parser to them): durations with a unit, the serial port and its
speed, and the old spellings kept for one release with a warning.
"""

from __future__ import annotations

import argparse
import re
import sys
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, TypeAlias

from commonlang.platform.errors import UsageError

if TYPE_CHECKING:
    # what a command's run(args, console) writes through (re-exported for the
    # platforms' commands, which import only the SDK)
    from commonlang.console import CommandConsole as CommandConsole

# what a command module's register(sub) is handed: the `colc` parser's table of
# subcommands, to add its own parser to with sub.add_parser(...)
Subcommands: TypeAlias = "argparse._SubParsersAction[argparse.ArgumentParser]"

# the shipped robot configurations' SERIAL_BAUD (platforms/arduino/robots/
# ShieldBot1.xml): what `colc monitor` and `colc bridge` must speak to talk to them
DEFAULT_BAUD = 115200
DURATION_UNITS_MS = {"ms": 1.0, "s": 1000.0, "min": 60_000.0}
_DURATION = re.compile(r"^\s*(\d+(?:\.\d*)?|\.\d+)\s*(ms|s|min)?\s*$")


def warn_deprecated(old: str, new: str) -> None:
    """The one-line warning an old spelling gets for the release it still works."""
    print(f"colc: warning: {old} is deprecated and will be removed in the next release; "
          f"write {new}", file=sys.stderr)


def parse_duration(option: str, text: str, legacy_unit: str | None = None,
                   warn: bool = True) -> float:
    """Milliseconds from a duration with its unit ('500ms', '10s', '2min'); a
    UsageError naming `option` otherwise. A bare number is refused with the hint,
    since it meant milliseconds to one command and seconds to another; where an
    option took bare numbers before, `legacy_unit` keeps them working (in that unit,
    0 included) for one release, with a warning."""
    match = _DURATION.match(text)
    if not match:
        raise UsageError(f"{option}: '{text}' is not a time: write a number with its "
                         f"unit, e.g. 500ms, 10s or 2min")
    number, unit = match.group(1), match.group(2)
    if unit is None and legacy_unit is not None:
        if warn:
            warn_deprecated(f"{option} {text} (a number without a unit)",
                            f"{option} {number}{legacy_unit}")
        return float(number) * DURATION_UNITS_MS[legacy_unit]
    if float(number) <= 0:
        raise UsageError(f"{option}: a duration must be longer than 0 ms")
    if unit is None:
        raise UsageError(f"{option}: '{text}' has no unit: write {number}ms, {number}s "
                         f"or {number}min")
    return float(number) * DURATION_UNITS_MS[unit]


class DurationAction(argparse.Action):
    """Stores a duration option's value in milliseconds (parse_duration); a refused
    value is a UsageError, which `colc` prints as `colc: error: --duration: ...`."""

    def __init__(self, option_strings: Sequence[str], dest: str,
                 legacy_unit: str | None = None, new: str | None = None,
                 **kwargs: Any) -> None:
        self.legacy_unit, self.new = legacy_unit, new
        super().__init__(option_strings, dest, **kwargs)

    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace,
                 values: str | Sequence[Any] | None, option_string: str | None = None) -> None:
        option = option_string or "/".join(self.option_strings)
        assert isinstance(values, str)   # nargs is never set: one word
        if self.new:                     # an old spelling of the option
            warn_deprecated(option, self.new)
        # (an old spelling warns once, not again for its unit-less number)
        setattr(namespace, self.dest, parse_duration(option, values,
                                                     self.legacy_unit, warn=not self.new))


class DeprecatedAlias(argparse.Action):
    """An option's old spelling: works as the new one, with a warning, for one
    release. Hidden from --help (docs/cli.md lists the old spellings)."""

    def __init__(self, option_strings: Sequence[str], dest: str, new: str = "",
                 **kwargs: Any) -> None:
        self.new = new
        super().__init__(option_strings, dest, **kwargs)

    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace,
                 values: str | Sequence[Any] | None, option_string: str | None = None) -> None:
        warn_deprecated(option_string or "/".join(self.option_strings), self.new)
        setattr(namespace, self.dest, values)


def add_duration_option(parser: argparse.ArgumentParser,
                        what: str = "stop after TIME", default: str = "run until Ctrl-C",
                        legacy_unit: str | None = None, old_seconds: bool = False) -> None:
    """--duration TIME, in milliseconds in args.duration (None when not given);
    `old_seconds` also takes the old `--seconds S` for one release."""
    parser.add_argument("--duration", metavar="TIME", action=DurationAction,
                        legacy_unit=legacy_unit,
                        help=f"{what}, e.g. 500ms, 10s or 2min (default: {default})")
    if old_seconds:
        parser.add_argument("--seconds", dest="duration", action=DurationAction,
                            legacy_unit="s", new="--duration TIME (e.g. --duration 10s)",
                            help=argparse.SUPPRESS)


def add_port_option(parser: argparse.ArgumentParser) -> None:
    """-p/--port: the serial port of a board, as arduino-cli spells it."""
    parser.add_argument("-p", "--port", default="auto",
                        help="the serial port of the board, or auto: the one connected "
                             "Arduino-like port (default: auto)")


def add_baud_option(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--baud", type=int, default=DEFAULT_BAUD, metavar="N",
                        help=f"serial speed in baud (default: {DEFAULT_BAUD}, the shipped "
                             f"robots' SERIAL_BAUD)")
