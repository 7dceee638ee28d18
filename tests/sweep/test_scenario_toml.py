"""A run's scenario written back as TOML reads back as the same scenario: every
shipped scenario, and the texts and keys TOML must quote."""

from __future__ import annotations

import pytest
import tomllib
from sweep_testing import EXAMPLES

from commonlang.sim.scenario import load_scenario
from commonlang.sweep.scenario_toml import scenario_text

SCENARIOS = sorted((EXAMPLES / "scenarios").glob("*.toml"))


@pytest.mark.parametrize("path", SCENARIOS, ids=[p.name for p in SCENARIOS])
def test_every_shipped_scenario_reads_back_the_same(path, tmp_path):
    data = tomllib.loads(path.read_text(encoding="utf-8"))
    text = scenario_text(data, "a comment\non two lines")
    assert tomllib.loads(text) == data
    copy = tmp_path / path.name
    copy.write_text(text, encoding="utf-8")
    original, again = load_scenario(path), load_scenario(copy)
    assert _meaning(again) == _meaning(original)


def _meaning(scenario):
    """What a scenario says, without where its file says it."""
    inputs = {scope: {name: timeline.points for name, timeline in table.items()}
              for scope, table in scenario.inputs.items()}
    return (inputs, scenario.starts, scenario.network, scenario.arena,
            scenario.duration_ms, scenario.description)


def test_texts_and_keys_that_need_quotes():
    data = {"description": 'a "quoted"\tword, a new\nline, \\ and \u00e9\u2028',
            "start": {"Follower/EV3_1": {"x_mm": 1.5e-7, "y_mm": -3}},
            "inputs": {"Kind.With.Dots": {"touch": [[0, False], ["1.5s", True]]}}}
    assert tomllib.loads(scenario_text(data)) == data


def test_what_a_scenario_cannot_hold_is_refused():
    with pytest.raises(ValueError):
        scenario_text({"duration": float("nan")})
    with pytest.raises(ValueError):
        scenario_text({"inputs": {"touch": None}})
