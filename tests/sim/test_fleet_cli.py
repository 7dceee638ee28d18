"""`colc sim --fleet` from the command line: the issue's "done when" on the shipped
example and scenario, the message sequence chart, and --compare of a file's fleet
set-ups.
"""

from __future__ import annotations

import re

import pytest
from colc_testing import ROOT, run_colc
from sim_testing import SCENARIOS, SIM_FIXTURES

MESSAGES = ROOT / "examples" / "Messages.commonlang"
FLEET_SCENARIO = SCENARIOS / "fleet.toml"
COORDINATOR = "Coordinator/EV3_1"
FOLLOWERS = ("Follower/ShieldBot1", "Follower/EV3_1")


def trace_lines(path):
    return [line for line in path.read_text().splitlines() if not line.startswith("#")]


def first_index(lines, pattern, after=-1):
    for index, line in enumerate(lines):
        if index > after and re.search(pattern, line):
            return index
    raise AssertionError(f"no line matches {pattern!r} after line {after}")


@pytest.fixture(scope="module")
def shipped(tmp_path_factory):
    """The command of the issue's "done when", twice, with the trace written."""
    folder = tmp_path_factory.mktemp("shipped")
    runs = []
    for number in (1, 2):
        trace = folder / f"run{number}.trace"
        done = run_colc("sim", MESSAGES, "--fleet", "--scenario", FLEET_SCENARIO,
                        "--trace", trace, timeout=180)
        assert done.returncode == 0, done.stderr
        runs.append((done.stdout.splitlines(), trace_lines(trace)))
    return runs


def test_done_when_go_drive_and_done(shipped):
    stdout, trace = shipped[0]
    # (the printed times carry their unit: 12.000 ms ...)
    shown = [line.strip().replace(" ms ", " ", 1) for line in stdout]
    go = first_index(shown, rf"^\S+ {COORDINATOR} send fleet/follower \"go\"$")
    for follower in FOLLOWERS:
        heard = first_index(shown, rf"^\S+ {follower} receive fleet/follower \"go\" from "
                                   rf"{COORDINATOR}$", go)
        drives = first_index(shown, rf"^\S+ {follower} meta MoveForward 500$", heard)
        answers = first_index(shown, rf"^\S+ {follower} send fleet/coordinator \"done\"$",
                              drives)
        first_index(shown, rf"^\S+ {COORDINATOR} receive fleet/coordinator \"done\" from "
                           rf"{follower}$", answers)
        # and its wheels really turn after the "go", as the trace's wheel events say
        heard_ms = float(shown[heard].split()[0])
        moving = [line for line in trace if line.split()[1:3] == [follower, "wheel"]
                  and float(line.split()[0]) > heard_ms and
                  float(line.split()[4].removesuffix("mm/s")) > 50]
        assert moving, f"{follower} never drove after the go"
    first_index(shown, rf"^\S+ {COORDINATOR} out \S+ \"follower done, round 1\"$", go)
    assert stdout[0].startswith("colc sim: fleet of 3 robots, seed 0: 6.000 s simulated")


def test_done_when_deterministically(shipped):
    (first_out, first_trace), (second_out, second_trace) = shipped
    # all but the summary's wall-clock time and the trace file's name
    assert first_out[1:-1] == second_out[1:-1]
    assert first_out[-1].endswith("run1.trace") and second_out[-1].endswith("run2.trace")
    assert first_trace == second_trace
    assert len(first_trace) > 1000


def test_a_sequence_chart_of_who_sent_what_to_whom(tmp_path):
    chart = tmp_path / "messages.svg"
    done = run_colc("sim", MESSAGES, "--fleet", "--scenario", FLEET_SCENARIO, "--duration",
                    "3.5s", "--sequence", chart, "-q", timeout=180)
    assert done.returncode == 0, done.stderr
    assert f"colc sim: wrote {chart}" in done.stdout
    svg = chart.read_text()
    assert svg.lstrip().startswith("<?xml") and "<svg" in svg
    for name in (COORDINATOR,) + FOLLOWERS:
        assert name in svg
    # one row per delivery: the go to both followers, their answers, ...
    assert svg.count('fleet/follower "go"') == 2
    assert svg.count('fleet/coordinator "done"') >= 2
    assert "2509.8 -&gt; 2519.8 ms" in svg


def test_a_sequence_chart_shows_lost_messages(tmp_path):
    scenario = tmp_path / "lossy.toml"
    scenario.write_text(FLEET_SCENARIO.read_text() + '\n[network.Follower]\nloss = 1.0\n')
    chart = tmp_path / "lost.png"
    done = run_colc("sim", MESSAGES, "--fleet", "--scenario", scenario, "--duration", "3s",
                    "--sequence", chart, "-q", timeout=180)
    assert done.returncode == 0, done.stderr
    assert chart.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_sequence_needs_a_fleet_and_an_svg_or_png(tmp_path):
    done = run_colc("sim", MESSAGES, "--sequence", tmp_path / "x.svg")
    assert done.returncode == 2
    assert "--sequence draws the messages of a fleet: add --fleet" in done.stderr
    done = run_colc("sim", MESSAGES, "--fleet", "--sequence", tmp_path / "x.pdf")
    assert done.returncode == 1
    assert "--sequence writes .svg or .png files, not 'x.pdf'" in done.stderr
    assert not (tmp_path / "x.pdf").exists()


def test_compare_runs_the_files_fleet_set_ups(tmp_path):
    # set-up 1: the Shield-Bot follower, set-up 2: the EV3 follower; the coordinator
    # is the same EV3 in both, and what it does depends on when the answers come
    done = run_colc("sim", MESSAGES, "--fleet", "--compare", "--scenario", FLEET_SCENARIO,
                    "--duration", "4s", timeout=180)
    lines = done.stdout.splitlines()
    assert lines[0].startswith(f"colc sim: set-up 1: {COORDINATOR}, Follower/ShieldBot1 (")
    assert lines[1].startswith(f"colc sim: set-up 2: {COORDINATOR}, Follower/EV3_1 (")
    compared = [line for line in lines if " in set-up 1 and " in line]
    assert [line.split(" in set-up 1 and ")[0] for line in compared] == [
        f"colc sim: {COORDINATOR} (LegoMindstormsEV3)",
        "colc sim: Follower/ShieldBot1 (ArduinoShieldBot)"]
    # the followers' calls agree until the "go", which reaches the slower-starting
    # Shield-Bot at its own loop's pace
    assert done.returncode == (1 if any(" differ at " in line for line in compared) else 0)
    again = run_colc("sim", MESSAGES, "--fleet", "--compare", "--scenario", FLEET_SCENARIO,
                     "--duration", "4s", timeout=180)
    assert [l for l in again.stdout.splitlines() if "set-up 1 and" in l] == compared


def test_compare_needs_a_script_with_two_targets():
    done = run_colc("sim", SIM_FIXTURES / "FleetMessages.commonlang", "--fleet", "--compare")
    assert done.returncode == 1
    assert "colc sim --fleet --compare needs a script with at least two target pairs" \
        in done.stderr


def test_the_shipped_arena_scenario(tmp_path):
    trace, picture, chart = tmp_path / "a.trace", tmp_path / "a.png", tmp_path / "a.svg"
    done = run_colc("sim", MESSAGES, "--fleet", "--scenario", SCENARIOS / "fleet-arena.toml",
                    "--trace", trace, "--plot", picture, "--sequence", chart, "-q",
                    timeout=180)
    assert done.returncode == 0, done.stderr
    lines = trace_lines(trace)
    go = t_of(next(line for line in lines if line.endswith(f'{COORDINATOR} send '
                                                           f'fleet/follower "go"')))
    contacts = {line.split()[1]: (t_of(line), line.split(" ", 4)[4]) for line in lines
                if " world contact " in line}
    assert set(contacts) == set(FOLLOWERS)
    assert contacts["Follower/EV3_1"][1] == "edge north"
    assert contacts["Follower/ShieldBot1"][1] == "obstacle 1"
    assert all(t_ms > go for t_ms, _ in contacts.values())
    for follower in FOLLOWERS:
        assert any(line.endswith(f'{follower} send fleet/coordinator "done"') for line in lines)
    assert picture.read_bytes()[:4] == b"\x89PNG" and "<svg" in chart.read_text()


def t_of(line):
    return float(line.split()[0])


def test_a_robot_kind_no_simulator_runs_is_refused_at_its_pair(tmp_path):
    script = tmp_path / "Wifi.commonlang"
    script.write_text(MESSAGES.read_text().replace(
        "script Follower targets (ArduinoShieldBot, ShieldBot1)",
        "script Follower targets (ESP8266ShieldBot, ShieldBotWiFi1)"))
    done = run_colc("sim", script, "--fleet")
    assert done.returncode == 1
    assert f"{script}:31:26: error[E0706]: colc sim cannot simulate (ESP8266ShieldBot, " \
           f"ShieldBotWiFi1) of script 'Follower': simavr simulates AVR boards (uno, nano, " \
           f"mega2560), and robot kind 'ESP8266ShieldBot' runs on board 'esp8266'" \
        in done.stderr
    assert "WIFI_SSID" not in done.stderr          # not a build-parameter error first
    # --target leaves it out
    done = run_colc("sim", script, "--fleet", "--target", "Coordinator", "-q")
    assert done.returncode == 0, done.stderr


def test_compare_against_another_scenario(tmp_path):
    # the same fleet twice: under its own scenario, then with a slow follower link,
    # which makes the follower drive 55 ms later (test_fleet.py measures it exactly)
    press = '[inputs.Coordinator]\ntouch = [[0, false], ["1s", true], ["1.2s", false]]\n'
    fast, slow = tmp_path / "fast.toml", tmp_path / "slow.toml"
    fast.write_text('duration = "2.5s"\n' + press)
    slow.write_text('duration = "2.5s"\n' + press + '[network.Follower]\nlatency = "60ms"\n')
    fleet = SIM_FIXTURES / "FleetMessages.commonlang"
    done = run_colc("sim", fleet, "--fleet", "--compare", "--scenario", fast, "--against", slow,
                    timeout=180)
    assert done.returncode == 1, done.stderr
    lines = done.stdout.splitlines()
    assert lines[0].startswith(f"colc sim: set-up 1: {COORDINATOR}, Follower/EV3_1 under "
                               f"fast.toml (")
    assert lines[1].startswith(f"colc sim: set-up 2: {COORDINATOR}, Follower/EV3_1 under "
                               f"slow.toml (")
    follower = next(line for line in lines if line.startswith(
        "colc sim: Follower/EV3_1 (LegoMindstormsEV3) in set-up 1 and Follower/EV3_1 "
        "(LegoMindstormsEV3) in set-up 2 differ at "))
    assert 'MoveForward 500 vs ReceivedMessage "TurnRight"' in follower
    # against itself, everything agrees, to the millisecond
    same = run_colc("sim", fleet, "--fleet", "--compare", "--scenario", fast, "--against", fast,
                    timeout=180)
    assert same.returncode == 0, same.stdout + same.stderr
    agree = [line for line in same.stdout.splitlines() if " agree: " in line]
    assert len(agree) == 2 and all("times at most 0.0 ms apart" in line for line in agree)


def test_against_needs_fleet_compare(tmp_path):
    done = run_colc("sim", MESSAGES, "--fleet", "--against", FLEET_SCENARIO)
    assert done.returncode == 2
    assert "--against SCENARIO goes with --fleet --compare" in done.stderr
