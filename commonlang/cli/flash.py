"""`colc flash`: build one target pair of a script and put it on the robot —
avrdude for an Arduino board, scp/ssh for an ev3dev brick."""

from __future__ import annotations

from pathlib import Path

from commonlang.cli.main import UsageError
from commonlang.cli.build import _common, add_compile_options, build_programs


def register(sub):
    p = sub.add_parser("flash", help="build one target and upload it to its robot",
                       description="Build one target pair of a script and upload it: "
                                   "compile and flash with avrdude (Arduino), or copy over "
                                   "SSH (EV3, ev3dev).")
    _common(p)
    p.add_argument("-o", "--output", default="build", metavar="DIR",
                   help="output folder (default: ./build)")
    add_compile_options(p)
    p.add_argument("--port", default="auto",
                   help="Arduino: serial port of the board (default: auto, the one "
                        "connected Arduino-like port)")
    p.add_argument("--host", help="EV3: host name or address of the brick")
    p.add_argument("--user", default="robot", help="EV3: user on the brick (default: robot)")
    p.add_argument("--remote-dir", default="/home/robot",
                   help="EV3: folder on the brick (default: /home/robot)")
    p.add_argument("--run", action="store_true", help="EV3: start the program after copying")
    p.set_defaults(func=run_flash, failed_note=None)


def _target_choices(script):
    from commonlang.frontend.parser import parse
    from commonlang.driver import target_choices
    from commonlang.frontend.source import read_source

    return target_choices(parse(read_source(str(script), "CommonLang file")))


def run_flash(args, console):
    from commonlang.devices import check_deploy, deploy_ev3, flash

    if args.target is None:
        choices = _target_choices(args.script)
        if len(choices) != 1:
            raise UsageError(f"say which robot to flash with --target (one of: "
                             f"{', '.join(choices)})")
        args.target = choices[0]

    def check_before_writing(result):
        """Every check that can fail before anything is written."""
        if len(result.outputs) != 1:
            names = ", ".join(f"{o.script}/{o.config}" for o in result.outputs)
            raise UsageError(f"--target {args.target} names {len(result.outputs)} programs: "
                             f"choose one of {names}")
        output = result.outputs[0]
        if output.target.language != "cpp":
            if not args.host:
                raise UsageError(f"{output.config} is an EV3: give the brick with --host")
            # the host, user and folder are usable, and ssh/scp are installed
            check_deploy(Path(args.output) / output.path, args.host, user=args.user,
                         remote_dir=args.remote_dir)

    result, firmware = build_programs(args, console, compile_firmware=True,
                                      before_writing=check_before_writing)
    output = result.outputs[0]
    path = Path(args.output) / output.path
    if output.target.language == "cpp":
        built = firmware[output.path]
        done = flash(built.hex, board=built.board.name, port=args.port,
                     arduino_dir=args.arduino_dir)
        console.info(f"colc: flashed {built.hex.name} to {done.port}")
    else:
        deployed = deploy_ev3(path, args.host, user=args.user, run=args.run,
                              remote_dir=args.remote_dir)
        console.info(f"colc: copied {path.name} to {args.user}@{args.host}:"
                     f"{deployed.remote_path}")
        if deployed.ran and deployed.exit_status:
            return 1
    return 0
