"""`colc build` and `colc check`."""

from __future__ import annotations

import dataclasses
import os
import shutil
import tempfile
from pathlib import Path

from commonlang.cli.main import UsageError
from commonlang.diagnostics import CompileError
from commonlang.robots.parameters import parse_define
from commonlang.driver import compile_file, write_outputs


def _common(parser):
    parser.add_argument("script", help="the .commonlang file")
    parser.add_argument("--config-path", action="append", default=[], metavar="DIR",
                        help="also look for robot kind/configuration XML files in DIR "
                             "(after the script's folder; may be repeated)")
    parser.add_argument("--strict", action="store_true",
                        help="treat warnings (e.g. a metamethod a target lacks) as errors")
    parser.add_argument("--target", metavar="NAME",
                        help="only the target pairs NAME selects: a configuration, a kind, "
                             "a script, or Script/Configuration (e.g. Follower/EV3_1)")
    parser.add_argument("-D", "--define", action="append", default=[], metavar="NAME=VALUE",
                        help="a build parameter of a robot kind, e.g. -D MQTT_HOST=10.0.0.2 "
                             "(Python programs also read COLC_NAME from the environment)")
    parser.add_argument("-v", "--verbose", action="store_true",
                        help="say which robot files are used and what is written")


def register(sub):
    p = sub.add_parser("build", help="compile a script into a program for every target",
                       description="Compile a CommonLang script into the native program of "
                                   "each target pair: build/<Kind>/... per pair.")
    _common(p)
    p.add_argument("-o", "--output", default="build", metavar="DIR",
                   help="output folder (default: ./build)")
    add_compile_options(p)
    p.set_defaults(func=run_build, failed_note="nothing was written")
    c = sub.add_parser("check", help="report every diagnostic of a script; write nothing",
                       description="Parse and check a script against its robot files and "
                                   "report every error and warning; no file is written.")
    _common(c)
    c.set_defaults(func=run_check, failed_note=None)


def _defines(args):
    defines = {}
    for text in args.define:
        try:
            name, value = parse_define(text)
        except ValueError as exc:
            raise UsageError(str(exc)) from None
        defines[name] = value
    return defines


def add_compile_options(parser):
    """--compile and what it needs: the board and where the Arduino core and libraries are."""
    parser.add_argument("--compile", action="store_true",
                        help="also build firmware (.elf/.hex) for every Arduino target "
                             "with avr-gcc and print its size")
    # (not argparse choices: naming them would import the firmware package at
    # every start; an unknown board is reported with the known ones)
    parser.add_argument("--board", metavar="NAME",
                        help="the Arduino board: uno, nano, mega2560 (default: the robot "
                             "kind's board, else uno)")
    parser.add_argument("--arduino-dir", metavar="DIR",
                        help="an Arduino AVR core (default: COLC_ARDUINO_DIR, Debian's, or "
                             "arduino-cli's)")
    parser.add_argument("--libraries", metavar="DIR", action="append", default=[],
                        help="a folder of Arduino libraries (may be repeated)")


def build_programs(args, console, compile_firmware=False, before_writing=None):
    """Run `colc build` for args; returns (CompileResult, {output path: FirmwareResult}).

    `before_writing(result)`, when given, runs after the compile and before any file
    is written: the place for a command's checks of what was compiled. With
    `compile_firmware` the firmware is built too, in a scratch folder, before anything
    is written: an unknown board, a missing avr-gcc or a sketch gcc refuses leaves the
    output folder as it was."""
    result = compile_file(args.script, config_paths=args.config_path,
                          strict=args.strict, console=console, only=args.target,
                          defines=_defines(args),
                          # sketches that get compiled map every statement back to its
                          # .commonlang line, so gcc's messages point at the script
                          line_directives="all" if compile_firmware else "native")
    console.diagnostics(result.diagnostics)
    if before_writing is not None:
        before_writing(result)
    with tempfile.TemporaryDirectory(prefix="colc-firmware-") as scratch:
        built = _firmware(result, args, Path(scratch)) if compile_firmware else {}
        write_outputs(result, args.output)
        for output in result.outputs:
            console.info(f"colc: wrote {Path(args.output) / output.path}")
        firmware = {}
        for path, (board, done) in built.items():
            sketch = (Path(args.output) / path).parent
            done = dataclasses.replace(done, sketch=sketch / done.sketch.name,
                                       elf=_install(done.elf, sketch),
                                       hex=_install(done.hex, sketch),
                                       warnings=_moved(done.warnings, Path(scratch),
                                                       Path(args.output)))
            console.diagnostics(done.warnings, failed_note=None)
            console.info(f"colc: {sketch.name} for {board}:")
            console.info(done.report())
            firmware[path] = done
    return result, firmware


def _firmware(result, args, scratch: Path) -> dict:
    """{output path: (board, FirmwareResult)} of every Arduino program, built from a
    copy of the programs under `scratch`; CompileError (pointing at the output
    folder, where the sketch will be) when one cannot be built."""
    from commonlang.devices import board_profile, compile_sketch

    cpp = [o for o in result.outputs if o.target.language == "cpp"]
    boards = {o.path: args.board or o.program.kind.board or "uno" for o in cpp}
    for board in sorted(set(boards.values())):
        board_profile(board, args.arduino_dir)        # an unknown board fails here
    write_outputs(result, scratch)
    built = {}
    for output in cpp:
        try:
            built[output.path] = (boards[output.path], compile_sketch(
                (scratch / output.path).parent, board=boards[output.path],
                arduino_dir=args.arduino_dir, libraries=args.libraries))
        except CompileError as exc:
            raise CompileError(_moved(exc.diagnostics, scratch, Path(args.output))) from None
    return built


def _moved(diagnostics, scratch: Path, output: Path) -> tuple:
    """Diagnostics about files in `scratch`, pointed at the same files under `output`."""
    prefix = str(scratch)
    return tuple(dataclasses.replace(d, file=str(output) + d.file[len(prefix):])
                 if d.file.startswith(prefix) else d for d in diagnostics)


def _install(built: Path, folder: Path) -> Path:
    """Copy a built file into `folder` under a temporary name, then rename it."""
    destination = folder / built.name
    temporary = folder / f".{built.name}.tmp"
    shutil.copyfile(built, temporary)
    os.replace(temporary, destination)
    return destination


def run_build(args, console):
    build_programs(args, console, compile_firmware=args.compile)
    return 0


def run_check(args, console):
    result = compile_file(args.script, config_paths=args.config_path, strict=args.strict,
                          console=console, only=args.target, defines=_defines(args))
    console.diagnostics(result.diagnostics)
    pairs = len(result.outputs)
    console.info(f"colc: {args.script}: ok ({pairs} target{'s' if pairs != 1 else ''})")
    return 0
