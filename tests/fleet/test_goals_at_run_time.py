"""Goals at run time (docs/language.md#goals-at-run-time) on a real mosquitto: the
simulated EV3 (`colc sim --fleet --broker`: the generated program with the real
python-ev3dev2 on a fake sysfs) takes goals sent with `colc goal send`, plans them
on board and answers; a bad goal from another client is answered with an error and
the robot goes on; an unreachable one is given up."""

from __future__ import annotations

import queue
import subprocess

import paho.mqtt.client as mqtt

from colc_testing import ROOT, colc_command, run_colc

SCRIPT = ROOT / "tests" / "fixtures" / "goals" / "Requests.commonlang"
GOALS = "robots/errand/goals"


class Watcher:
    """A real MQTT client that hears the robot's hello and answers."""

    def __init__(self, port):
        self.heard = queue.Queue()
        subscribed = queue.Queue()
        self.client = mqtt.Client(mqtt.CallbackAPIVersion.VERSION2)
        self.client.on_message = lambda c, u, m: self.heard.put(
            (m.topic, m.payload.decode()))
        self.client.on_subscribe = lambda c, u, mid, reasons, props: subscribed.put(mid)
        self.client.connect("127.0.0.1", port)
        self.client.loop_start()
        _, mid = self.client.subscribe([("robots/errand/hello", 0), (GOALS + "/answers", 0)])
        assert subscribed.get(timeout=10) == mid

    def next(self, topic, seconds=30):
        while True:
            got = self.heard.get(timeout=seconds)
            if got[0] == topic:
                return got[1]

    def close(self):
        self.client.loop_stop()
        self.client.disconnect()


def test_goals_sent_at_run_time_are_planned_on_board_and_answered(tmp_path, broker):
    url = f"mqtt://127.0.0.1:{broker.port}"
    watcher = Watcher(broker.port)
    trace = tmp_path / "fleet.trace"
    sim = subprocess.Popen([colc_command(), "sim", str(SCRIPT), "--fleet", "--broker", url,
                            "--duration", "25s", "--trace", str(trace)],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        # the robot publishes its hello after its subscriptions reached the broker
        assert watcher.next("robots/errand/hello", 60) == "ready"
        sent = run_colc("goal", "send", SCRIPT, "placed(cup, office) && at(hall)",
                        "--broker", url, "--id", "r1", "--wait", "20s", timeout=40)
        assert sent.returncode == 0, sent.stdout + sent.stderr
        assert sent.stdout.splitlines()[-1] == "achieved r1"
        assert watcher.next(GOALS + "/answers") == "achieved r1"
        # goals colc goal send would refuse, from another client: answered, not fatal
        watcher.client.publish(GOALS, "goal b1: flying(cup)")
        assert watcher.next(GOALS + "/answers") == "error b1: unknown fact flying"
        watcher.client.publish(GOALS, "goal b2: placed(cup, garden)")
        assert watcher.next(GOALS + "/answers") == "error b2: unknown object garden"
        watcher.client.publish(GOALS, "goal b3: placed(hall, cup)")
        assert watcher.next(GOALS + "/answers") == "error b3: hall is not a item"
        # no way leads to the attic
        lost = run_colc("goal", "send", SCRIPT, "placed(cup, attic)", "--broker", url,
                        "--id", "u1", "--wait", "20s", timeout=40)
        assert lost.returncode == 1
        assert lost.stdout.splitlines()[-1].startswith("given up u1: ")
        assert watcher.next(GOALS + "/answers").startswith("given up u1: ")
        # two facts no run of actions makes true together: the search finds no way
        both = run_colc("goal", "send", SCRIPT, "at(hall) && at(kitchen)", "--broker", url,
                        "--id", "u2", "--wait", "20s", timeout=40)
        assert both.stdout.splitlines()[-1] == "given up u2: unreachable"
        assert both.returncode == 1
        assert watcher.next(GOALS + "/answers") == "given up u2: unreachable"
        # a request over the EV3's payload limit (1024 bytes) is never read
        too_long = "goal big: " + " && ".join(["at(hall)"] * 120)
        assert len(too_long) > 1024
        watcher.client.publish(GOALS, too_long)
        # and the robot still works: the cup back to the kitchen, the next answer
        back = run_colc("goal", "send", SCRIPT, "placed(cup, kitchen)", "--broker", url,
                        "--id", "r2", "--wait", "20s", timeout=40)
        assert back.stdout.splitlines()[-1] == "achieved r2", back.stdout + back.stderr
        assert watcher.next(GOALS + "/answers") == "achieved r2"
    finally:
        out, err = sim.communicate(timeout=120)
        watcher.close()
    assert sim.returncode == 0, out + err
    lines = trace.read_text().splitlines()
    robot = "Errand/EV3_1"
    assert any(f'{robot} receive {GOALS} "goal r1: placed(cup, office) && at(hall)"' in line
               for line in lines)
    # the plan it made on board, driven: the cup from the kitchen to the office
    calls = [line.split(" meta ")[1] for line in lines if f"{robot} meta " in line and
             line.split(" meta ")[1].split()[0] in ("GoTo", "PickUp", "PutDown")]
    assert calls[:6] == ["GoTo 0 1", "PickUp 4 1", "GoTo 1 2", "PutDown 4 2", "GoTo 2 1",
                         "GoTo 1 0"]
    assert any(f"{robot} out stderr" in line and
               f"ignored a message of {len(too_long)} bytes on {GOALS} (limit 1024)" in line
               for line in lines)
    said = [line for line in lines if f"{robot} meta Log " in line]
    assert any('"colc goal received: goal r1: placed(cup, office) && at(hall)"' in line
               for line in said)
    for answer in ("achieved r1", "error b2: unknown object garden", "achieved r2"):
        assert any(f'"colc goal answered: {answer}"' in line for line in said), answer
        assert any(f'{robot} send {GOALS}/answers "{answer}"' in line for line in lines)


def test_a_goal_that_does_not_fit_the_world_is_a_located_error_and_not_sent():
    result = run_colc("goal", "send", SCRIPT, "placed(cup, ofice) && at(cup",
                      "--broker", "mqtt://127.0.0.1:1")
    assert result.returncode == 1
    assert "Traceback" not in result.stderr
    assert result.stderr.splitlines()[:3] == [
        "goal:1:23: error[E0664]: 'at(cup' is not a fact",
        "    1 | placed(cup, ofice) && at(cup",
        "      |                       ^~~~~~",
    ]
    assert "goal:1:13: error[E0612]: unknown world object 'ofice'" in result.stderr
    assert "nothing was sent" in result.stderr


def test_a_script_without_goals_from_is_said():
    result = run_colc("goal", "send", ROOT / "examples" / "Delivery.commonlang",
                      "at(hall)", "--target", "Delivery")
    assert result.returncode == 2
    assert "script 'Delivery' of" in result.stderr
    assert "takes no goals at run time" in result.stderr


def test_a_broker_nobody_answers_is_said(tmp_path):
    from mqtt_broker import free_port

    result = run_colc("goal", "send", SCRIPT, "at(kitchen)", "--broker",
                      f"mqtt://127.0.0.1:{free_port()}")
    assert result.returncode == 1
    assert "colc goal: cannot reach the broker" in result.stdout
    assert "Traceback" not in result.stderr
