"""`colc migrate OLD.xml... -o DIR`: original CommonLang robot files in today's format.

    colc migrate src/ArduinoShieldBot/*.xml -o robots/     convert a kind and its
                                                           configurations
    colc migrate --check src/LegoMindstormsEV3/*.xml       say what would change,
                                                           write nothing
    colc migrate src/*/*.xml --script Avoid.commonlang -o robots/
                                                           a folder of several kinds:
                                                           the script's target pairs
                                                           pair the configurations

robots/migration/ does the work; this module prints its report and writes its files
through emit.write_files, all at once and only when every input converted and every
output passed the schema. Exit status: 0 converted (or would be), 1 an input it
cannot convert (nothing written), 2 wrong usage.
"""

from __future__ import annotations

import argparse
from collections.abc import Iterable
from typing import TYPE_CHECKING

from commonlang.cli.main import UsageError

if TYPE_CHECKING:
    from commonlang.console import Console
    from commonlang.platform.options import Subcommands


def register(sub: Subcommands) -> None:
    p = sub.add_parser("migrate", help="convert robot files of the original CommonLang to "
                                       "today's format",
                       description="Convert robot kind and robot configuration files of the "
                                   "original CommonLang (root <robot>: the Java/Xtext compiler "
                                   "and its MQTT fork) into colc robot files. Give a kind and "
                                   "its configurations in one run: a configuration's secrets "
                                   "become build parameters of its kind. Native code is kept; "
                                   "passwords and keys are never written (they become "
                                   "parameters, set with -D or COLC_NAME).")
    p.add_argument("files", nargs="+", metavar="OLD.xml", help="original robot files")
    p.add_argument("-o", "--output", metavar="DIR",
                   help="the folder to write the migrated files to (build with "
                        "--config-path DIR); an original it would replace is kept as "
                        "NAME.xml.orig")
    p.add_argument("--check", action="store_true",
                   help="report what would change and write nothing")
    p.add_argument("--kind", metavar="KIND",
                   help="the robot kind of the configurations (default: the kind file in "
                        "their folder)")
    p.add_argument("--script", metavar="FILE.commonlang", action="append", default=[],
                   help="a script whose target pairs (Kind, Config) say which kind each "
                        "configuration belongs to, for a folder holding several kinds "
                        "(may be given more than once)")
    p.add_argument("--target", choices=["python_ev3", "python_pi"],
                   help="the target of a Python kind (default: from its imports, ev3dev or "
                        "RPi.GPIO)")
    p.set_defaults(func=run_migrate, failed_note="nothing was written")


def run_migrate(args: argparse.Namespace, console: Console) -> int:
    from commonlang.emit import write_files
    from commonlang.robots.migration import migrate, report_lines

    if args.output is None and not args.check:
        raise UsageError("migrate needs -o DIR (the folder to write to), or --check")
    output = args.output or "."
    migration = migrate(args.files, output, args.kind, args.target,
                        _target_pairs(args.script))
    for line in report_lines(migration, args.check):
        console.info(line)
    console.diagnostics(migration.diagnostics, failed_note=None)
    if args.check:
        console.info(f"colc: --check: {len(migration.files)} file"
                     f"{'s' if len(migration.files) != 1 else ''} would be written; nothing "
                     "was")
        return 0
    write_files(migration.files)
    console.info(f"colc: wrote {len(migration.files)} file"
                 f"{'s' if len(migration.files) != 1 else ''} to {output}; build with "
                 f"--config-path {output}")
    return 0


def _target_pairs(scripts: Iterable[str]) -> dict[str, str]:
    """{configuration: kind} of the target pairs of the scripts given with --script;
    a script that does not parse is its own error (CompileError)."""
    from commonlang.frontend.parser import parse
    from commonlang.frontend.source import read_source

    pairs: dict[str, str] = {}
    for path in scripts:
        program = parse(read_source(path, "CommonLang file"))
        for script in program.scripts:
            for pair in script.targets:
                pairs.setdefault(pair.config, pair.kind)
    return pairs
