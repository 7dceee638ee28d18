"""A picture of simulated runs: each robot's path from the differential-drive model,
with its start, its end and the scenario's input events (a whisker hit) marked.

matplotlib is an optional extra (`pip install 'colc[sim]'`); without it,
`require_matplotlib` raises a MissingExtra (extras.py) naming the extra to install.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Sequence
from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING

from commonlang.diagnostics import CompileError, Diagnostic, Severity
from commonlang.platform.drive_model import pose_at

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from commonlang.sim.simulator import SimRun
    from commonlang.sim.world import Arena

_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown")


def require_matplotlib(needed_for: str = "--plot") -> ModuleType:   # matplotlib.pyplot
    """The pyplot module, on the file-only Agg backend; MissingExtra when missing."""
    from commonlang.platform.extras import MissingExtra, message

    try:
        import matplotlib
    except ImportError:
        raise MissingExtra(message("matplotlib", needed_for), "matplotlib",
                           code="E0711") from None
    matplotlib.use("Agg")
    import matplotlib.pyplot as pyplot

    return pyplot


def plot_runs(runs: Sequence[SimRun], destination: str | Path, title: str = "",
              arena: Arena | None = None, radii: Sequence[float] | None = None) -> None:
    """Draw the path of every SimRun into the PNG `destination` (written atomically),
    on the fleet's arena (world.Arena: walls and obstacles) when given, with each
    robot's body (a disc of radii[i] mm) at its start and end."""
    pyplot = require_matplotlib()
    figure, axes = pyplot.subplots(figsize=(7, 7), dpi=100)
    if arena is not None:
        _draw_arena(axes, arena)
    legended: set[str] = set()                 # marker kinds already in the legend
    for index, sim_run in enumerate(runs):
        colour = _COLOURS[index % len(_COLOURS)]
        poses = sim_run.path()
        xs, ys = [p.x_mm for p in poses], [p.y_mm for p in poses]
        axes.plot(xs, ys, color=colour, linewidth=1.5, label=sim_run.label)
        axes.plot(xs[:1], ys[:1], "o", color=colour, markersize=7)
        axes.plot(xs[-1:], ys[-1:], marker=(3, 0, poses[-1].heading_deg - 90),
                  color=colour, markersize=11, linestyle="none")
        if radii is not None:
            from matplotlib.patches import Circle

            for pose, style in ((poses[0], ":"), (poses[-1], "-")):
                axes.add_patch(Circle((pose.x_mm, pose.y_mm), radii[index], fill=False,
                                      edgecolor=colour, linestyle=style, linewidth=0.8))
        _mark_inputs(axes, sim_run, poses, colour, legended)
    axes.set_aspect("equal", adjustable="datalim")
    axes.set_xlabel("x (mm)")
    axes.set_ylabel("y (mm)")
    axes.grid(True, linewidth=0.3)
    axes.set_title(title, fontsize=10)
    axes.legend(loc="best", fontsize=8)
    save_figure(pyplot, figure, destination, "png", "the plot")


def save_figure(pyplot: ModuleType, figure: Figure, destination: str | Path, image_format: str,
                what: str) -> None:
    """Write a figure to `destination` atomically (a temporary file, then a rename)."""
    destination = Path(destination)
    temporary = None
    try:
        destination.parent.mkdir(parents=True, exist_ok=True)
        fd, temporary = tempfile.mkstemp(prefix=f".{destination.name}.",
                                         suffix=f".{image_format}", dir=destination.parent)
        os.close(fd)
        figure.savefig(temporary, format=image_format, bbox_inches="tight")
        os.replace(temporary, destination)
        temporary = None
    except OSError as exc:
        raise CompileError([Diagnostic(Severity.ERROR,
                                       f"cannot write {what}: {exc.strerror}",
                                       str(destination), code="E0006")])
    finally:
        pyplot.close(figure)
        if temporary is not None and os.path.exists(temporary):
            os.unlink(temporary)


def _draw_arena(axes, arena) -> None:
    """Walls as thick grey lines, obstacles as hatched grey boxes."""
    from matplotlib.patches import Rectangle

    for x1, y1, x2, y2 in arena.walls:
        axes.plot([x1, x2], [y1, y2], color="dimgray", linewidth=3, solid_capstyle="butt")
    for index, (x1, y1, x2, y2) in enumerate(arena.boxes):
        axes.add_patch(Rectangle((x1, y1), x2 - x1, y2 - y1, facecolor="lightgray",
                                 edgecolor="dimgray", hatch="//"))
        axes.annotate(arena.box_names[index], ((x1 + x2) / 2, (y1 + y2) / 2), fontsize=7,
                      ha="center", va="center", color="dimgray")


def _mark_inputs(axes, sim_run, poses, colour, labelled) -> None:
    """An X where a boolean input turned true (labelled with its names and time, one
    label for inputs that changed together, like a bumper's two whiskers), an x
    where it turned false, a diamond where a number input changed (labelled with
    its value)."""
    changes: dict[tuple[float, str], list[str]] = {}   # (t_ms, state) -> labels
    for event in sim_run.events:
        if event.source != "input" or event.t_ms <= 0:
            continue
        value = event.detail.split(" ", 1)[0]
        state = value if value in ("true", "false") else "value"
        if state == "value" and event.detail.endswith(", arena)"):
            continue               # a distance the arena reads all the time: its path says it
        label = event.name if state != "value" else f"{event.name} {value}"
        changes.setdefault((event.t_ms, state), []).append(label)
    styles = {"true": ("X", 10, "input on"), "false": ("x", 6, "input off"),
              "value": ("D", 6, "input value")}
    for (t_ms, state), names in sorted(changes.items()):
        pose = pose_at(poses, t_ms)
        marker, size, text = styles[state]
        label = text if state not in labelled else None
        labelled.add(state)
        axes.plot([pose.x_mm], [pose.y_mm], marker, color=colour, markersize=size,
                  linestyle="none", label=label)
        if state != "false":
            axes.annotate(f"{', '.join(names)} {t_ms / 1000:.2f} s", (pose.x_mm, pose.y_mm),
                          textcoords="offset points", xytext=(6, 6), fontsize=7,
                          color=colour)
