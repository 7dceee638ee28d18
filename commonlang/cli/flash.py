"""`colc flash`: build one target pair of a script and put it onto its robot, the
way its target's deployer does (avrdude for an Arduino board, scp/ssh for an ev3dev
brick, whatever an installed deployer does for its robots)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING, Any

from commonlang.cli.build import build_programs
from commonlang.cli.main import UsageError
from commonlang.cli.options import add_deployer_options, add_script_options, deployer_settings

if TYPE_CHECKING:
    from commonlang.console import CommandConsole
    from commonlang.platform.options import Subcommands


def register(sub: Subcommands) -> None:
    p = sub.add_parser("flash", help="build one target and upload it to its robot",
                       description="Build one target pair of a script and put it onto its "
                                   "robot with the target's deployer: compile and flash "
                                   "with avrdude (Arduino), copy over SSH (EV3), ...")
    add_script_options(p)
    p.add_argument("-o", "--output", default="build", metavar="DIR",
                   help="output folder (default: ./build)")
    add_deployer_options(p)
    p.set_defaults(func=run_flash, failed_note=None)


def _target_choices(script):
    from commonlang.driver import target_choices
    from commonlang.frontend.parser import parse
    from commonlang.frontend.source import read_source

    return target_choices(parse(read_source(str(script), "CommonLang file")))


def run_flash(args: argparse.Namespace, console: CommandConsole) -> int:
    if args.target is None:
        choices = _target_choices(args.script)
        if len(choices) != 1:
            raise UsageError(f"say which robot to flash with --target (one of: "
                             f"{', '.join(choices)})")
        args.target = choices[0]
    chosen: dict[str, Any] = {}     # the Deployer and its Settings

    def check_before_writing(result):
        """Every check that can fail before anything is written."""
        if len(result.outputs) != 1:
            names = ", ".join(f"{o.script}/{o.config}" for o in result.outputs)
            raise UsageError(f"--target {args.target} names {len(result.outputs)} programs: "
                             f"choose one of {names}")
        output = result.outputs[0]
        deployer = output.target.deployer_plugin()
        if deployer is None:
            raise UsageError(f"target '{output.target.name}' of {output.config} names no "
                             f"deployer: colc cannot put its programs onto a robot")
        settings = deployer_settings(args, deployer)
        if not deployer.builds_firmware:     # (build_programs checks those)
            deployer.check(output, Path(args.output) / output.path, settings)
        chosen.update(deployer=deployer, settings=settings)

    result, firmware = build_programs(args, console, compile_firmware=True,
                                      before_writing=check_before_writing)
    output = result.outputs[0]
    deployed = chosen["deployer"].deploy(output, Path(args.output) / output.path,
                                         firmware.get(output.path), chosen["settings"],
                                         console.info)
    console.info(deployed.message)
    return 1 if deployed.exit_status else 0
