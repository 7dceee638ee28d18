"""`colc sim --fleet` in an arena (sim/world.py): walls, obstacles and the robots'
bodies on one floor. Two rovers (an EV3 on python-ev3dev2 and a Shield-Bot in
simavr, tests/sim/fixtures/ArenaRovers.commonlang) drive until their bumpers touch
something: each other, a wall or an obstacle. The world presses the bumpers (the
EV3's touch sensor through its sysfs, the Shield-Bot's whisker pins through the
harness), stops the bodies at the contact and reads the EV3's distance sensor.
"""

from __future__ import annotations

import math

import pytest
from colc_testing import run_colc
from sim_testing import SIM_FIXTURES

from commonlang.diagnostics import CompileError
from commonlang.sim.fleet import simulate_fleet
from commonlang.sim.scenario import load_scenario

ROVERS = SIM_FIXTURES / "ArenaRovers.commonlang"
EV3, SHIELDBOT = "Rover/EV3_1", "Rover/ShieldBot1"
FACING = """
duration = "{duration}"
[arena]
width_mm = 1000
height_mm = 600
{arena}
[start."Rover/EV3_1"]
x_mm = 200
y_mm = 300
heading_deg = 0
[start."Rover/ShieldBot1"]
x_mm = {shieldbot_x}
y_mm = 300
heading_deg = {shieldbot_heading}
"""


def arena(tmp_path, name="arena.toml", duration="3s", arena="", shieldbot_x=800,
          shieldbot_heading=180, extra=""):
    path = tmp_path / name
    path.write_text(FACING.format(duration=duration, arena=arena, shieldbot_x=shieldbot_x,
                                  shieldbot_heading=shieldbot_heading) + extra,
                    encoding="utf-8")
    return path


def events(fleet, name, source, event_name=None):
    run = fleet.runs[fleet.names.index(name)]
    return [e for e in run.events if e.source == source and
            (event_name is None or e.name == event_name)]


def said(fleet, name, text):
    return [e for e in events(fleet, name, "out") if text in e.detail]


def pose_at(fleet, name, t_ms):
    poses = fleet.runs[fleet.names.index(name)].path()
    return min(poses, key=lambda p: abs(p.t_ms - t_ms))


@pytest.fixture(scope="module")
def facing(tmp_path_factory):
    return simulate_fleet(ROVERS, arena(tmp_path_factory.mktemp("facing")))


def test_two_rovers_bump_into_each_other(facing):
    [ev3_contact] = events(facing, EV3, "world", "contact")
    [shieldbot_contact] = events(facing, SHIELDBOT, "world", "contact")
    assert ev3_contact.detail == f"robot {SHIELDBOT}"
    assert shieldbot_contact.detail == f"robot {EV3}"
    assert ev3_contact.t_ms == shieldbot_contact.t_ms > 500
    touch = events(facing, EV3, "input", "touch")
    assert [(e.t_ms, e.detail.split()[0]) for e in touch][:1] == [(ev3_contact.t_ms, "true")]
    whiskers = {e.name for e in events(facing, SHIELDBOT, "input")
                if e.t_ms == ev3_contact.t_ms and e.detail.startswith("true")}
    assert whiskers == {"left_whisker", "right_whisker"}      # head on: both
    # each program reads its bumper on its next loop, says so and backs off
    for name in (EV3, SHIELDBOT):
        [bumped] = said(facing, name, "bumped")
        assert ev3_contact.t_ms < bumped.t_ms < ev3_contact.t_ms + 60
        backing = [c for c in facing.runs[facing.names.index(name)].calls
                   if c.name == "MoveBackward"]
        assert backing and backing[0].t_ms > bumped.t_ms
    # the bodies touch there: centres a radius and a radius apart (0.7 x the tracks
    # of 159 and 106 mm), and neither went through the other
    a, b = pose_at(facing, EV3, ev3_contact.t_ms), pose_at(facing, SHIELDBOT, ev3_contact.t_ms)
    assert math.hypot(a.x_mm - b.x_mm, a.y_mm - b.y_mm) == pytest.approx(0.7 * (159 + 106),
                                                                          abs=2.0)
    for t_ms in range(0, 3000, 20):
        a, b = pose_at(facing, EV3, t_ms), pose_at(facing, SHIELDBOT, t_ms)
        assert a.x_mm < b.x_mm - 0.7 * (159 + 106) + 1.0


def test_the_distance_sensor_sees_the_other_rover_come_closer(facing):
    readings = [(e.t_ms, float(e.detail.split()[0])) for e in
                events(facing, EV3, "input", "distance_cm")]
    # at the start: 600 mm between the centres, less both bodies
    assert readings[0] == (0.0, round((600 - 0.7 * (159 + 106)) / 10))
    before = [cm for t, cm in readings if t <= events(facing, EV3, "world", "contact")[0].t_ms]
    assert before == sorted(before, reverse=True) and before[-1] == 0.0
    assert len(before) > 20


def test_an_arena_run_is_deterministic(tmp_path, facing):
    again = simulate_fleet(ROVERS, arena(tmp_path))
    assert again.lines() == facing.lines()


def test_a_wall_stops_a_rover_and_presses_its_whiskers(tmp_path):
    # the Shield-Bot alone, heading for the east wall
    fleet = simulate_fleet(ROVERS, arena(tmp_path, shieldbot_x=700, shieldbot_heading=0),
                           only=SHIELDBOT)
    [contact] = events(fleet, SHIELDBOT, "world", "contact")
    assert contact.detail == "edge east"
    assert said(fleet, SHIELDBOT, "bumped")[0].t_ms > contact.t_ms
    radius = 0.7 * 106
    path = fleet.runs[0].path()
    assert max(p.x_mm for p in path) == pytest.approx(1000 - radius, abs=1.0)
    assert pose_at(fleet, SHIELDBOT, contact.t_ms).x_mm == pytest.approx(1000 - radius, abs=1.0)


def test_an_obstacle_is_in_the_way(tmp_path):
    fleet = simulate_fleet(ROVERS, arena(tmp_path, arena="obstacles = [[400, 200, 500, 400]]"),
                           only=EV3)
    [contact] = events(fleet, EV3, "world", "contact")
    assert contact.detail == "obstacle 1"
    assert pose_at(fleet, EV3, contact.t_ms).x_mm == pytest.approx(400 - 0.7 * 159, abs=1.0)


def test_an_input_the_scenario_sets_is_left_to_the_scenario(tmp_path):
    # the EV3's touch sensor never pressed: it pushes against the other rover
    held = arena(tmp_path, extra='[inputs."Rover/EV3_1"]\ntouch = false\n')
    fleet = simulate_fleet(ROVERS, held)
    assert events(fleet, EV3, "world", "contact")
    assert not events(fleet, EV3, "input", "touch")
    assert not said(fleet, EV3, "bumped")
    assert said(fleet, SHIELDBOT, "bumped")


def test_the_arena_in_the_scenario_format(tmp_path):
    path = tmp_path / "walls.toml"
    path.write_text('[arena]\nwidth_mm = 100\nheight_mm = 50\nwalls = [[50, 0, 50, 20]]\n'
                    'obstacles = [[10, 10, 20, 20]]\n'
                    '[start]\nradius_mm = 9\n[start.Rover]\nx_mm = 30\n', encoding="utf-8")
    scenario = load_scenario(path)
    assert scenario.arena.walls[-1] == (50.0, 0.0, 50.0, 20.0)
    assert scenario.arena.wall_names == ("edge south", "edge east", "edge north",
                                         "edge west", "wall 1")
    assert scenario.arena.boxes == ((10.0, 10.0, 20.0, 20.0),)
    assert scenario.start_of(("", "ArduinoShieldBot", "ShieldBot1", "Rover")) == \
        (30.0, 0.0, 90.0, 9.0)


def test_mistakes_in_an_arena_at_their_lines(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text('[arena]\nwidth_mm = 100\nwalls = [[1, 2, 3]]\n'
                    'obstacles = [[5, 5, 1, 1]]\ndoors = 2\n'
                    '[start.Rover]\nradius_mm = 0\n', encoding="utf-8")
    with pytest.raises(CompileError) as caught:
        load_scenario(path)
    found = [(d.line, d.message) for d in caught.value.diagnostics]
    assert found == [
        (7, "[start.Rover] radius_mm must be more than 0"),
        (5, "unknown key 'doors' in [arena] (known: width_mm, height_mm, walls, obstacles)"),
        (2, "[arena] width_mm and height_mm go together, both numbers above 0 (the walls "
            "round the floor from (0, 0))"),
        (3, "[arena] walls: entry 1 must be [x1, y1, x2, y2] (a wall from one end to the "
            "other), in mm"),
        (4, "[arena] obstacles: entry 1 must have x_min < x_max and y_min < y_max"),
    ]


def test_a_start_for_no_robot_is_an_error(tmp_path):
    bad = arena(tmp_path, extra='[start.Lander]\nx_mm = 1\n')
    done = run_colc("sim", ROVERS, "--fleet", "--scenario", bad)
    assert done.returncode == 1
    assert f"{bad}:15: error[E0703]: [start.Lander] names no robot of the fleet" in done.stderr


def test_a_single_run_says_it_leaves_the_arena_out(tmp_path):
    done = run_colc("sim", ROVERS, "--target", EV3, "--scenario", arena(tmp_path), "-q")
    assert done.returncode == 0, done.stderr
    assert "warning[W0701]: the scenario's [arena] is simulated only with colc sim --fleet" \
        in done.stderr


def test_cli_plots_the_arena(tmp_path):
    picture = tmp_path / "rovers.png"
    done = run_colc("sim", ROVERS, "--fleet", "--scenario", arena(tmp_path), "--plot",
                    picture, "-q")
    assert done.returncode == 0, done.stderr
    assert picture.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert f"colc sim: wrote {picture}" in done.stdout
