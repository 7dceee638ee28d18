"""Scenario files: the format of docs/simulator.md, and every mistake reported at its
line, gcc-style, with nothing run."""

from __future__ import annotations

import textwrap

import pytest

from commonlang.diagnostics import CompileError
from commonlang.sim.scenario import load_scenario, parse_duration, parse_time


def scenario_file(tmp_path, text, name="s.toml"):
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return path


def errors(path):
    with pytest.raises(CompileError) as caught:
        load_scenario(path)
    return [(d.line, d.message) for d in caught.value.diagnostics]


@pytest.mark.parametrize("text, ms", [(450, 450.0), (12.5, 12.5), ("450ms", 450.0),
                                      ("1.5s", 1500.0), ("2min", 120000.0), (" 3 s ", 3000.0),
                                      ("0", 0.0)])
def test_times(text, ms):
    assert parse_time(text) == ms


@pytest.mark.parametrize("text", ["-1", -5, "fast", "10 h", True, "1.5.2s"])
def test_bad_times(text):
    with pytest.raises(ValueError):
        parse_time(text)


def test_durations_are_positive_and_bounded():
    assert parse_duration("10s") == 10000.0
    for bad in ("0s", "2h", "61min"):
        with pytest.raises(ValueError):
            parse_duration(bad)


def test_a_full_scenario(tmp_path):
    path = scenario_file(tmp_path, """\
        description = "two kinds"
        duration = "2.5s"

        [inputs]
        bumper = [[0, false], ["450ms", true], [750, false]]
        touch = true

        [inputs.LegoMindstormsEV3]
        distance_cm = [[0, 100], ["1s", 12.5]]

        [start]
        x_mm = 100
        heading_deg = 0
        """)
    scenario = load_scenario(path)
    assert scenario.description == "two kinds"
    assert scenario.duration_ms == 2500.0
    assert scenario.inputs[""]["bumper"].points == ((0.0, False), (450.0, True),
                                                    (750.0, False))
    assert scenario.inputs[""]["bumper"].line == 5
    assert scenario.inputs[""]["touch"].points == ((0.0, True),)
    assert scenario.inputs["LegoMindstormsEV3"]["distance_cm"].points[1] == (1000.0, 12.5)
    assert scenario.scope_lines["LegoMindstormsEV3"] == 8
    assert scenario.start == (100.0, 0.0, 0.0)


def test_toml_syntax_error_has_line_and_column(tmp_path):
    path = scenario_file(tmp_path, """\
        duration = "1s"
        [inputs]
        bumper = [[0, false]]
        touch == true
        """)
    with pytest.raises(CompileError) as caught:
        load_scenario(path)
    (diag,) = caught.value.diagnostics
    assert (diag.file, diag.line, diag.col) == (str(path), 4, 8)   # the second =
    assert diag.message.startswith("malformed scenario (TOML): Invalid value")


def test_toml_error_at_the_end_points_at_the_last_line(tmp_path):
    path = scenario_file(tmp_path, """\
        [inputs]
        bumper = [[0, false]
        """)
    with pytest.raises(CompileError) as caught:
        load_scenario(path)
    (diag,) = caught.value.diagnostics
    assert (diag.line, diag.message) == (
        2, "malformed scenario (TOML): Unclosed array at the end of the file")


def test_every_mistake_at_its_line(tmp_path):
    path = scenario_file(tmp_path, """\
        durration = "1s"
        duration = "forever"

        [inputs]
        bumper = [[0, false], [500, true], [400, false]]
        touch = [[0, {a = 1}]]
        distance_cm = [["soon", 10]]
        gyro = [0, 1]
        Bad_Name = true

        [start]
        z_mm = 3
        x_mm = "left"
        """)
    found = errors(path)
    assert found == [
        (1, "unknown scenario key 'durration' (known: description, duration, inputs, start, "
            "network, arena)"),
        (2, "duration: 'forever' is not a time (write e.g. 450, \"450ms\" or \"1.5s\")"),
        (12, "unknown key 'z_mm' in [start] (known: x_mm, y_mm, heading_deg, radius_mm)"),
        (13, "start.x_mm must be a number"),
        (5, "input 'bumper': times must not go backwards (400 ms after 500 ms)"),
        (6, "input 'touch': a value is true/false, a number or a text, not dict"),
        (7, "input 'distance_cm': entry 1: 'soon' is not a time (write e.g. 450, "
            "\"450ms\" or \"1.5s\")"),
        (8, "input 'gyro': entry 1 must be a [time, value] pair, e.g. [450, true]"),
        (9, "'Bad_Name' is not an input name (lower case letters, digits, _)"),
    ]


def test_sections_nest_one_level(tmp_path):
    path = scenario_file(tmp_path, """\
        [inputs.ShieldBot1.left]
        x = 1
        """)
    assert errors(path) == [(1, "[inputs.ShieldBot1.left]: sections nest one level only "
                                "([inputs.KIND] or [inputs.CONFIGURATION])")]


def test_unreadable_scenario(tmp_path):
    assert errors(tmp_path / "missing.toml")[0][1] == \
        "cannot read scenario: No such file or directory"


def test_network_links(tmp_path):
    path = scenario_file(tmp_path, """
        [network]
        latency = "8ms"
        loss = 0.25
        [network."Follower/EV3_1"]
        jitter = 3
        """)
    scenario = load_scenario(path)
    assert scenario.network == {"": {"latency_ms": 8.0, "loss": 0.25},
                                "Follower/EV3_1": {"jitter_ms": 3.0}}
    assert scenario.network_lines == {"": 2, "Follower/EV3_1": 5}


def test_network_mistakes_at_their_lines(tmp_path):
    path = scenario_file(tmp_path, """
        [network]
        latency = "fast"
        loss = 1.5
        delay = 3
        [network.Follower]
        loss = true
        """)
    assert errors(path) == [
        (3, "[network] latency: 'fast' is not a time (write e.g. 450, \"450ms\" or \"1.5s\")"),
        (4, "[network] loss must be a number from 0 to 1 (the chance that a message is "
            "lost on one hop)"),
        (5, "unknown key 'delay' in [network] (known: latency, jitter, loss)"),
        (7, "[network.Follower] loss must be a number from 0 to 1 (the chance that a "
            "message is lost on one hop)")]
