"""A sweep's results as tables: one row per run (CSV and JSON), and the pass rates
the report draws.

Rows are in the order of the scripts given, then of the run numbers, whatever
order the runs finished in. Every column but `wall_s` is a function of the
sweep file, the scripts and the robot files: the same inputs give the same
bytes, on one worker, on two, or on a cluster.
"""

from __future__ import annotations

import csv
import io
import json
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from commonlang.sweep.runs import RunResult, RunSpec

if TYPE_CHECKING:
    from commonlang.sweep.properties import Property
    from commonlang.sweep.sweep_file import Sweep


@dataclass(frozen=True)
class Row:
    spec: RunSpec
    result: RunResult


def rows(specs: Iterable[RunSpec], results: Iterable[RunResult]) -> list[Row]:
    """[Row] in the specs' order (a result for every spec, or ValueError)."""
    by_run = {(r.script, r.number): r for r in results}
    missing = [s for s in specs if (s.script, s.number) not in by_run]
    if missing:
        raise ValueError(f"{len(missing)} runs have no result (the first: run "
                         f"{missing[0].number} of {missing[0].script})")
    return [Row(spec, by_run[spec.script, spec.number]) for spec in specs]


def header(parameter_keys: Iterable[str], properties: Iterable[Property]) -> list[str]:
    columns = ["run", "script", "seed"] + list(parameter_keys)
    for prop in properties:
        columns += [prop.name, f"{prop.name} t_ms", f"{prop.name} line"]
    return columns + ["passed", "simulated_s", "failure", "wall_s"]


def csv_text(table: Iterable[Row], parameter_keys: Sequence[str],
             properties: Sequence[Property]) -> str:
    """The CSV table: a header, then one line per run."""
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(header(parameter_keys, properties))
    for row in table:
        spec, result = row.spec, row.result
        values = dict(spec.values)
        line = [spec.number, spec.script, spec.seed] + [values[k] for k in parameter_keys]
        for outcome in result.outcomes:
            line += ["pass" if outcome.passed else "fail", f"{outcome.t_ms:.3f}",
                     outcome.line]
        line += [f"{len(properties) - result.failed}/{len(properties)}",
                 f"{result.simulated_ms / 1000:.3f}", result.failure, f"{result.wall_s:.3f}"]
        writer.writerow(line)
    return out.getvalue()


def json_text(sweep: Sweep, table: Iterable[Row], properties: Sequence[Property]) -> str:
    """The JSON table: the sweep, its properties, and one object per run."""
    runs = []
    for row in table:
        spec, result = row.spec, row.result
        runs.append({
            "run": spec.number, "script": spec.script, "seed": spec.seed,
            "parameters": dict(spec.values),
            "properties": {p.name: {"passed": o.passed, "t_ms": round(o.t_ms, 3),
                                    "line": o.line, "text": o.text}
                           for p, o in zip(properties, result.outcomes)},
            "simulated_s": round(result.simulated_ms / 1000, 3),
            "failure": result.failure, "scenario": spec.scenario_file,
            "replay": spec.replay(), "wall_s": result.wall_s})
    document = {"sweep": sweep.file, "description": sweep.description,
                "scenario": sweep.base_file, "fleet": sweep.fleet, "seed": sweep.seed,
                "parameters": [p.key for p in sweep.parameters],
                "properties": [{"name": p.name, "checks": p.describe()}
                               for p in properties],
                "runs": runs}
    return json.dumps(document, indent=1, ensure_ascii=False) + "\n"


def pass_rates(table: Iterable[Row], properties: Sequence[Property],
               by: Callable[[Row], str]) -> dict[tuple[str, str], tuple[int, int]]:
    """{(group, property name): (passed, runs)} with group = by(row)."""
    counts: dict[tuple[str, str], tuple[int, int]] = {}   # (group, property): (passed, runs)
    for row in table:
        for prop, outcome in zip(properties, row.result.outcomes):
            passed, total = counts.get((by(row), prop.name), (0, 0))
            counts[by(row), prop.name] = (passed + outcome.passed, total + 1)
    return counts


def worst(table: Iterable[Row], count: int) -> list[Row]:
    """The `count` rows with the most failed properties (a failed program first,
    then the earliest failure), in that order; none of those that passed all."""
    failing = [row for row in table if row.result.failed or row.result.failure]

    def badness(row: Row) -> tuple[int, int, float, str, int]:
        first = min((o.t_ms for o in row.result.outcomes if not o.passed), default=0.0)
        return (-bool(row.result.failure), -row.result.failed, first, row.spec.script,
                row.spec.number)
    return sorted(failing, key=badness)[:count]
