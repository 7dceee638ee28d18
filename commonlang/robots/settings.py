"""A robot configuration checked against the settings its kind declares.

A kind's native code is written for some values of its configuration's constants
and not others: the Shield-Bot counts its queued messages in a byte and keeps the
queue in the Uno's 2 KB of RAM, an EV3 motor must be on a port that exists. When a
configuration assigns a value outside what the kind says it was written for, the
program would fail to compile (an array too large for the board) or, worse, compile
and misbehave; so each `<setting>` of the kind is checked here, at the `<assign>`
that breaks it, before anything is generated. A kind without settings (an original
CommonLang robot file) is not checked: its configurations may assign anything.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from commonlang.diagnostics import Reporter
    from commonlang.robots.model import Robot


def check_settings(robots: Mapping[tuple[str, str], Robot], reporter: Reporter) -> None:
    """Report each configuration constant a kind's <setting> does not allow, and each
    setting a configuration leaves out; each (configuration, setting) once."""
    reported = set()
    for robot in robots.values():
        kind, config = robot.kind, robot.config
        assigned = {constant.name: constant for constant in config.constants}
        for setting in kind.settings:
            if (config.file, setting.name) in reported:
                continue
            problem = _problem(setting, assigned.get(setting.name), config, kind.name)
            if problem is None:
                continue
            reported.add((config.file, setting.name))
            message, file, line = problem
            reporter.error(message, file, line, 0,
                           notes=[f"robot kind '{kind.name}' declares the setting at "
                                  f"{setting.file}:{setting.line}"
                                  + (f": {setting.doc}" if setting.doc else "")],
                           code="E0507", fields={"setting": setting.name})


def _problem(setting, constant, config, kind):
    """(message, file, line) of what is wrong with one setting's value, or None."""
    name = setting.name
    if constant is None:
        bounds = setting.minimum is not None or setting.maximum is not None
        message = (f"robot configuration '{config.name}' does not assign '{name}', which "
                   f"robot kind '{kind}' needs ({_a(setting.type)}"
                   + (f", {_range(setting.minimum, setting.maximum)}" if bounds else "") + ")")
        return message, config.file, config.line
    message = None
    if constant.type != setting.type:
        message = (f"constant '{name}' is {_a(constant.type)} here, but robot kind '{kind}' "
                   f"needs {_a(setting.type)}")
    elif setting.type == "int":
        low, high = setting.minimum, setting.maximum
        if (low is not None and constant.value < low) or \
                (high is not None and constant.value > high):
            message = (f"constant '{name}' = {constant.value} is outside "
                       f"{_range(low, high)}, the values robot kind '{kind}' is written for")
    elif setting.type == "string" and setting.one_of and constant.value not in setting.one_of:
        message = (f"constant '{name}' = '{constant.value}' is not one of "
                   f"{', '.join(setting.one_of)}, the values robot kind '{kind}' takes")
    return None if message is None else (message, constant.file, constant.line)


def _a(type_name):
    return f"an {type_name}" if type_name[0] in "aeiou" else f"a {type_name}"


def _range(low, high) -> str:
    if low is None:
        return f"the range up to {high}"
    if high is None:
        return f"the range from {low} up"
    return f"{low}..{high}"
