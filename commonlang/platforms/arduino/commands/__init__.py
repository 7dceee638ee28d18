"""The Arduino platform's commands, registered under `colc.commands`: `colc boards`,
`colc ports` (boards.py), `colc monitor` and `colc bridge`."""

from commonlang.platforms.arduino.commands import boards, bridge, monitor


def register(sub) -> None:
    """Add the Arduino platform's subcommands."""
    for module in (boards, bridge, monitor):
        module.register(sub)
