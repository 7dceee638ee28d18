"""The report's plots as inline SVG text: pass rate per script, and pass rate
against each parameter (a value each for grids and choices, ten bins across a
drawn range), one line per property.

matplotlib writes SVG with random ids and the date unless told otherwise; a fixed
hash salt and no date make the same results give the same bytes.
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from types import ModuleType
from typing import TYPE_CHECKING

from commonlang.sim.plot import require_matplotlib
from commonlang.sweep.results import pass_rates

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from commonlang.sweep.parameters import Parameter
    from commonlang.sweep.properties import Property
    from commonlang.sweep.results import Row

BINS = 10


def _pyplot() -> ModuleType:     # matplotlib.pyplot, on the Agg backend
    pyplot = require_matplotlib()
    import matplotlib

    matplotlib.rcParams["svg.hashsalt"] = "colc-sweep"
    return pyplot


def _svg(pyplot: ModuleType, figure: Figure) -> str:
    out = io.StringIO()
    figure.savefig(out, format="svg", bbox_inches="tight", metadata={"Date": None})
    pyplot.close(figure)
    text = out.getvalue()
    return text[text.index("<svg"):]          # inline: no XML prolog or doctype


def scripts_chart(table: Sequence[Row], properties: Sequence[Property], scripts: Sequence[str]
                  ) -> str:
    """Bars: each script's pass rate of each property."""
    pyplot = _pyplot()
    rates = pass_rates(table, properties, lambda row: row.spec.script)
    figure, axes = pyplot.subplots(figsize=(max(4.0, 1.2 * len(scripts) + 2), 3.2), dpi=100)
    width = 0.8 / max(1, len(properties))
    for index, prop in enumerate(properties):
        xs = [n + index * width for n in range(len(scripts))]
        ys = [100.0 * rates[s, prop.name][0] / rates[s, prop.name][1] for s in scripts]
        axes.bar(xs, ys, width, label=prop.name)
    axes.set_xticks([n + 0.4 - width / 2 for n in range(len(scripts))])
    axes.set_xticklabels([s.rsplit("/", 1)[-1] for s in scripts], rotation=20, ha="right",
                         fontsize=8)
    axes.set_ylim(0, 105)
    axes.set_ylabel("runs passed (%)")
    axes.legend(fontsize=7, loc="lower right")
    axes.grid(True, axis="y", linewidth=0.3)
    return _svg(pyplot, figure)


def parameter_groups(parameter: Parameter, table: Sequence[Row]
                     ) -> tuple[list[str], dict[int, str]]:
    """(x labels, {row -> label}): a parameter's values as the x axis."""
    values = [dict(row.spec.values)[parameter.key] for row in table]
    if parameter.kind in ("grid", "choice", "integers") or \
            not all(isinstance(v, (int, float)) for v in values):
        distinct = list(dict.fromkeys(parameter.values)) if parameter.kind in \
            ("grid", "choice") else sorted(set(values), key=str)
        return [str(v) for v in distinct], {id(row): str(v) for row, v in zip(table, values)}
    low, high = min(values), max(values)
    step = (high - low) / BINS or 1.0
    labels = [f"{low + step * (n + 0.5):.4g}" for n in range(BINS)]
    group = {id(row): labels[min(BINS - 1, int((v - low) / step))]
             for row, v in zip(table, values)}
    return labels, group


def parameter_chart(parameter: Parameter, table: Sequence[Row],
                    properties: Sequence[Property]) -> str:
    """Lines: each property's pass rate at each value (or bin) of a parameter."""
    pyplot = _pyplot()
    labels, group = parameter_groups(parameter, table)
    rates = pass_rates(table, properties, lambda row: group[id(row)])
    figure, axes = pyplot.subplots(figsize=(6.0, 3.2), dpi=100)
    for prop in properties:
        points = [(n, 100.0 * rates[label, prop.name][0] / rates[label, prop.name][1])
                  for n, label in enumerate(labels) if (label, prop.name) in rates]
        axes.plot([p[0] for p in points], [p[1] for p in points], marker="o",
                  label=prop.name)
    axes.set_xticks(range(len(labels)))
    axes.set_xticklabels(labels, fontsize=7, rotation=30 if len(labels) > 6 else 0)
    axes.set_xlabel(parameter.key + (" (bin centres)" if parameter.kind in
                                     ("uniform", "press", "noise") else ""))
    axes.set_ylim(-5, 105)
    axes.set_ylabel("runs passed (%)")
    axes.legend(fontsize=7, loc="best")
    axes.grid(True, linewidth=0.3)
    return _svg(pyplot, figure)
