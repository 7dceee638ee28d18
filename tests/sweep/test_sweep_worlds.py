"""A sweep on a case it was not designed around: examples/Messages.commonlang's
two EV3 robots (coordinator and follower) on the shipped arena, the arena's box
moved by a parameter into the follower's way or out of it."""

from __future__ import annotations

import json

from colc_testing import run_colc
from sweep_testing import EXAMPLES, sweep_file


def test_an_obstacle_moved_into_the_way_is_touched_and_the_line_says_so(tmp_path):
    sweep = sweep_file(tmp_path, """\
scenario = "SCENARIOS/fleet-arena.toml"
fleet = true
target = "EV3_1"
runs = 2

[parameters]
"arena.obstacles.1.x_mm" = { grid = [900, 1500] }
"start.Follower/EV3_1.y_mm" = { choice = [560] }

[[property]]
name = "follower clear of boxes"
robot = "Follower/EV3_1"
no_contact = "obstacle"

[[property]]
name = "done answered"
robot = "Coordinator"
received = "done"
""")
    done = run_colc("sweep", EXAMPLES / "Messages.commonlang", sweep, "-o", tmp_path / "out",
                    "--serial", timeout=600)
    assert done.returncode == 0, done.stderr
    runs = json.loads((tmp_path / "out" / "results.json").read_text())["runs"]
    away, in_the_way = (run["properties"] for run in runs)
    assert away["follower clear of boxes"]["passed"]
    clear = in_the_way["follower clear of boxes"]
    assert not clear["passed"]
    assert clear["text"] == f"{clear['t_ms']:.3f} Follower/EV3_1 world contact obstacle 1"
    # the follower only drives on the coordinator's go: the contact comes after it
    assert clear["t_ms"] > 2500
    assert away["done answered"]["passed"] and in_the_way["done answered"]["passed"]
    # the line is that of the run's own trace, as the report's worst run shows it
    trace = (tmp_path / "out" / "worst" / "Messages-run-0002.trace").read_text()
    assert trace.split("\n")[clear["line"] - 1] == clear["text"]
