"""`colc new NAME [--robots KIND:CONFIG,...]`: a starter project for some robots.

Writes NAME/NAME.commonlang (a script targeting those robots, declaring every
metamethod they all implement with the same signature, and a loop that uses a
few), NAME/scenario.toml (for `colc sim`, driving the inputs the robots share) and
NAME/README.md (the commands to check, build, simulate and flash it). Without
--robots, every robot kind found (the installed robot libraries, COLC_PATH, the
current folder) with its first configuration.
"""

from __future__ import annotations

import argparse
import difflib
import re
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from commonlang.cli.main import UsageError

if TYPE_CHECKING:
    from commonlang.console import Console
    from commonlang.platform.options import Subcommands
    from commonlang.robots.model import MetamethodImpl, RobotConfiguration, RobotKind

_SCRIPT_NAME = re.compile(r"[A-Z][A-Za-z0-9_]*\Z")


def register(sub: Subcommands) -> None:
    p = sub.add_parser("new", help="start a project: a script, a scenario and a README",
                       description="Create the folder NAME with a starter script for the "
                                   "given robots (every metamethod they share declared), "
                                   "a simulator scenario and a README.")
    p.add_argument("name", metavar="NAME", help="the script's name (starts with a capital)")
    p.add_argument("--robots", metavar="KIND:CONFIG,...",
                   help="the target pairs, e.g. ArduinoShieldBot:ShieldBot1,"
                        "LegoMindstormsEV3:EV3_1 (default: every robot kind found, with "
                        "its first configuration)")
    p.add_argument("--config-path", action="append", default=[], metavar="DIR",
                   help="also look for robot files in DIR")
    p.set_defaults(func=run_new, failed_note="nothing was written")


def _pick(name, names, what):
    if name in names:
        return names[name]
    close = difflib.get_close_matches(name, list(names), n=1, cutoff=0.6)
    hint = f"; did you mean '{close[0]}'?" if close else \
        f" (known: {', '.join(sorted(names)) or 'none'})"
    raise UsageError(f"no {what} '{name}'{hint}")


def _pairs(args, catalog):
    if not args.robots:
        pairs = []
        for kind in sorted(catalog.kinds):
            configs = sorted(e.name for e in catalog.configurations_of(kind))
            if configs:
                pairs.append((catalog.kinds[kind].robot, catalog.configurations[configs[0]].robot))
        if not pairs:
            raise UsageError("no robot kind with a configuration was found; name them with "
                             "--robots KIND:CONFIG and --config-path DIR")
        return pairs
    pairs = []
    for item in args.robots.split(","):
        kind_name, sep, config_name = item.strip().partition(":")
        if not sep:
            raise UsageError(f"--robots wants KIND:CONFIG pairs, not '{item}'")
        kind = _pick(kind_name, catalog.kinds, "robot kind").robot
        config = _pick(config_name, catalog.configurations, "robot configuration").robot
        if config.kind != kind.name:
            raise UsageError(f"robot configuration '{config.name}' is for robot kind "
                             f"'{config.kind}', not '{kind.name}'")
        pairs.append((kind, config))
    return pairs


def shared_metamethods(kinds: Sequence[RobotKind]) -> list[MetamethodImpl]:
    """The implementations every kind has with one signature, in the first kind's order."""
    first, *others = kinds
    out = []
    for name, impl in first.metamethods.items():
        if all(name in k.metamethods and k.metamethods[name].signature == impl.signature
               for k in others):
            out.append(impl)
    return out


def _loop_body(metas):
    """A few lines that use what the robots share: a drive, and a sensor to react to."""
    drives = [m for m in metas if m.return_type == "void"
              and all(t == "int" for t, _ in m.params) and m.params]
    plain = [m for m in metas if m.return_type == "void" and not m.params]
    sensors = [m for m in metas if m.return_type == "boolean" and not m.params]

    def call(impl) -> str:
        return f"{impl.name}({', '.join('100' for _ in impl.params)});"

    lines = [f"        {call(m)}" for m in plain[:1]]
    if sensors and len(drives) >= 2:
        lines += [f"        if ({sensors[0].name}()) {{",
                  f"            {call(drives[1])}",
                  "        } else {",
                  f"            {call(drives[0])}",
                  "        }"]
    elif drives:
        lines.append(f"        {call(drives[0])}")
    if not lines:
        lines.append("        // call the metamethods declared below")
    return lines


def _shared_inputs(kinds):
    """The input names every simulated kind's <simulation> offers as shared ones."""
    from commonlang.robots.files import load_xml

    names = None
    for kind in kinds:
        try:
            simulation = load_xml(Path(kind.file)).find("simulation")
        except Exception:
            simulation = None
        if simulation is None:
            continue            # a kind colc sim cannot run has no say
        found = [s.get("name") for s in simulation.iter("shared") if s.get("name")]
        names = list(dict.fromkeys(found)) if names is None else \
            [n for n in names if n in found]
    return names or []


def script_text(name: str, pairs: Sequence[tuple[RobotKind, RobotConfiguration]],
                metas: Sequence[MetamethodImpl]) -> str:
    targets = ", ".join(f"({kind.name}, {config.name})" for kind, config in pairs)
    declarations = [f"    {m.declaration}" for m in metas] or \
        ["    // the robots share no metamethod: declare what they should all do"]
    return "\n".join([
        f"// {name}: one behaviour for {', '.join(config.name for _, config in pairs)}.",
        "// colc check, build and sim it as the README says.",
        f"script {name} targets {targets} {{",
        "    void setup() {",
        "    }",
        "",
        "    void loop() {",
        *_loop_body(metas),
        "    }",
        "}",
        "",
        "// what every target robot implements, with the same signature",
        "metamethodscollection {",
        *declarations,
        "}",
        ""])


def _installed_page(name):
    """The installed copy of a documentation page (the wheel carries docs/)."""
    from commonlang.cli.docs import pages

    return pages()[name]


def scenario_text(inputs: Sequence[str]) -> str:
    lines = ["# A scenario for `colc sim`: what the robots' inputs do, and when.",
             "# Times are \"450ms\", \"1.5s\"; the format: `colc docs simulator`, at",
             f"# {_installed_page('simulator')}",
             'description = "a starter scenario"', 'duration = "5s"', "", "[inputs]"]
    for name in inputs[:1]:
        lines.append(f'{name} = [[0, false], ["1s", true], ["1.5s", false]]')
    if not inputs:
        lines.append("# the robots share no input name")
    return "\n".join(lines) + "\n"


def readme_text(name: str, pairs: Sequence[tuple[RobotKind, RobotConfiguration]]) -> str:
    first = pairs[0][1].name
    rows = "\n".join(f"| {kind.name} | {config.name} | `{kind.target}` |"
                     for kind, config in pairs)
    return f"""# {name}

A CommonLang script for these robots:

| robot kind | configuration | target |
|---|---|---|
{rows}

```
colc check {name}.commonlang                      # every error and warning
colc build {name}.commonlang -o robot-programs    # one program per robot
colc sim {name}.commonlang --compare --scenario scenario.toml
colc flash {name}.commonlang --target {first}     # onto a connected robot
colc fmt {name}.commonlang                        # tidy the layout
```

Edit `scenario.toml` to say when the robots' inputs change in the simulator.
"""


def _script_name(name: str) -> str:
    """The script name closest to `name`: a capital first, only letters, digits, '_'."""
    return name[:1].upper() + re.sub(r"[^A-Za-z0-9_]", "", name[1:])


def run_new(args: argparse.Namespace, console: Console) -> int:
    from commonlang.emit import write_files
    from commonlang.robots.catalog import read_catalog
    from commonlang.robots.files import search_path

    if not _SCRIPT_NAME.match(args.name):
        raise UsageError(f"'{args.name}' is not a script name: it starts with a capital "
                         "letter and has letters, digits and '_' "
                         f"(e.g. '{_script_name(args.name)}')")
    folder = Path(args.name)
    if folder.exists() and (not folder.is_dir() or any(folder.iterdir())):
        raise UsageError(f"'{folder}' exists already and is not an empty folder")
    catalog = read_catalog(search_path(str(Path.cwd() / "new.commonlang"), args.config_path))
    pairs = _pairs(args, catalog)
    kinds = list({kind.name: kind for kind, _ in pairs}.values())
    metas = shared_metamethods(kinds)
    files = {folder / f"{args.name}.commonlang": script_text(args.name, pairs, metas),
             folder / "scenario.toml": scenario_text(_shared_inputs(kinds)),
             folder / "README.md": readme_text(args.name, pairs)}
    write_files(files)
    for path in files:
        console.info(f"colc: wrote {path}")
    console.info(f"colc: next: cd {folder} && colc check {args.name}.commonlang")
    from commonlang.resources import data_dir

    console.info(f"colc: the examples and the getting-started guide are installed with "
                 f"colc: {data_dir('examples')}, {_installed_page('getting-started')}")
    return 0
