"""A message sequence chart of a fleet run (`colc sim --fleet --sequence FILE`): one
lifeline per robot, time running down, and an arrow for every message from the
robot that sent it to each robot that got it, labelled with its topic and payload
and, in the margin, when it left and when it arrived. A message the network lost
is a dotted line that ends in a red cross: short of the broker when it was lost on
the way up, short of its receiver when it was lost on the way down.

SVG or PNG, by the file's extension; drawn with matplotlib (`colc[sim]`).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from commonlang.diagnostics import CompileError, Diagnostic, Severity
from commonlang.messaging.line import escape
from commonlang.platform.trace import string_literal
from commonlang.sim.plot import require_matplotlib, save_figure

if TYPE_CHECKING:
    from commonlang.sim.fleet import FleetRun

FORMATS = ("svg", "png")
MAX_ROWS = 400
_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown")


def chart_format(destination: str | Path) -> str:
    """'svg' or 'png' from the file name; CompileError otherwise (before a run)."""
    suffix = Path(destination).suffix.lower().lstrip(".")
    if suffix not in FORMATS:
        raise CompileError([Diagnostic(
            Severity.ERROR, f"--sequence writes .svg or .png files, not '{Path(destination).name}'",
            str(destination), code="E0711")])
    return suffix


def arrows(fleet: FleetRun) -> list[tuple[float, str, float | None, str, str]]:
    """(sent_ms, sender, arrived_ms or None, receiver or '', label) of every message,
    by the time it left; a lost one has no arrival (receiver '' if lost on its way
    to the broker)."""
    found: list[tuple[float, str, float | None, str, str]] = []
    for d in fleet.deliveries:
        found.append((d.sent_ms, d.sender, d.t_ms, d.client, _label(d.topic, d.payload)))
    for lost in fleet.lost:
        found.append((lost.t_ms, lost.sender, None, lost.to, _label(lost.topic, lost.payload)))
    return sorted(found, key=lambda a: (a[0], fleet.names.index(a[1]),
                                        fleet.names.index(a[3]) if a[3] else -1))


def _label(topic, payload) -> str:
    return f"{escape(topic, topic=True)} {string_literal(payload)}"


def draw_sequence(fleet: FleetRun, destination: str | Path, title: str = "") -> None:
    """Write the chart of a FleetRun to `destination` (.svg or .png, atomically).

    Time runs down in the order things happened, one row per delivery (a message
    published to three robots is three rows), so that the messages of a busy
    moment stay apart; the left margin gives each row's times in ms (sent -> got).
    At most MAX_ROWS rows: a note says how many more the trace holds."""
    image_format = chart_format(destination)
    pyplot = require_matplotlib()
    found = arrows(fleet)
    shown = found[:MAX_ROWS]
    rows = max(1, len(shown))
    figure, axes = pyplot.subplots(figsize=(2.6 * len(fleet.names) + 2.0,
                                            1.4 + 0.26 * rows), dpi=100)
    column = {name: index for index, name in enumerate(fleet.names)}
    for name, index in column.items():
        axes.plot([index, index], [-0.5, rows], color="gray", linewidth=1, linestyle="--")
        axes.text(index, -0.7, name, ha="center", va="bottom", fontsize=8,
                  fontweight="bold")
    for row, (sent_ms, sender, arrived_ms, receiver, label) in enumerate(shown):
        colour = _COLOURS[column[sender] % len(_COLOURS)]
        x0 = column[sender]
        if arrived_ms is None:
            # lost on the way up: short of the broker; on the way down: short of
            # its receiver
            x1 = x0 + 0.35 if not receiver else x0 + 0.75 * (column[receiver] - x0)
            axes.plot([x0, x1], [row, row], color=colour, linestyle=":", linewidth=0.9)
            axes.plot([x1], [row], "x", color="red", markersize=7)
            axes.text((x0 + x1) / 2, row - 0.08, f"{label} lost", fontsize=6, color="red",
                      ha="center", va="bottom")
            times = f"{sent_ms:.1f} ms"
        else:
            x1 = column[receiver] if receiver != sender else x0 + 0.2
            axes.annotate("", (x1, row + 0.3), (x0, row),
                          arrowprops={"arrowstyle": "->", "color": colour, "linewidth": 0.9})
            axes.text((x0 + x1) / 2, row + 0.05, label, fontsize=6, color=colour,
                      ha="center", va="bottom")
            times = f"{sent_ms:.1f} -> {arrived_ms:.1f} ms"
        axes.text(-0.55, row, times, fontsize=6, ha="right", va="center", color="dimgray")
    if len(found) > len(shown):
        axes.text(-0.55, rows, f"... {len(found) - len(shown)} more (see --trace)",
                  fontsize=7, ha="right", va="center")
    axes.set_xlim(-1.6, len(fleet.names) - 0.4)
    axes.set_ylim(rows + 0.5, -1.0)
    axes.axis("off")
    axes.set_title(title, fontsize=10, pad=18)
    save_figure(pyplot, figure, destination, image_format, "the sequence chart")
