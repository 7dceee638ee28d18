"""`colc robots`: the installed robot library, and which robots can run a script.

    colc robots                         every robot kind and configuration: its
                                        metamethods, parameters, assigns, package
    colc robots --script X.commonlang   a capability matrix: for every robot
                                        configuration, which of the script's
                                        metamethods it implements, and what it lacks

The robots are those a build would find (robots/catalog.py): --config-path folders,
COLC_PATH, the installed robot libraries (and, with --script, the script's folder).
Exit status: 0 listed; 1 a robot file or the script has errors, or two installed
libraries define one name; 2 wrong usage. A robot that cannot run the script is an
answer, not an error.
"""

from __future__ import annotations

import argparse
import textwrap
from pathlib import Path
from typing import TYPE_CHECKING

from commonlang.diagnostics import CompileError, Reporter
from commonlang.frontend.syntax import MetamethodDecl
from commonlang.plugins import ROBOTS as ENTRY_POINT_GROUP

if TYPE_CHECKING:
    from commonlang.console import Console
    from commonlang.frontend.syntax import Program
    from commonlang.platform.options import Subcommands
    from commonlang.robots.catalog import Catalog

WIDTH = 100
# the catalog's verdicts (robots/catalog.py: OK, MISSING, DIFFERS) as matrix cells
_CELL = {"ok": "yes", "missing": "-", "differs": "differs"}


def register(sub: Subcommands) -> None:
    p = sub.add_parser("robots", help="list the installed robot kinds and configurations, "
                                      "or which of them can run a script",
                       description="List every robot kind and robot configuration colc "
                                   "finds (installed robot libraries, COLC_PATH, "
                                   "--config-path) with its metamethods, parameters and the "
                                   "package it comes from; with --script, a capability "
                                   "matrix of the script against every robot.")
    p.add_argument("--script", metavar="FILE",
                   help="a .commonlang file: which robots implement the metamethods it "
                        "declares and calls, and what each lacks")
    p.add_argument("--config-path", action="append", default=[], metavar="DIR",
                   help="also list the robot files in DIR (may be repeated)")
    p.set_defaults(func=run_robots, failed_note=None)


def run_robots(args: argparse.Namespace, console: Console) -> int:
    # (imported when the command runs: every colc start builds every command's parser)
    from commonlang.robots.catalog import read_catalog
    from commonlang.robots.files import search_path

    search = search_path(args.script, args.config_path)
    catalog = read_catalog(search)
    if args.script is None:
        lines = listing(catalog)
    else:
        lines = matrix(_checked_program(args.script, console), catalog)
    for line in lines:
        console.info(line)
    console.diagnostics(catalog.diagnostics, failed_note=None)
    return 1 if catalog.errors else 0


def _checked_program(path, console):
    """The script parsed and checked (errors raise: they are the input's)."""
    from commonlang.frontend.checker import check
    from commonlang.frontend.parser import parse
    from commonlang.frontend.source import read_source

    reporter = Reporter()
    program = parse(read_source(str(path), "CommonLang file"), reporter)
    check(program, reporter)
    if reporter.errors:
        raise CompileError(reporter.diagnostics)
    console.diagnostics(reporter.diagnostics, failed_note=None)
    return program


def _wrapped(label, text, indent="    "):
    return textwrap.wrap(text, WIDTH, initial_indent=f"{indent}{label}",
                         subsequent_indent=indent + " " * len(label)) or [f"{indent}{label}"]


def _target_lines() -> list:
    """One line per installed target: the plug-ins that write, deploy and simulate its
    programs, and the package it comes from."""
    from commonlang import targets

    lines = []
    for name in targets.available():
        try:
            target = targets.load(name)
        except targets.TargetError as exc:
            lines.append(f"  {name}  (cannot be used: {exc})")
            continue
        lines.append(f"  {name}  back end {target.backend}, deployer "
                     f"{target.deployer or 'none'}, simulator {target.simulator or 'none'}; "
                     f"from {target.package}")
    return lines or ["  none installed"]


def listing(catalog: Catalog) -> list[str]:
    """The lines of `colc robots`."""
    out = [f"robot libraries (entry point group '{ENTRY_POINT_GROUP}'):"]
    for library in catalog.libraries:
        out.append(f"  {library.package}  ({library.distribution or 'no distribution'}; "
                   f"{library.folder})")
    if not catalog.libraries:
        out.append("  none installed")
    out += ["", "targets (entry point group 'colc.targets'):", *_target_lines()]
    for entry in catalog.kinds.values():
        kind = entry.robot
        board = f", board {kind.board}" if kind.board else ""
        out += ["", f"robot kind {kind.name}  (target {kind.target}{board}; from "
                    f"{entry.source})"]
        if kind.doc:
            out += _wrapped("", kind.doc, "  ")
        # in the file's order: a robot file groups what belongs together
        signatures = {name: impl.named_signature for name, impl in kind.metamethods.items()}
        width = min(max((len(sig) for sig in signatures.values()), default=0), 44)
        out.append("  metamethods:" if signatures else "  metamethods: none")
        for name, sig in signatures.items():
            doc = kind.metamethods[name].doc
            out += _wrapped(f"{sig:<{width}}  ", doc) if doc else [f"    {sig}"]
        if kind.parameters:
            out.append("  parameters (colc build -D NAME=VALUE):")
            for parameter in kind.parameters:
                facts = parameter.type + (", required" if parameter.required else "") + \
                    (f", default {parameter.default}" if parameter.default is not None else "")
                out += _wrapped(f"{parameter.name} ({facts})  ", parameter.doc)
        configs = ", ".join(e.name for e in catalog.configurations_of(kind.name)) or "none"
        out.append(f"  configurations: {configs}")
        out.append(f"  file: {kind.file}")
    for config_entry in catalog.configurations.values():
        config = config_entry.robot
        missing = "" if config.kind in catalog.kinds else ", a kind colc does not find"
        out += ["", f"robot configuration {config.name}  (of {config.kind}{missing}; from "
                    f"{config_entry.source})"]
        if config.doc:
            out += _wrapped("", config.doc, "  ")
        assigns = ", ".join(f"{c.name} = {c.value}" for c in config.constants)
        if assigns:
            out += _wrapped("assigns: ", assigns, "  ")
        out.append(f"  file: {config.file}")
    return out


def matrix(program: Program, catalog: Catalog) -> list[str]:
    """The lines of `colc robots --script`: one row per declared metamethod, one
    column per robot configuration, then what each robot would do with the script."""
    from commonlang import targets
    from commonlang.middle.lower import DEFAULT_TEXT
    from commonlang.robots.catalog import called_metamethods, script_capabilities

    capabilities = script_capabilities(program, catalog, targets.available())
    script_name = Path(program.file).name
    declared = list(dict.fromkeys(m.name for m in program.metamethods))
    signatures: dict[str, MetamethodDecl] = {}
    for meta in program.metamethods:
        signatures.setdefault(meta.name, meta)
    called = set(called_metamethods(program))
    targeted = {p.config for script in program.scripts for p in script.targets}
    out = [f"{script_name}: {len(called)} of {len(declared)} declared metamethod"
           f"{'s' if len(declared) != 1 else ''} called; {len(capabilities)} robot "
           f"configuration{'s' if len(capabilities) != 1 else ''}", ""]
    if not capabilities:
        return out + ["no robot configuration is installed"]
    rows = [["metamethod"] + [c.configuration.name for c in capabilities]]
    for meta_name in declared:
        decl = signatures[meta_name]
        params = ", ".join(f"{p.type} {p.name}" for p in decl.params)
        label = f"{decl.return_type} {meta_name}({params})"
        if meta_name not in called:
            label += "  (not called)"
        rows.append([label] + [_CELL[c.status[meta_name]] for c in capabilities])
    widths = [max(len(row[i]) for row in rows) for i in range(len(rows[0]))]
    for row in rows:
        out.append("  ".join(cell.ljust(w) for cell, w in zip(row, widths)).rstrip())
    out.append("")
    for capability in capabilities:
        entry = capability.configuration
        kind_name = entry.robot.kind
        mark = ", targeted by the script" if entry.name in targeted else ""
        head = f"{entry.name} ({kind_name}, from {entry.source}{mark})"
        if capability.kind is None:
            verdict = f"cannot run it: its robot kind {kind_name} is not found"
        elif not capability.target_known:
            verdict = f"cannot run it: colc has no target '{capability.kind.robot.target}'"
        elif capability.conflicts:
            verdict = "cannot run it: " + "; ".join(
                f"implements '{impl}' where the script declares '{decl}'"
                for decl, impl in capability.conflicts)
        elif capability.lacks:
            effects = []
            for meta_name in capability.lacks:
                return_type = signatures[meta_name].return_type
                effects.append(f"{meta_name} (left out)" if return_type == "void" else
                               f"{meta_name} (gives {DEFAULT_TEXT[return_type]})")
            verdict = "runs it without " + ", ".join(effects)
        else:
            verdict = "runs all of it"
        out += textwrap.wrap(f"{head}: {verdict}", WIDTH, subsequent_indent="    ")
    return out
