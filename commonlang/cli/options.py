"""Options several commands share: the script and its robots, build parameters, and
the options of every installed deployer (commonlang/platform/deployer.py), so that a
deployer installed with pip brings its own options to `colc flash` and `colc build`.

The conventions these follow are written down in docs/cli.md, and
tests/test_cli_conventions.py holds every subcommand's parser to them: a thing two
commands share has one name, one short flag and one default, defined here or, for
those platforms' commands share too (durations, serial ports), in
commonlang/platform/options.py.
"""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING, Any

from commonlang.cli.main import UsageError

if TYPE_CHECKING:       # the annotation only: the driver loads when a command runs
    from commonlang.driver import CompileOptions
    from commonlang.platform.deployer import Deployer, Settings

# the conventions shared with the platforms' commands live in the SDK
from commonlang.platform.options import (  # noqa: F401 -- for the core's commands
    DEFAULT_BAUD,
    DeprecatedAlias,
    DurationAction,
    add_baud_option,
    add_duration_option,
    add_port_option,
)


def add_config_path_option(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--config-path", action="append", default=[], metavar="DIR",
                        help="also look for robot kind/configuration XML files in DIR "
                             "(after the script's folder; may be repeated)")


def add_plan_timeout_option(parser: argparse.ArgumentParser) -> None:
    """--plan-timeout TIME: how long each `achieve` may take to plan, in
    milliseconds in args.plan_timeout (None: planning's default, 10 s)."""
    parser.add_argument("--plan-timeout", metavar="TIME", action=DurationAction,
                        help="how long planning one goal (`achieve`) may take, e.g. 500ms, "
                             "10s or 2min (default: 10s)")


def plan_timeout_s(args: argparse.Namespace) -> float | None:
    """The --plan-timeout of `args` in seconds, None when not given."""
    ms = getattr(args, "plan_timeout", None)
    return None if ms is None else ms / 1000


def add_target_option(parser: argparse.ArgumentParser, default: str = "") -> None:
    parser.add_argument("--target", metavar="NAME",
                        help="only the target pairs NAME selects: a configuration, a kind, "
                             "a script, or Script/Configuration (e.g. Follower/EV3_1)"
                             + default)


def add_script_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("script", help="the .commonlang file")
    add_config_path_option(parser)
    parser.add_argument("--strict", action="store_true",
                        help="treat warnings (e.g. a metamethod a target lacks) as errors")
    add_target_option(parser)
    parser.add_argument("-D", "--define", action="append", default=[], metavar="NAME=VALUE",
                        help="a build parameter of a robot kind, e.g. -D MQTT_HOST=10.0.0.2 "
                             "(Python programs also read COLC_NAME from the environment)")
    parser.add_argument("-v", "--verbose", action="store_true",
                        help="say which robot files are used and what is written")
    add_plan_timeout_option(parser)


def defines(args: argparse.Namespace) -> dict[str, str]:
    from commonlang.robots.parameters import parse_define

    out = {}
    for text in args.define:
        try:
            name, value = parse_define(text)
        except ValueError as exc:
            raise UsageError(str(exc)) from None
        out[name] = value
    return out


def compile_options(args: argparse.Namespace, **fields: Any) -> CompileOptions:   # its fields
    """The CompileOptions the script options of `args` ask for, with `fields` on top."""
    # (imported when a command runs: every colc start builds every command's parser)
    from commonlang.driver import CompileOptions

    return CompileOptions(config_paths=tuple(args.config_path), strict=args.strict,
                          only=args.target, defines=defines(args),
                          plan_timeout_s=plan_timeout_s(args), **fields)


def _deployers():
    from commonlang import plugins

    found = []
    for entry_point in plugins.registered(plugins.DEPLOYERS):
        try:
            found.append(plugins.named(plugins.DEPLOYERS, entry_point.name))
        except plugins.PluginError:
            continue        # reported when a target that names it is deployed
    return found


def add_deployer_options(parser: argparse.ArgumentParser, building_only: bool = False
                         ) -> None:
    """Every installed deployer's options (those for building firmware only, for
    `colc build --compile`); an option two deployers share is added once."""
    seen = set()
    for deployer in _deployers():
        for option in deployer.options:
            if (building_only and not option.build) or option.flags in seen:
                continue
            seen.add(option.flags)
            parser.add_argument(*option.flags, dest=option.dest,
                                **{k: v for k, v in option.settings.items() if k != "dest"})


def deployer_settings(args: argparse.Namespace, deployer: Deployer) -> Settings:
    """{dest: value} of the options `deployer` reads."""
    return {option.dest: getattr(args, option.dest, None) for option in deployer.options}
