"""The Deployer protocol: how a written program gets onto its robot.

A deployer is registered under the entry-point group `colc.deployers`; a target's
target.toml names it (`deployer = "avrdude"`). `colc build --compile` and `colc
flash` ask the target of each program for its deployer and never which robot it is:

    options          the command-line options it reads (added to `colc flash`, and
                     to `colc build` when it builds firmware), by their argparse dest
    builds_firmware  True when the written program is compiled before it can go
                     onto the robot (`colc build --compile` then does so)
    check(...)       before anything is written: could a deployment start at all?
    firmware(...)    before writing, from a copy in a scratch folder: build what goes
                     onto the robot; install(...) then moves it beside the program
    deploy(...)      put it there

Every failure is a CompileError (with its cause) or a DeployUsageError (a missing
or wrong option, exit status 2); nothing here prints: progress is reported through
the `progress` callable the command passes.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol

from commonlang.diagnostics import Diagnostic
from commonlang.platform.errors import UsageError

if TYPE_CHECKING:
    # the program a deployer and a simulator are handed, named here (explicitly
    # re-exported) so that a platform's annotations can say it importing only the SDK
    from commonlang.driver import Output as Output

# what a deployer is told as it works: one line at a time, for the user
Progress = Callable[[str], None]
# the values of its options, by argparse dest (what the command line gave)
Settings = Mapping[str, Any]


class Firmware(Protocol):
    """What a deployer's firmware(...) builds (the Arduino's FirmwareResult): its
    warnings (a compiler's), and a report of it for the user (sizes, say)."""

    @property
    def warnings(self) -> Sequence[Diagnostic]: ...

    def report(self) -> str: ...


class DeployUsageError(UsageError):
    """A deployment option is missing or wrong (the CLI's exit status 2)."""


@dataclass(frozen=True)
class Option:
    """One command-line option of a deployer, as argparse.add_argument takes it."""

    flags: tuple[str, ...]
    # argparse.add_argument's keywords: help, metavar, default, action...
    settings: dict[str, Any] = field(default_factory=dict)
    build: bool = False         # also an option of `colc build --compile`

    @property
    def dest(self) -> str:
        # the long spelling names it: ("-p", "--port") is `port`
        long = next((f for f in self.flags if f.startswith("--")), self.flags[0])
        return str(self.settings.get("dest") or long.lstrip("-").replace("-", "_"))


@dataclass(frozen=True)
class Deployed:
    """What a deployment did: one line for the user and, if the program was started
    and has ended, its exit status."""

    message: str
    exit_status: int | None = None


class Deployer:
    """Defaults for a deployer; the shipped ones extend it."""

    name = ""
    #: who it is for, in `colc flash --help` ('Arduino boards', 'ev3dev bricks')
    robots = ""
    options: tuple[Option, ...] = ()
    builds_firmware = False

    def check(self, output: Output, program_path: Path, settings: Settings) -> None:
        """Raise now if deploying `program_path` (not written yet) could not start."""

    def board_memory(self, board: str) -> tuple[int, int] | None:
        """(flash, RAM) in bytes that a program may use on `board` (a robot kind's
        `board`), or None when this deployer cannot tell (no such board, or its
        toolchain is not installed). The compiler sizes on-board work with it."""
        return None

    def firmware(self, output: Output, program_path: Path, settings: Settings,
                 progress: Progress) -> Firmware | None:
        """Build what goes onto the robot from the written program (a FirmwareResult
        with .report() and .warnings), or None when the program itself goes."""
        return None

    def install(self, firmware: Firmware, built_from: Path, program_path: Path) -> Firmware:
        """The firmware built (in a scratch folder) from `built_from`, with what it made
        moved next to the written program at `program_path`."""
        return firmware

    def artifacts(self, firmware: Firmware) -> list[Path]:
        """The files the firmware put next to the program (said after a build)."""
        return []

    def deploy(self, output: Output, program_path: Path, firmware: Firmware | None,
               settings: Settings, progress: Progress) -> Deployed:
        raise NotImplementedError
