"""The Raspberry Pi in `colc sim --fleet`: examples/Messages.commonlang with a Pi
follower too, four robots of three kinds (the EV3 coordinator; the Shield-Bot in
simavr behind its bridge, an EV3 and the Pi on gpiozero's mock pins as followers)
in one arena. The Pi's own MqttLink talks to the virtual broker through the paho
stand-in; the arena presses its bumper pin and sets its HC-SR04's echo.
"""

from __future__ import annotations

import re

import pytest
from colc_testing import ROOT, run_colc
from robot_library_testing import library_env

MESSAGES = ROOT / "examples" / "Messages.commonlang"
PI = "Follower/ExampleRaspberryPiRobot"
COORDINATOR = "Coordinator/EV3_1"
FOLLOWERS = ("Follower/ShieldBot1", "Follower/EV3_1", PI)
ARENA = """
duration = "4s"
[inputs.Coordinator]
touch = [[0, false], ["2.5s", true], ["2.7s", false]]
[arena]
width_mm = 2000
height_mm = 1500
[start.Coordinator]
x_mm = 300
y_mm = 300
[start."Follower/ShieldBot1"]
x_mm = 1000
y_mm = 300
[start."Follower/EV3_1"]
x_mm = 1600
y_mm = 300
[start."Follower/ExampleRaspberryPiRobot"]
x_mm = 1000
y_mm = 1380
"""


def with_a_pi_follower(folder):
    text, count = re.subn(r"(script Follower targets [^{]*?)\s*\{",
                          r"\1, (RaspberryPi, ExampleRaspberryPiRobot) {",
                          MESSAGES.read_text(), count=1)
    assert count == 1
    path = folder / "Messages.commonlang"
    path.write_text(text)
    return path


@pytest.fixture(scope="module")
def four(pi_site, tmp_path_factory):
    """The four-robot fleet, run twice: (stdout lines, trace lines) each."""
    folder = tmp_path_factory.mktemp("four")
    script = with_a_pi_follower(folder)
    scenario = folder / "arena.toml"
    scenario.write_text(ARENA)
    env = library_env(pi_site)
    runs = []
    for number in (1, 2):
        trace = folder / f"run{number}.trace"
        done = run_colc("sim", script, "--fleet", "--scenario", scenario, "--trace", trace,
                        "-q", env=env, timeout=240)
        assert done.returncode == 0, done.stdout + done.stderr
        runs.append((done.stdout.splitlines(),
                     [line for line in trace.read_text().splitlines()
                      if not line.startswith("#")]))
    return runs


def lines_of(trace, name, source):
    return [line for line in trace if line.split(" ")[1:3] == [name, source]]


def t(line):
    return float(line.split(" ")[0])


def test_four_robots_of_three_kinds_exchange_messages(four):
    stdout, trace = four[0]
    assert stdout[0].startswith("colc sim: fleet of 4 robots, seed 0: 4.000 s simulated")
    assert stdout[4].startswith(f"colc sim: {PI} (RaspberryPi): ")
    [go] = [line for line in lines_of(trace, COORDINATOR, "send") if line.endswith('"go"')]
    for follower in FOLLOWERS:
        heard = [line for line in lines_of(trace, follower, "receive")
                 if line.endswith(f'fleet/follower "go" from {COORDINATOR}')]
        assert heard and t(heard[0]) == pytest.approx(t(go) + 10.0)
        moves = [line for line in lines_of(trace, follower, "meta")
                 if line.endswith("MoveForward 500")]
        assert moves and t(moves[0]) > t(heard[0])
        answers = [line for line in lines_of(trace, follower, "send")
                   if line.endswith('fleet/coordinator "done"')]
        assert answers and t(answers[0]) > t(moves[0])
        got = [line for line in lines_of(trace, COORDINATOR, "receive")
               if line.endswith(f'"done" from {follower}')]
        assert got and t(got[0]) == pytest.approx(t(answers[0]) + 10.0)


def test_the_pi_drives_into_the_wall_of_the_arena(four):
    _, trace = four[0]
    go = next(line for line in lines_of(trace, PI, "receive") if '"go"' in line)
    # its HC-SR04 sees the north wall at the start: 1500 - 1380 mm less its body
    start = next(line for line in lines_of(trace, PI, "input") if " distance_cm " in line)
    assert start.startswith(f"0.000 {PI} input distance_cm 4 (echo pin 18")
    wheels = [line for line in lines_of(trace, PI, "wheel") if t(line) > t(go)]
    assert wheels and "149.7mm/s" in wheels[0]
    contact = lines_of(trace, PI, "world")[0]
    assert contact.endswith("world contact edge north") and t(contact) > t(go)
    assert f"{contact.split()[0]} {PI} input bumper true (pin 27 LOW=true, arena)" in trace


def test_four_robots_run_the_same_twice(four):
    (first_out, first_trace), (second_out, second_trace) = four
    assert first_trace == second_trace
    assert first_out[1:-1] == second_out[1:-1]
