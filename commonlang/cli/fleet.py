"""`colc fleet build|flash|deploy|monitor FLEET.toml`: a real fleet in one file
(fleet/fleet_file.py; docs/fleet-real.md).

    build    every robot's programs (and firmware) into OUTPUT/NAME/, as `colc build
             --compile` would
    flash    the serial robots (Arduino boards): build and flash, as `colc flash`
    deploy   every robot: the serial ones flashed, the SSH ones copied (`colc flash`)
    monitor  every robot's console and the broker's traffic, one prefixed line each,
             with the serial-MQTT bridge each serial robot needs

build, flash and deploy handle the robots one after another with the same code as
the single-robot commands, keep going past a robot that fails, and end with a
summary; the exit status is 1 when any robot failed.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from commonlang.cli.main import UsageError
from commonlang.cli.options import add_duration_option

if TYPE_CHECKING:
    from commonlang.console import Console
    from commonlang.diagnostics import Diagnostic
    from commonlang.platform.options import Subcommands

ACTIONS = ("build", "flash", "deploy", "monitor")


def register(sub: Subcommands) -> None:
    p = sub.add_parser("fleet", help="build, flash, deploy or watch every robot of a "
                                     "fleet file",
                       description="Handle every robot a fleet file (TOML) lists: build "
                                   "their programs, flash the serial robots, deploy to "
                                   "all, or monitor their consoles and MQTT traffic.")
    p.add_argument("action", choices=ACTIONS, help="what to do with every robot")
    p.add_argument("fleet_file", metavar="FLEET.toml", help="the fleet file")
    p.add_argument("--robot", action="append", default=[], metavar="NAME",
                   help="only this robot (may be repeated; default: every robot)")
    p.add_argument("-o", "--output", default="build/fleet", metavar="DIR",
                   help="output folder, one sub-folder per robot (default: ./build/fleet)")
    add_duration_option(p, "monitor: stop after TIME", old_seconds=True)
    p.add_argument("-v", "--verbose", action="store_true",
                   help="say which robot files are used and the command for each robot")
    p.set_defaults(func=run_fleet_command, failed_note=None)


class RobotConsole:
    """The fleet's console for one robot: every line it says starts with its name."""

    def __init__(self, console: Console, name: str) -> None:
        self.console, self.name = console, name
        self.verbose = console.verbose

    def info(self, text: object) -> None:
        for line in str(text).splitlines() or [""]:
            self.console.info(f"{self.name}: {line}")
        self.console.out.flush()

    def detail(self, text: object) -> None:
        if self.verbose:
            self.console.detail(f"{self.name}: {text}")

    def diagnostics(self, diagnostics: Sequence[Diagnostic],
                    failed_note: str | None = None) -> None:
        # located diagnostics need no prefix: they name their file; what the robot
        # said before goes out first, also when stdout is a pipe
        self.console.out.flush()
        self.console.diagnostics(diagnostics, failed_note=None)


def _chosen(fleet, names):
    if not names:
        return list(fleet.robots)
    known = {robot.name: robot for robot in fleet.robots}
    unknown = [n for n in names if n not in known]
    if unknown:
        raise UsageError(f"--robot {unknown[0]}: the fleet has no such robot (its robots: "
                         f"{', '.join(known)})")
    return [known[n] for n in dict.fromkeys(names)]


def run_fleet_command(args: argparse.Namespace, console: Console) -> int:
    from commonlang.fleet.fleet_file import load_fleet

    fleet = load_fleet(args.fleet_file)
    robots = _chosen(fleet, args.robot)
    if args.action == "monitor":
        return _monitor(fleet, robots, args, console)
    if args.duration is not None:
        raise UsageError("--duration is an option of colc fleet monitor")
    return _each_robot(fleet, robots, args, console)


def _single_robot_parser():
    """colc's own `build` and `flash` parsers: a robot's words mean what they mean on
    the command line."""
    from commonlang.cli import build, flash

    parser = argparse.ArgumentParser(prog="colc", add_help=False)
    sub = parser.add_subparsers(dest="command")
    build.register(sub)
    flash.register(sub)
    return parser


def _each_robot(fleet, robots, args, console):
    from commonlang.diagnostics import CompileError
    from commonlang.fleet.commands import (
        broker_defines,
        check_targets,
        declared_parameters,
        robot_command,
    )
    from commonlang.platform.deployer import DeployUsageError

    # a missing variable or a target that names no single program stops the run
    # before any robot
    credentials = fleet.credentials()
    check_targets(fleet, robots)
    parser = _single_robot_parser()
    declared_by_script = {}
    outcomes = []              # (robot, "ok" | "failed" | "skipped", why, seconds)
    total = len(robots)
    for number, robot in enumerate(robots, start=1):
        where = f"{robot.target} on {robot.connection}"
        if args.action == "flash" and not robot.serial:
            console.info(f"colc fleet: [{number}/{total}] {robot.name} ({where}): skipped "
                         f"(an SSH robot: colc fleet deploy copies its program)")
            outcomes.append((robot, "skipped", "SSH robot: not flashed", 0.0))
            continue
        console.info(f"colc fleet: [{number}/{total}] {robot.name} ({where}): "
                     f"{'building' if args.action == 'build' else args.action + 'ing'}")
        robot_console = RobotConsole(console, robot.name)
        started = time.monotonic()
        try:
            if (robot.script, robot.target) not in declared_by_script:
                declared_by_script[robot.script, robot.target] = declared_parameters(
                    robot.script, fleet.config_paths, robot.target)
            defines = broker_defines(fleet, robot, credentials,
                                     declared_by_script[robot.script, robot.target])
            command = robot_command(args.action, fleet, robot, Path(args.output), defines)
            robot_console.detail(command.shown())
            try:
                robot_args = parser.parse_args(list(command.words))
            except SystemExit:
                raise UsageError(f"cannot form the command for robot '{robot.name}': "
                                 f"{command.shown()}") from None
            robot_args.verbose = args.verbose
            status = int(robot_args.func(robot_args, robot_console) or 0)
            outcome = ("failed", f"exit status {status}") if status else ("ok", "")
        except CompileError as exc:
            robot_console.diagnostics(exc.diagnostics)
            outcome = ("failed", exc.diagnostics[0].message if exc.diagnostics else "failed")
        except (UsageError, DeployUsageError) as exc:
            console.info(f"{robot.name}: error: {exc}")
            outcome = ("failed", str(exc))
        outcomes.append((robot, *outcome, time.monotonic() - started))
    return _summary(args.action, outcomes, console)


def _summary(action, outcomes, console) -> int:
    width = max(len(robot.name) for robot, *_ in outcomes)
    console.info(f"colc fleet: {action} summary")
    for robot, state, why, seconds in outcomes:
        shown = {"ok": "ok", "failed": "FAILED", "skipped": "skipped"}[state]
        took = f"{seconds:5.1f} s" if state != "skipped" else " " * 7
        console.info(f"  {robot.name:<{width}}  {shown:<7}  {took}  {robot.target}"
                     + (f": {why}" if why else ""))
    done = sum(1 for _, state, *_ in outcomes if state == "ok")
    failed = [robot.name for robot, state, *_ in outcomes if state == "failed"]
    skipped = sum(1 for _, state, *_ in outcomes if state == "skipped")
    past = {"build": "built", "flash": "flashed", "deploy": "deployed"}[action]
    line = f"colc fleet: {done} of {len(outcomes)} robots {past}"
    if skipped:
        line += f", {skipped} skipped"
    if failed:
        line += f"; {len(failed)} failed ({', '.join(failed)})"
    console.info(line)
    return 1 if failed else 0


def _monitor(fleet, robots, args, console) -> int:
    from commonlang.fleet.commands import check_targets
    from commonlang.fleet.monitor import FleetMonitor

    credentials = fleet.credentials()
    check_targets(fleet, robots)
    width = max([len(robot.name) for robot in robots] + [len("mqtt")])

    def show(source, text) -> None:
        console.info(f"{source:<{width}} | {text}")
        sys.stdout.flush()

    monitor = FleetMonitor(fleet, robots, credentials, show,
                           consoles=_ssh_consoles(fleet, robots, credentials))
    try:
        monitor.run(None if args.duration is None else args.duration / 1000)
    except KeyboardInterrupt:
        pass
    finally:
        monitor.close()
    return 0


def _ssh_consoles(fleet, robots, credentials) -> list:
    """The ssh console of every SSH robot: its `console` command, else its deployed
    program (its name and the deployer's default user and folder from a compile)."""
    from commonlang.driver import CompileOptions, compile_file
    from commonlang.fleet.commands import broker_defines, declared_parameters
    from commonlang.fleet.monitor import ssh_console

    consoles = []
    for robot in robots:
        if robot.serial:
            continue
        if robot.console:
            consoles.append(ssh_console(robot))
            continue
        defines = broker_defines(fleet, robot, credentials,
                                 declared_parameters(robot.script, fleet.config_paths,
                                                     robot.target))
        result = compile_file(robot.script, CompileOptions(
            config_paths=tuple(fleet.config_paths), only=robot.target, defines=defines))
        for output in result.outputs:
            deployer = output.target.deployer_plugin()
            consoles.append(ssh_console(robot, Path(output.path).name,
                                        getattr(deployer, "default_user", "robot"),
                                        getattr(deployer, "default_remote_dir",
                                                "/home/robot")))
    return consoles
