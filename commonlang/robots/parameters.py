"""Build parameters: `colc build -D NAME=VALUE` values for a robot kind's <parameter>s.

A robot kind declares what it needs from the build (a broker address, a WiFi
network); the value comes from the command line, or — on Python targets — from
the environment variable COLC_NAME when the program starts. Nothing of it is
stored in the robot files, so no address or secret ends up in a committed file.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from typing import TYPE_CHECKING

from commonlang.robots.model import Parameter
from commonlang.robots.pem_files import PemProblem, read_pem

if TYPE_CHECKING:
    from commonlang.diagnostics import Reporter
    from commonlang.robots.model import Robot

_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*$")


def parse_define(text: str) -> tuple[str, str]:
    """'NAME=VALUE' -> (name, value); ValueError with a message when malformed."""
    name, sep, value = text.partition("=")
    if not sep:
        raise ValueError(f"-D/--define takes NAME=VALUE, not '{text}'")
    if not _NAME.match(name):
        raise ValueError(f"-D/--define: '{name}' is not a parameter name")
    return name, value


def convert(kind: str, text: str) -> int | bool | str:
    """A define's text as a value of the parameter's type; ValueError when it is not."""
    if kind == "int":
        try:
            value = int(text.strip())
        except ValueError:
            raise ValueError(f"expected an integer, not '{text}'") from None
        if not -(2 ** 31) <= value < 2 ** 31:
            raise ValueError(f"{value} does not fit in a 32-bit int")
        return value
    if kind == "boolean":
        lowered = text.strip().lower()
        if lowered not in ("true", "false", "1", "0", "yes", "no"):
            raise ValueError(f"expected true or false, not '{text}'")
        return lowered in ("true", "1", "yes")
    return text


def check_defines(defines: Mapping[str, str], robots: Mapping[tuple[str, str], Robot],
                  reporter: Reporter, script_file: str) -> None:
    """Every define must name a parameter of a robot kind in use and fit its type."""
    declared: dict[str, list[Parameter]] = {}
    for robot in robots.values():
        for parameter in robot.kind.parameters:
            declared.setdefault(parameter.name, []).append(parameter)
    for name, text in defines.items():
        if name not in declared:
            known = ", ".join(sorted(declared)) or "none"
            reporter.error(f"-D {name}: no robot kind of this script has a parameter "
                           f"'{name}' (parameters: {known})", script_file,
                           code="E0508", fields={"name": name, "known": sorted(declared)})
            continue
        for parameter in declared[name]:
            try:
                convert(parameter.type, text)
            except ValueError as exc:
                reporter.error(f"-D {name}={text}: {exc} (parameter '{name}' is "
                               f"{parameter.type})", script_file, code="E0509")
                break
        embedded = next((p.embed for p in declared[name] if p.embed), "")
        if embedded and text:
            _check_embedded(name, text, embedded, reporter, script_file)


def _check_embedded(name, path, embed, reporter, script_file):
    """The PEM file a parameter names can be read and is what it wants (E0511,
    E0512). A key's lines are never shown: the message says where, the source
    line is not printed."""
    try:
        read_pem(path, embed)
    except OSError as exc:
        reporter.error(f"-D {name}={path}: cannot read the file ({exc.strerror or exc})",
                       script_file, code="E0511", fields={"name": name})
    except PemProblem as problem:
        secret = embed == "private-key"
        reporter.error(f"-D {name}={path}: {problem}", path,
                       0 if secret else problem.line, 0 if secret else problem.col,
                       code="E0512", fields={"name": name})


def value_of(parameter: Parameter, defines: Mapping[str, str]) -> int | bool | str | None:
    """The build-time value of a parameter (define, else default), or None; for a
    parameter that embeds a file (embed=...), the file's PEM text (check_defines
    has checked it)."""
    if parameter.name in defines:
        if parameter.embed and defines[parameter.name]:
            return read_pem(defines[parameter.name], parameter.embed)
        return convert(parameter.type, defines[parameter.name])
    if parameter.default is not None:
        return convert(parameter.type, parameter.default)
    return None
