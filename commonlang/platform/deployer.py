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

from dataclasses import dataclass, field

from commonlang.platform.errors import UsageError


class DeployUsageError(UsageError):
    """A deployment option is missing or wrong (the CLI's exit status 2)."""


@dataclass(frozen=True)
class Option:
    """One command-line option of a deployer, as argparse.add_argument takes it."""

    flags: tuple
    settings: dict = field(default_factory=dict)     # help, metavar, default, action...
    build: bool = False         # also an option of `colc build --compile`

    @property
    def dest(self) -> str:
        # the long spelling names it: ("-p", "--port") is `port`
        long = next((f for f in self.flags if f.startswith("--")), self.flags[0])
        return self.settings.get("dest") or long.lstrip("-").replace("-", "_")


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
    options: tuple = ()
    builds_firmware = False

    def check(self, output, program_path, settings: dict) -> None:
        """Raise now if deploying `program_path` (not written yet) could not start."""

    def board_memory(self, board: str) -> tuple[int, int] | None:
        """(flash, RAM) in bytes that a program may use on `board` (a robot kind's
        `board`), or None when this deployer cannot tell (no such board, or its
        toolchain is not installed). The compiler sizes on-board work with it."""
        return None

    def firmware(self, output, program_path, settings: dict, progress):
        """Build what goes onto the robot from the written program (a FirmwareResult
        with .report() and .warnings), or None when the program itself goes."""
        return

    def install(self, firmware, built_from, program_path):
        """The firmware built (in a scratch folder) from `built_from`, with what it made
        moved next to the written program at `program_path`."""
        return firmware

    def artifacts(self, firmware) -> list:
        """The files the firmware put next to the program (said after a build)."""
        return []

    def deploy(self, output, program_path, firmware, settings: dict, progress) -> Deployed:
        raise NotImplementedError
