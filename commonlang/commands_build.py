"""`colc build` and `colc check`."""

from __future__ import annotations

from pathlib import Path

from commonlang.cli import UsageError
from commonlang.parameters import parse_define
from commonlang.pipeline import build, compile_file


def _common(parser):
    parser.add_argument("script", help="the .commonlang file")
    parser.add_argument("--config-path", action="append", default=[], metavar="DIR",
                        help="also look for robot kind/configuration XML files in DIR "
                             "(after the script's folder; may be repeated)")
    parser.add_argument("--strict", action="store_true",
                        help="treat warnings (e.g. a metamethod a target lacks) as errors")
    parser.add_argument("--target", metavar="NAME",
                        help="only the target pairs whose configuration or kind is NAME")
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


def run_build(args, console):
    result = build(args.script, args.output, config_paths=args.config_path,
                   strict=args.strict, console=console, only=args.target,
                   defines=_defines(args))
    console.diagnostics(result.diagnostics)
    for output in result.outputs:
        console.info(f"colc: wrote {Path(args.output) / output.path}")
    return 0


def run_check(args, console):
    result = compile_file(args.script, config_paths=args.config_path, strict=args.strict,
                          console=console, only=args.target, defines=_defines(args))
    console.diagnostics(result.diagnostics)
    pairs = len(result.outputs)
    console.info(f"colc: {args.script}: ok ({pairs} target{'s' if pairs != 1 else ''})")
    return 0
