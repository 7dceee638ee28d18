"""MQTT topic names and topic filters: what MQTT 3.1.1 (§4.7, §1.5.3) and the
brokers robots meet accept.

One set of rules for both places a topic is checked: `colc check` for a constant
topic (robots.lookup.check_parameter_roles), and `colc bridge` at run time for a
topic the board computed. A problem is a short phrase ("'#' must be the last
level"), or None for a usable topic.
"""

from __future__ import annotations

MQTT_STRING_LIMIT = 65535      # bytes: the length field of an MQTT string
LEVEL_LIMIT = 200              # mosquitto refuses topics of more levels


def byte_length(text: str) -> int:
    """How many bytes `text` takes on the wire (UTF-8)."""
    return len(text.encode("utf-8", "surrogatepass"))


def _text_problem(text):
    """What MQTT and its brokers refuse in any topic string (mosquitto disconnects
    a client that sends one, so a bridge would reconnect forever)."""
    if text == "":
        return "it is empty"
    for ch in text:
        code = ord(ch)
        if 0xD800 <= code <= 0xDFFF:
            return f"it holds a lone surrogate (\\u{code:04x}), which is not UTF-8"
        if code < 0x20 or 0x7F <= code <= 0x9F:
            return f"it holds a control character (\\u{code:04x})"
        if 0xFDD0 <= code <= 0xFDEF or (code & 0xFFFF) in (0xFFFE, 0xFFFF):
            return f"it holds a Unicode non-character (\\u{code:04x})"
    if byte_length(text) > MQTT_STRING_LIMIT:
        return f"it is longer than MQTT's {MQTT_STRING_LIMIT} bytes"
    if text.count("/") >= LEVEL_LIMIT:
        return f"it has more than {LEVEL_LIMIT} levels (mosquitto's limit)"
    return None


def filter_problem(text: str) -> str | None:
    """Why `text` is not a valid subscription filter, or None."""
    problem = _text_problem(text)
    if problem:
        return problem
    levels = text.split("/")
    for index, level in enumerate(levels):
        if "#" in level and (level != "#" or index != len(levels) - 1):
            return "'#' must be a whole level, and the last one (as in 'a/#')"
        if "+" in level and level != "+":
            return "'+' must be a whole level (as in 'a/+/b')"
    return None


def topic_problem(text: str) -> str | None:
    """Why `text` cannot be published to, or None."""
    problem = _text_problem(text)
    if problem:
        return problem
    wildcards = [w for w in "+#" if w in text]
    if wildcards:
        return (f"it holds the wildcard {' and '.join(repr(w) for w in wildcards)} "
                "(wildcards are for subscriptions only)")
    return None


def topic_matches(topic_filter: str, topic: str) -> bool:
    """Whether a valid filter matches a valid topic name (MQTT 3.1.1 §4.7): '+' is
    one level, a last '#' the parent level and everything below it, and neither
    matches a first level starting with '$' (the brokers' own topics)."""
    if topic.startswith("$") and topic_filter[:1] in ("+", "#"):
        return False
    wanted, levels = topic_filter.split("/"), topic.split("/")
    for index, level in enumerate(wanted):
        if level == "#":
            return True
        if index >= len(levels) or (level != "+" and level != levels[index]):
            return False
    return len(wanted) == len(levels)
