"""`colc build` and `colc check`."""

from __future__ import annotations

from pathlib import Path

from commonlang.cli.main import UsageError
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
    is written: the place for a command's checks of what was compiled."""
    result = compile_file(args.script, config_paths=args.config_path,
                          strict=args.strict, console=console, only=args.target,
                          defines=_defines(args),
                          # sketches that get compiled map every statement back to its
                          # .commonlang line, so gcc's messages point at the script
                          line_directives="all" if compile_firmware else "native")
    console.diagnostics(result.diagnostics)
    if before_writing is not None:
        before_writing(result)
    write_outputs(result, args.output)
    for output in result.outputs:
        console.info(f"colc: wrote {Path(args.output) / output.path}")
    firmware = {}
    if compile_firmware:
        from commonlang.devices import compile_sketch

        for output in result.outputs:
            if output.target.language != "cpp":
                continue
            sketch = (Path(args.output) / output.path).parent
            board = args.board or output.program.kind.board or "uno"
            built = compile_sketch(sketch, board=board, arduino_dir=args.arduino_dir,
                                   libraries=args.libraries, progress=console.progress)
            console.diagnostics(built.warnings, failed_note=None)
            console.info(f"colc: {sketch.name} for {board}:")
            console.info(built.report())
            console.info(f"colc: wrote {_shown(built.hex)}")
            console.info(f"colc: wrote {_shown(built.elf)}")
            firmware[output.path] = built
    return result, firmware


def _shown(path):
    """A path as the user can type it: relative to the current folder when inside."""
    try:
        return str(Path(path).resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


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
