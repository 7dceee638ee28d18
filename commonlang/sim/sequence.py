"""A message sequence chart of a fleet run (`colc sim --fleet --sequence FILE`): one
lifeline per robot, time running down, and an arrow for every message from the
robot that sent it (at the time it left) to each robot that got it (at the time it
arrived), labelled with its topic and payload. A message the network lost is an
arrow that ends in a red cross: half-way to the broker when it was lost on the way
up, short of its receiver when it was lost on the way down.

SVG or PNG, by the file's extension; drawn with matplotlib (`colc[sim]`).
"""

from __future__ import annotations

from pathlib import Path

from commonlang.diagnostics import CompileError, Diagnostic, Severity
from commonlang.messaging.line import escape
from commonlang.sim.plot import require_matplotlib, save_figure
from commonlang.sim.trace import string_literal

FORMATS = ("svg", "png")
_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown")


def chart_format(destination) -> str:
    """'svg' or 'png' from the file name; CompileError otherwise (before a run)."""
    suffix = Path(destination).suffix.lower().lstrip(".")
    if suffix not in FORMATS:
        raise CompileError([Diagnostic(
            Severity.ERROR, f"--sequence writes .svg or .png files, not '{Path(destination).name}'",
            str(destination))])
    return suffix


def arrows(fleet) -> list:
    """(sent_ms, sender, arrived_ms or None, receiver or '', label) of every message,
    by the time it left; a lost one has no arrival (receiver '' if lost on its way
    to the broker)."""
    found = []
    for d in fleet.deliveries:
        found.append((d.sent_ms, d.sender, d.t_ms, d.client, _label(d.topic, d.payload)))
    for lost in fleet.lost:
        found.append((lost.t_ms, lost.sender, None, lost.to, _label(lost.topic, lost.payload)))
    return sorted(found, key=lambda a: (a[0], fleet.names.index(a[1]),
                                        fleet.names.index(a[3]) if a[3] else -1))


def _label(topic, payload):
    return f"{escape(topic, topic=True)} {string_literal(payload)}"


def draw_sequence(fleet, destination, title=""):
    """Write the chart of a FleetRun to `destination` (.svg or .png, atomically)."""
    image_format = chart_format(destination)
    pyplot = require_matplotlib()
    found = arrows(fleet)
    end_s = max(run.end.t_ms for run in fleet.runs) / 1000.0
    height = min(60.0, max(5.0, 1.5 + 0.28 * len(found)))
    figure, axes = pyplot.subplots(figsize=(2.4 * len(fleet.names) + 1.5, height), dpi=100)
    column = {name: index for index, name in enumerate(fleet.names)}
    for name, index in column.items():
        axes.plot([index, index], [0, end_s], color="gray", linewidth=1, linestyle="--")
        axes.text(index, -0.01 * end_s, name, ha="center", va="bottom", fontsize=8,
                  fontweight="bold")
    for sent_ms, sender, arrived_ms, receiver, label in found:
        colour = _COLOURS[column[sender] % len(_COLOURS)]
        x0, y0 = column[sender], sent_ms / 1000.0
        if arrived_ms is None:
            # lost: on the way up (no receiver) half-way to nowhere; on the way down,
            # short of the receiver
            x1 = x0 + 0.35 if not receiver else x0 + 0.8 * (column[receiver] - x0)
            y1 = y0
            axes.annotate("", (x1, y1), (x0, y0),
                          arrowprops=dict(arrowstyle="-", color=colour, linestyle=":"))
            axes.plot([x1], [y1], "x", color="red", markersize=7)
            axes.text(x1, y1, f" lost {label}", fontsize=6, color="red", va="center")
            continue
        x1, y1 = column[receiver], arrived_ms / 1000.0
        if x1 == x0:
            x1 = x0 + 0.15                    # to itself: a little loop to the right
        axes.annotate("", (x1, y1), (x0, y0),
                      arrowprops=dict(arrowstyle="->", color=colour, linewidth=0.9))
        axes.text((x0 + x1) / 2, (y0 + y1) / 2, label, fontsize=6, color=colour,
                  ha="center", va="bottom")
    axes.set_xlim(-0.6, len(fleet.names) - 0.4)
    axes.set_ylim(end_s * 1.01, -0.04 * end_s)
    axes.set_xticks([])
    axes.set_ylabel("simulated time (s)")
    for side in ("top", "right", "bottom"):
        axes.spines[side].set_visible(False)
    axes.set_title(title, fontsize=10)
    save_figure(pyplot, figure, destination, image_format, "the sequence chart")
