"""Hard-coded network settings and secrets in original bodies, as build parameters.

The fork wrote its Wi-Fi network, password and MQTT broker straight into the kind's
setup code (`ssid = "..."`, `password = "..."`, `mqtt_server = "192.168.1.4"`) and
its helpers (`client.connect("192.168.1.4",1883,60)`). Today such values are
<parameter>s of the robot kind, given with `colc build -D NAME=VALUE` or, on Python
targets, the environment variable COLC_NAME (robots/parameters.py), and never sit in
a robot file. Each literal found is replaced by the parameter's name, with the names
colc's own robots use (WIFI_SSID, WIFI_PASSWORD, MQTT_HOST, MQTT_PORT,
MQTT_USERNAME, MQTT_PASSWORD). A broker's address and port are not secrets: they
keep the old value as the parameter's default, so the robot behaves as before.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from commonlang.robots.migration.bodies import Line

_STRING = r'"(?:[^"\\]|\\.)*"|\'(?:[^\'\\]|\\.)*\''
# `name = "literal"` anywhere on a line (also `const char* name = "..."`, `x.name = ..`)
_ASSIGNED = re.compile(r"\b(?P<name>[A-Za-z_][A-Za-z0-9_]*)(?P<array>\s*\[\s*\])?\s*=\s*"
                       rf"(?P<literal>{_STRING})")
_CONNECT = re.compile(rf"\.(?P<call>connect|connect_async)\(\s*(?P<host>{_STRING})"
                      r"(?:\s*,\s*(?P<port>\d+))?")
_SET_SERVER = re.compile(rf"\.setServer\(\s*(?P<host>{_STRING}|[A-Za-z_]\w*)\s*,\s*"
                         r"(?P<port>\d+)")
_WIFI_BEGIN = re.compile(rf"WiFi\.begin\(\s*(?P<ssid>{_STRING})(?:\s*,\s*"
                         rf"(?P<password>{_STRING}))?")
_PW_SET = re.compile(rf"username_pw_set\(\s*(?P<user>{_STRING})(?:\s*,\s*"
                     rf"(?P<password>{_STRING}))?")
# PubSubClient's connect(id, user, password): the second and third are credentials
_CONNECT_USER = re.compile(rf"\.connect\(\s*(?:{_STRING}|\w+)\s*,\s*(?P<user>{_STRING})"
                           rf"\s*,\s*(?P<password>{_STRING})")


@dataclass(frozen=True)
class Setting:
    """A build parameter migration introduces."""

    name: str
    type: str               # string or int
    secret: bool
    default: str | None     # only for what is not secret
    doc: str


SETTINGS = {
    "WIFI_SSID": Setting("WIFI_SSID", "string", True, None,
                         "name of the WiFi network to join (was hard-coded)"),
    "WIFI_PASSWORD": Setting("WIFI_PASSWORD", "string", True, None,
                             "WiFi passphrase (was hard-coded)"),
    "MQTT_HOST": Setting("MQTT_HOST", "string", False, None,
                         "MQTT broker host name or address"),
    "MQTT_PORT": Setting("MQTT_PORT", "int", False, None, "MQTT broker port"),
    "MQTT_USERNAME": Setting("MQTT_USERNAME", "string", True, None,
                             "MQTT user name (was hard-coded)"),
    "MQTT_PASSWORD": Setting("MQTT_PASSWORD", "string", True, None,
                             "MQTT password (was hard-coded)"),
}


@dataclass(frozen=True)
class Found:
    """A value taken out of a body: which parameter now holds it, and where it was."""

    setting: str
    value: str
    line: int


def setting_for(name: str, context: str = "") -> str | None:
    """The parameter a variable (or assignment word) of this name holds, or None."""
    lowered = name.lower()
    mqtt = any(word in (lowered + " " + context.lower())
               for word in ("mqtt", "broker", "username_pw_set", "client.connect"))
    if "ssid" in lowered:
        return "WIFI_SSID"
    if re.search(r"pass|pwd|psk|secret|token|(^|_)key($|_)|apikey", lowered):
        return "MQTT_PASSWORD" if mqtt else "WIFI_PASSWORD"
    if re.search(r"(^|_)user(name)?($|_)|^user", lowered):
        return "MQTT_USERNAME"
    if re.search(r"mqtt_?server|broker|mqtt_?host|^server$|^host$", lowered):
        return "MQTT_HOST"
    return None


def is_secret_word(word: str) -> bool:
    setting = setting_for(word)
    return setting is not None and SETTINGS[setting].secret


def unquote(literal: str) -> str:
    return literal[1:-1]


def take_settings(lines: Iterable[Line], language: str) -> tuple[list[Line], list[Found]]:
    """Replace hard-coded settings in body lines; returns (lines, [Found])."""
    from commonlang.robots.migration.bodies import Line

    out: list[Line] = []
    found: list[Found] = []
    for line in lines:
        text = line.text

        text = _substitute(text, _WIFI_BEGIN, {"ssid": "WIFI_SSID",
                                               "password": "WIFI_PASSWORD"}, found, line)
        text = _substitute(text, _PW_SET, {"user": "MQTT_USERNAME",
                                           "password": "MQTT_PASSWORD"}, found, line)
        text = _substitute(text, _CONNECT_USER, {"user": "MQTT_USERNAME",
                                                 "password": "MQTT_PASSWORD"}, found, line)
        if language == "python":
            text = _substitute(text, _CONNECT, {"host": "MQTT_HOST", "port": "MQTT_PORT"},
                               found, line)
        else:
            text = _substitute(text, _SET_SERVER, {"host": "MQTT_HOST", "port": "MQTT_PORT"},
                               found, line, only_literals=True)

        def assigned(match, context=text, number=line.number):
            setting = setting_for(match.group("name"), context)
            if setting is None or match.group("array"):
                return match.group()
            found.append(Found(setting, unquote(match.group("literal")), number))
            return match.group()[:match.start("literal") - match.start()] + setting

        text = _ASSIGNED.sub(assigned, text)
        out.append(Line(line.number, text))
    return out, found


def _substitute(text, pattern, groups, found, line, only_literals=False):
    """Replace the named groups of each match of `pattern` by their parameters."""
    pieces, at = [], 0
    for match in pattern.finditer(text):
        spans = []
        for group, setting in groups.items():
            value = match.group(group)
            if value is None:
                continue
            quoted = value[0] in "\"'"
            if only_literals and not quoted and not value.isdigit():
                continue            # a variable: its assignment is found on its own
            spans.append((match.start(group), match.end(group), setting,
                          unquote(value) if quoted else value))
        for start, end, setting, value in sorted(spans):
            pieces.append(text[at:start])
            pieces.append(setting)
            at = end
            found.append(Found(setting, value, line.number))
    pieces.append(text[at:])
    return "".join(pieces)
