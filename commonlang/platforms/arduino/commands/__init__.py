"""The Arduino platform's commands, registered under `colc.commands`: `colc boards`,
`colc ports` (boards.py), `colc monitor` and `colc bridge`."""

from __future__ import annotations

from typing import TYPE_CHECKING

from commonlang.platforms.arduino.commands import boards, bridge, monitor

if TYPE_CHECKING:
    from commonlang.platform.options import Subcommands


def register(sub: Subcommands) -> None:
    """Add the Arduino platform's subcommands."""
    for module in (boards, bridge, monitor):
        module.register(sub)
