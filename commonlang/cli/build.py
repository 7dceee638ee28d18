"""`colc build` and `colc check`."""

from __future__ import annotations

import argparse
import dataclasses
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

from commonlang.cli.options import (
    add_deployer_options,
    add_script_options,
    compile_options,
    deployer_settings,
)
from commonlang.diagnostics import CompileError

if TYPE_CHECKING:
    from commonlang.console import CommandConsole
    from commonlang.driver import CompileResult
    from commonlang.platform.deployer import Firmware
    from commonlang.platform.options import Subcommands


def register(sub: Subcommands) -> None:
    p = sub.add_parser("build", help="compile a script into a program for every target",
                       description="Compile a CommonLang script into the native program of "
                                   "each target pair: build/<Kind>/... per pair.")
    add_script_options(p)
    p.add_argument("-o", "--output", default="build", metavar="DIR",
                   help="output folder (default: ./build)")
    add_compile_options(p)
    p.set_defaults(func=run_build, failed_note="nothing was written")
    c = sub.add_parser("check", help="report every diagnostic of a script; write nothing",
                       description="Parse and check a script against its robot files and "
                                   "report every error and warning; no file is written.")
    add_script_options(c)
    c.set_defaults(func=run_check, failed_note=None)


def add_compile_options(parser: argparse.ArgumentParser) -> None:
    """--compile and the options the deployers that build firmware read (the board,
    where the Arduino core and libraries are, ...)."""
    parser.add_argument("--compile", action="store_true",
                        help="also build the firmware of every target whose programs are "
                             "compiled before they go onto the robot (Arduino: .elf/.hex "
                             "with avr-gcc) and print its size")
    add_deployer_options(parser, building_only=True)


def _show_robot_files(result, console) -> None:
    for what, name, path in result.robot_files:
        console.detail(f"colc: {what} '{name}': {path}")


def build_programs(args: argparse.Namespace, console: CommandConsole,
                   compile_firmware: bool = False,
                   before_writing: Callable[[CompileResult], None] | None = None,
                   ) -> tuple[CompileResult, dict[str, Firmware]]:
    """Run `colc build` for args; returns (CompileResult, {output path: firmware}).

    Every check that can fail runs before any file is written: the compile, each
    firmware-building deployer's check of its options (an unknown board),
    `before_writing(result)` when given (a command's own checks), and with
    `compile_firmware` the firmware itself, built in a scratch folder: a missing
    toolchain or a sketch the compiler refuses leaves the output folder as it was."""
    from commonlang.driver import compile_file, write_outputs

    result = compile_file(args.script, compile_options(
        args,
        # sketches that get compiled map every statement back to its .commonlang
        # line, so the compiler's messages point at the script
        line_directives="all" if compile_firmware else "native"))
    _show_robot_files(result, console)
    console.diagnostics(result.diagnostics)
    out = Path(args.output)
    building = []
    if compile_firmware:
        for output in result.outputs:
            deployer = output.target.deployer_plugin()
            if deployer is not None and deployer.builds_firmware:
                settings = deployer_settings(args, deployer)
                deployer.check(output, out / output.path, settings)
                building.append((output, deployer, settings))
    if before_writing is not None:
        before_writing(result)
    firmware = {}
    with tempfile.TemporaryDirectory(prefix="colc-firmware-") as scratch_name:
        scratch = Path(scratch_name)
        built = _firmware(result, building, scratch, out, console) if building else {}
        write_outputs(result, args.output)
        for output in result.outputs:
            console.info(f"colc: wrote {out / output.path}")
        for output, deployer, _ in building:
            done = deployer.install(built[output.path], scratch / output.path,
                                    out / output.path)
            console.diagnostics(_moved(done.warnings, scratch, out), failed_note=None)
            console.info(done.report())
            for path in deployer.artifacts(done):
                console.info(f"colc: wrote {_shown(path)}")
            firmware[output.path] = done
    return result, firmware


def _firmware(result, building, scratch: Path, out: Path, console) -> dict:
    """{output path: firmware} of every program a deployer builds, from a copy of the
    programs under `scratch`; a CompileError points at the output folder, where the
    program will be."""
    from commonlang.driver import write_outputs

    write_outputs(result, scratch)
    built = {}
    for output, deployer, settings in building:
        try:
            built[output.path] = deployer.firmware(output, scratch / output.path, settings,
                                                   console.info)
        except CompileError as exc:
            raise CompileError(_moved(exc.diagnostics, scratch, out)) from None
    return built


def _moved(diagnostics, scratch: Path, output: Path) -> tuple:
    """Diagnostics about files in `scratch`, pointed at the same files under `output`."""
    prefix = str(scratch)
    return tuple(dataclasses.replace(d, file=str(output) + d.file[len(prefix):])
                 if d.file and d.file.startswith(prefix) else d for d in diagnostics)


def _shown(path):
    """A path as the user can type it: relative to the current folder when inside."""
    try:
        return str(Path(path).resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


def run_build(args: argparse.Namespace, console: CommandConsole) -> int:
    build_programs(args, console, compile_firmware=args.compile)
    return 0


def run_check(args: argparse.Namespace, console: CommandConsole) -> int:
    from commonlang.driver import compile_file

    result = compile_file(args.script, compile_options(args))
    _show_robot_files(result, console)
    console.diagnostics(result.diagnostics)
    pairs = len(result.outputs)
    console.info(f"colc: {args.script}: ok ({pairs} target{'s' if pairs != 1 else ''})")
    return 0
