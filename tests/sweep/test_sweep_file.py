"""Bad sweep files: every problem in one run, each at its file:line:col with the
line and a caret, exit status 1, never a traceback; wrong usage is exit 2. And
the sweep file's meaning: grids crossed and gone round, seeded draws the same
under any PYTHONHASHSEED, the scenario files written for each run."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import tomllib
from colc_testing import run_colc
from sweep_testing import EXAMPLES, sweep_file

from commonlang.sweep.parameters import grid_points
from commonlang.sweep.sweep_file import load_sweep

SCRIPT = EXAMPLES / "MyScript.commonlang"


def test_every_problem_is_located_with_its_line_and_a_caret(tmp_path):
    sweep = sweep_file(tmp_path, """\
description = "bad"
fleet = "yes"

[parameters]
"network.loss" = { grid = [0.0, 1.5] }
"network.speed" = { grid = [1] }
"start.x_mm" = { uniform = [10] }

[[property]]
no_contact = "ceiling"

[[property]]
called = "X"
within = "soon"
""")
    done = run_colc("sweep", SCRIPT, sweep, "-o", tmp_path / "out")
    assert done.returncode == 1
    assert "Traceback" not in done.stderr
    assert done.stderr == f"""\
{sweep}:2:9: error[E1102]: 'fleet' must be true or false
    2 | fleet = "yes"
      |         ^~~~~
{sweep}:5:18: error[E1103]: parameter 'network.loss': 1.5: loss must be a number from 0 to 1 (the chance a message is lost on one hop)
    5 | "network.loss" = {{ grid = [0.0, 1.5] }}
      |                  ^~~~~~~~~~~~~~~~~~~~~
{sweep}:6:1: error[E1103]: 'network.speed' is not a scenario key a parameter can set: a parameter sets one of: duration, network[.ROBOT].(latency|jitter|loss), start[.ROBOT].(x_mm|y_mm|heading_deg|radius_mm), inputs[.ROBOT].INPUT, arena.obstacles.N.(x_mm|y_mm)
    6 | "network.speed" = {{ grid = [1] }}
      | ^~~~~~~~~~~~~~~
      = note: injected action failures and noise on the arena's own sensor readings have no scenario key yet
{sweep}:7:16: error[E1103]: parameter 'start.x_mm': uniform must be [LOW, HIGH]
    7 | "start.x_mm" = {{ uniform = [10] }}
      |                ^~~~~~~~~~~~~~~~~~
{sweep}:10:14: error[E1104]: no_contact is one of: wall, obstacle, robot, anything
   10 | no_contact = "ceiling"
      |              ^~~~~~~~~
{sweep}:14:10: error[E1104]: within: 'soon' is not a time (write e.g. 450, "450ms" or "1.5s")
   14 | within = "soon"
      |          ^~~~~~
colc: 6 errors
"""
    assert not (tmp_path / "out").exists()           # nothing written, nothing run


def test_malformed_toml_is_located(tmp_path):
    sweep = sweep_file(tmp_path, 'runs = 4\n[parameters\n')
    done = run_colc("sweep", SCRIPT, sweep)
    assert done.returncode == 1
    assert done.stderr.splitlines()[:3] == [
        (f"{sweep}:2:12: error[E1101]: malformed sweep file (TOML): Expected ']' at the end of a "
         f"table declaration"),
        "    2 | [parameters",
        "      |            ^"]


def test_a_property_robot_no_script_has_is_located_at_its_value(tmp_path):
    sweep = sweep_file(tmp_path, 'runs = 2\n\n[[property]]\ncalled = "MoveForward"\n'
                                 'robot = "Nobody"\n')
    done = run_colc("sweep", SCRIPT, sweep, "-o", tmp_path / "out", "--serial")
    assert done.returncode == 1, done.stdout
    first = done.stderr.splitlines()[0]
    assert first.startswith(f"{sweep}:5:9: error[E1104]: property 'called MoveForward by Nobody': "
                            f"robot 'Nobody' is no robot of the scripts")
    assert "Traceback" not in done.stderr


def test_a_base_scenario_with_errors_is_named_at_the_scenario_key(tmp_path):
    (tmp_path / "broken.toml").write_text('duration = "forever"\n')
    sweep = sweep_file(tmp_path, 'scenario = "broken.toml"\n[[property]]\ncalled = "X"\n')
    done = run_colc("sweep", SCRIPT, sweep)
    assert done.returncode == 1
    assert done.stderr.startswith(f"{sweep}:1:12: error[E1102]: the base scenario "
                                  f"{tmp_path / 'broken.toml'} has errors: duration:")


def test_a_script_that_does_not_compile_is_left_out_not_the_sweep(tmp_path):
    broken = tmp_path / "Broken.commonlang"
    alice = (EXAMPLES / "classroom" / "Alice.commonlang").read_text()
    broken.write_text(alice.replace("TurnLeft(90);", "TurnLeft(degrees);"))
    sweep = sweep_file(tmp_path, 'runs = 1\ntarget = "EV3_1"\nduration = "1s"\n'
                                 '[[property]]\ncalled = "MoveForward"\n')
    done = run_colc("sweep", broken, SCRIPT, sweep, "-o", tmp_path / "out", "--serial",
                    timeout=300)
    assert done.returncode == 0, done.stderr
    assert f"{broken}:7:22: error[E0201]: unknown variable 'degrees'" in done.stderr
    assert f"colc sweep: {broken} does not compile; it is left out" in done.stdout
    assert "MyScript.commonlang: called MoveForward 1/1" in done.stdout


def test_wrong_usage_is_exit_2(tmp_path):
    sweep = sweep_file(tmp_path, '[[property]]\ncalled = "X"\n')
    assert run_colc("sweep", sweep).returncode == 2
    assert run_colc("sweep", SCRIPT, sweep, "--workers", "0").returncode == 2
    both = run_colc("sweep", SCRIPT, sweep, "--workers", "2", "--scheduler", "tcp://x:1")
    assert both.returncode == 2


def test_grids_cross_and_runs_go_round_them(tmp_path):
    sweep = load_sweep(sweep_file(tmp_path, """\
runs = 7
[parameters]
"network.loss" = { grid = [0.0, 0.5] }
"network.latency" = { grid = ["5ms", "50ms", "500ms"] }
"start.x_mm" = { uniform = [0, 10] }
[[property]]
called = "X"
"""))
    points = grid_points(sweep.parameters)
    assert points[:4] == [(("network.loss", 0.0), ("network.latency", "5ms")),
                          (("network.loss", 0.0), ("network.latency", "50ms")),
                          (("network.loss", 0.0), ("network.latency", "500ms")),
                          (("network.loss", 0.5), ("network.latency", "5ms"))]
    assert len(points) == 6


DRAWS = """\
import sys
from commonlang.sweep.runs import scenario_files
from commonlang.sweep.sweep_file import load_sweep
for number, seed, shown, path, text in scenario_files(load_sweep(sys.argv[1]), "out"):
    sys.stdout.write(f"{number} {seed} {shown}\\n{path}\\n{text}")
"""


def test_draws_and_scenarios_are_the_same_under_any_hash_seed(tmp_path):
    sweep = sweep_file(tmp_path, """\
scenario = "SCENARIOS/fleet-arena.toml"
runs = 5
seed = 11
[parameters]
"network.loss" = { grid = [0.1, 0.3] }
"start.Coordinator.heading_deg" = { choice = [0, 90, 180] }
"start.x_mm" = { uniform = [0, 100], digits = 2 }
"inputs.Coordinator.touch" = { press = ["1s", "2s"], hold = "100ms" }
"arena.obstacles.1.x_mm" = { integers = [100, 900] }
[[property]]
called = "X"
""")
    outputs = set()
    for hash_seed in ("0", "1", "12345"):
        done = subprocess.run([sys.executable, "-c", DRAWS, str(sweep)], capture_output=True,
                              text=True, env={**os.environ, "PYTHONHASHSEED": hash_seed},
                              check=True)
        outputs.add(done.stdout)
    assert len(outputs) == 1
    text = outputs.pop()
    # the values went where they say: run 1's scenario, read back
    first = text.split("\n", 2)[2].split("\n2 ")[0]
    scenario = tomllib.loads(first)
    assert scenario["network"]["loss"] == 0.1
    assert scenario["start"]["Coordinator"]["heading_deg"] in (0, 90, 180)
    assert 0 <= scenario["start"]["x_mm"] <= 100
    _, pressed, released = scenario["inputs"]["Coordinator"]["touch"]
    assert pressed[1] is True and 1000 <= pressed[0] <= 2000
    assert released == [pressed[0] + 100.0, False]
    x1, y1, x2, y2 = scenario["arena"]["obstacles"][0]
    assert 100 <= x1 <= 900 and (x2 - x1, y1, y2) == (200, 720, 900)   # moved, same box


def test_noise_moves_each_value_of_the_base_timeline_and_keeps_its_times(tmp_path):
    from commonlang.sweep.runs import scenario_files

    (tmp_path / "base.toml").write_text(
        '[inputs.EV3_1]\ndistance_cm = [[0, 100], ["1s", 40], ["2s", 12]]\n')
    sweep = load_sweep(sweep_file(tmp_path, """\
scenario = "base.toml"
runs = 6
[parameters]
"inputs.EV3_1.distance_cm" = { noise = 5 }
[[property]]
called = "X"
"""))
    timelines = [tomllib.loads(text)["inputs"]["EV3_1"]["distance_cm"]
                 for *_, text in scenario_files(sweep, tmp_path / "out")]
    for timeline in timelines:
        assert [t for t, _ in timeline] == [0, "1s", "2s"]
        for (_, value), base in zip(timeline, (100, 40, 12)):
            assert isinstance(value, int) and abs(value - base) <= 5
    assert len({str(t) for t in timelines}) > 1          # the runs differ


def test_noise_on_an_input_the_base_does_not_set_is_located(tmp_path):
    sweep = sweep_file(tmp_path, """\
runs = 2

[parameters]
"inputs.distance_cm" = { noise = 5 }

[[property]]
called = "X"
""")
    done = run_colc("sweep", SCRIPT, sweep, "-o", tmp_path / "out")
    assert done.returncode == 1
    assert done.stderr.startswith(f"{sweep}:4:24: error[E1103]: noise on 'inputs.distance_cm' "
                                  f"needs the base scenario to set that input")
    assert done.stderr.splitlines()[1:3] == [
        '    4 | "inputs.distance_cm" = { noise = 5 }',
        "      |                        ^~~~~~~~~~~~~"]
    assert "Traceback" not in done.stderr


def test_a_scheduler_that_does_not_answer_is_a_clear_error(tmp_path):
    from sweep_testing import free_port

    sweep = sweep_file(tmp_path, 'runs = 1\ntarget = "EV3_1"\n[[property]]\ncalled = "X"\n')
    address = f"tcp://127.0.0.1:{free_port()}"           # nothing listens there
    done = run_colc("sweep", SCRIPT, sweep, "-o", tmp_path / "out", "--scheduler", address,
                    timeout=120)
    assert done.returncode == 1
    assert done.stderr.startswith(f"colc: error[E1106]: cannot reach the Dask scheduler {address}")
    assert "Traceback" not in done.stderr


def test_a_goal_no_script_plans_is_located_at_its_property(tmp_path):
    sweep = sweep_file(tmp_path, 'runs = 1\n\n[[property]]\ngoal = "placed(cup, office)"\n')
    done = run_colc("sweep", SCRIPT, sweep, "-o", tmp_path / "out", "--serial", timeout=300)
    assert done.returncode == 1
    assert done.stderr.startswith(f"{sweep}:3: error[E1104]: property 'goal placed(cup, office)': "
                                  f"no team script of the sweep plans the goal")
    assert "Traceback" not in done.stderr


def test_a_run_the_simulator_cannot_finish_is_a_row_that_says_so(tmp_path):
    """simavr "missing" (COLC_SIMAVR_PREFIX elsewhere): each Shield-Bot run fails in
    the simulator, three times, serially and on Dask alike; the sweep goes on and
    says so, the runs' properties failed at no line."""
    sweep = sweep_file(tmp_path, 'runs = 2\ntarget = "ShieldBot1"\nduration = "1s"\n'
                                 '[[property]]\ncalled = "MoveForward"\n')
    for how in (["--serial"], ["--workers", "1"]):
        out = tmp_path / how[0].strip("-")
        done = run_colc("sweep", SCRIPT, sweep, "-o", out, *how, timeout=300,
                        env={"COLC_SIMAVR_PREFIX": str(tmp_path / "no-simavr")})
        assert done.returncode == 0, done.stderr
        assert "colc sweep: warning: 2 runs could not be simulated" in done.stdout
        runs = json.loads((out / "results.json").read_text())["runs"]
        assert [r["failure"].split(":")[0] for r in runs] == ["not simulated (3 attempts)"] * 2
        assert "simavr's headers are not installed" in runs[0]["failure"]
        assert runs[0]["properties"]["called MoveForward"] == \
            {"passed": False, "t_ms": 0.0, "line": 0, "text": ""}
