"""The robot palette: every metamethod the installed robot libraries (and the robot
files next to the script) implement, one block each, with its parameters' types and
the kinds' <doc> texts, read through the same catalog as `colc robots` and the
language server."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from commonlang.robots.catalog import read_catalog
from commonlang.robots.files import search_path

# The palette's robot groups, by what a block does. Robot files say no group, so the
# metamethod's own name decides, by the words robot libraries use: talking to other
# robots first (ReceivedMessage returns a value but is a message), then moving
# (a GoTo that reports whether it arrived still moves), then sensing (a value read,
# or ReadSensors), the rest (lights, logs) is "Do".
_MESSAGE_WORDS = ("message", "publish", "subscribe", "connection", "send", "receive",
                  "broadcast", "mqtt")
_MOVE_WORDS = ("move", "turn", "goto", "drive", "stop", "rotate", "spin", "forward",
               "backward", "pickup", "putdown", "grab", "lift", "delay", "idle", "wait")
GROUPS = ("Move", "Sense", "Messages", "Do")


def group_of(name: str, returns: str) -> str:
    """The palette group of a metamethod (one of GROUPS)."""
    word = name.lower()
    if any(w in word for w in _MESSAGE_WORDS):
        return "Messages"
    if any(w in word for w in _MOVE_WORDS):
        return "Move"
    if returns != "void" or word.startswith(("read", "sense", "measure")):
        return "Sense"
    return "Do"


def palette(script_path: Path) -> dict:
    """{'metamethods': [...] (each with its palette group), 'facts': [...],
    'kinds': {kind: [metamethod names]}, 'configurations': {configuration: kind},
    'problems': [...]} for a script's search
    path. The facts are those the robot kinds' <world> declare (what a world block and
    a goal may say), each with its object types and docs."""
    catalog = read_catalog(search_path(script_path))
    metamethods = []
    for name, offers in catalog.metamethods().items():
        _, impl = offers[0]
        metamethods.append({
            "name": name, "returns": impl.return_type,
            "params": [[t, n] for t, n in impl.params],
            "signature": impl.named_signature,
            "declaration": impl.declaration,
            "docs": [{"kind": e.name, "source": e.source, "doc": i.doc or "",
                      "signature": i.named_signature} for e, i in offers],
            "kinds": [e.name for e, _ in offers],
            "group": group_of(name, impl.return_type)})
    facts: dict[str, dict[str, Any]] = {}      # name -> what the palette shows of it
    for entry in catalog.kinds.values():
        for name, decl in sorted(entry.robot.facts.items()):
            fact = facts.setdefault(name, {"name": name, "types": list(decl.types),
                                           "docs": [], "kinds": []})
            fact["docs"].append({"kind": entry.name, "doc": decl.doc or ""})
            fact["kinds"].append(entry.name)
    return {"metamethods": metamethods, "facts": [facts[n] for n in sorted(facts)],
            "kinds": {name: sorted(e.robot.metamethods) for name, e in catalog.kinds.items()},
            "configurations": {name: e.robot.kind for name, e in catalog.configurations.items()},
            "problems": [d.message for d in catalog.diagnostics]}
