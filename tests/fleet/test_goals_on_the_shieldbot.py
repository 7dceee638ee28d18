"""Goals at run time on the Shield-Bot (docs/language.md#goals-at-run-time), with
the real parts: its firmware built with avr-gcc and the real Arduino core, run in
simavr behind the real colc bridge, on a real mosquitto (`colc sim --fleet
--broker`), beside the simulated EV3 running the same script. Both take the goals
`colc goal send` and a plain MQTT client publish, plan them on board and answer:
the same answers, after the same plans driven in the same order."""

from __future__ import annotations

import queue
import subprocess

import paho.mqtt.client as mqtt
from colc_testing import ROOT, colc_command, run_colc

from commonlang.platform.trace import string_literal

SCRIPT = ROOT / "tests" / "fixtures" / "goals" / "TwoRequests.commonlang"
GOALS = "robots/errand/goals"
ANSWERS = GOALS + "/answers"
ROBOTS = ("Errand/EV3_1", "Errand/ShieldBot1")


class Watcher:
    """A real MQTT client that hears the robots' hellos and answers."""

    def __init__(self, port):
        self.heard = queue.Queue()
        subscribed = queue.Queue()
        self.client = mqtt.Client(mqtt.CallbackAPIVersion.VERSION2)
        self.client.on_message = lambda c, u, m: self.heard.put(
            (m.topic, m.payload.decode()))
        self.client.on_subscribe = lambda c, u, mid, reasons, props: subscribed.put(mid)
        self.client.connect("127.0.0.1", port)
        self.client.loop_start()
        _, mid = self.client.subscribe([("robots/errand/hello", 0), (ANSWERS, 0)])
        assert subscribed.get(timeout=10) == mid

    def next(self, topic, seconds=30):
        while True:
            got = self.heard.get(timeout=seconds)
            if got[0] == topic:
                return got[1]

    def both(self, seconds=30) -> list:
        """The next answer of each robot (they are alike: the order does not matter)."""
        return [self.next(ANSWERS, seconds), self.next(ANSWERS, seconds)]

    def close(self):
        self.client.loop_stop()
        self.client.disconnect()


# what a client other than colc goal send may publish, and what both robots answer
BAD = [
    ("goal b1: flying(cup)", "error b1: unknown fact flying"),
    ("goal b2: placed(cup, garden)", "error b2: unknown object garden"),
    ("goal b3: placed(hall, cup)", "error b3: hall is not a item"),
    ("goal b4: at(hall, kitchen)", "error b4: at takes 1 object"),
    ("goal b5: at(hall", "error b5: not a fact: at(hall"),
    ("goal b6: at(hall) &&", "error b6: missing fact"),
    ("goal b7 at(hall)", "error ?: not a goal"),
    ("goal b8!: at(hall)", "error ?: bad id"),
    ("goal abcdefghij: at(hall)", "error ?: id too long"),
    ("goal", "error ?: not a goal"),
    # what the bridge's line protocol escapes, there and back
    ("goal b9: at(h@ll\\)", "error b9: unknown object h@ll\\"),
    # a fact no action makes true: the answer is cut at 32 bytes on every robot
    ("goal u1: path(hall, office)", "given up u1: never holds path(ha"),
    ("goal u2: at(hall) && at(kitchen)", "given up u2: unreachable"),
]


def test_the_shieldbot_and_the_ev3_take_the_same_goals_alike(tmp_path, broker):
    url = f"mqtt://127.0.0.1:{broker.port}"
    watcher = Watcher(broker.port)
    trace = tmp_path / "fleet.trace"
    # (its output to a file: a pipe nobody reads could fill and stop it)
    said = (tmp_path / "sim.out").open("w")
    sim = subprocess.Popen([colc_command(), "sim", str(SCRIPT), "--fleet", "--broker", url,
                            "--duration", "40s", "--trace", str(trace)],
                           stdout=said, stderr=subprocess.STDOUT, text=True)
    try:
        # each robot publishes its hello after its subscriptions reached the broker
        assert [watcher.next("robots/errand/hello", 90) for _ in ROBOTS] == ["ready"] * 2
        sent = run_colc("goal", "send", SCRIPT, "placed(cup, office)", "--broker", url,
                        "--id", "r1", "--wait", "20s", timeout=40)
        assert sent.returncode == 0, sent.stdout + sent.stderr
        assert sent.stdout.splitlines()[-1] == "achieved r1"
        assert watcher.both() == ["achieved r1"] * 2
        # bad goals, one at a time: answered, and the robots go on
        for request, answer in BAD:
            watcher.client.publish(GOALS, request)
            assert watcher.both() == [answer] * 2, request
        # several at once: each robot queues them and answers in their order (below)
        for n in range(3):
            watcher.client.publish(GOALS, f"goal q{n}: flying(cup)")
        assert sorted(watcher.next(ANSWERS) for _ in range(6)) == sorted(
            f"error q{n}: unknown fact flying" for n in range(3) for _ in ROBOTS)
        # a second goal after the first: the cup back to the kitchen, from the office
        back = run_colc("goal", "send", SCRIPT, "placed(cup, kitchen)",
                        "--broker", url, "--id", "r2", "--wait", "20s", timeout=40)
        assert back.stdout.splitlines()[-1] == "achieved r2", back.stdout + back.stderr
        assert watcher.both() == ["achieved r2"] * 2
    finally:
        sim.wait(timeout=180)
        said.close()
        watcher.close()
    assert sim.returncode == 0, (tmp_path / "sim.out").read_text()[-5000:]
    lines = trace.read_text().splitlines()
    plans = {}
    for robot in ROBOTS:
        assert any(f'{robot} receive {GOALS} "goal r1: placed(cup, office)"' in line
                   for line in lines), robot
        plans[robot] = [line.split(" meta ")[1] for line in lines
                        if f"{robot} meta " in line and
                        line.split(" meta ")[1].split()[0] in ("GoTo", "PickUp", "PutDown")]
        answered = [line.split(f" send {ANSWERS} ")[1] for line in lines
                    if f"{robot} send {ANSWERS} " in line]
        expected = ["achieved r1", *[a for _, a in BAD],
                    *[f"error q{n}: unknown fact flying" for n in range(3)], "achieved r2"]
        assert answered == [string_literal(a) for a in expected], robot
    # the plans each made on board, driven in the same order: the cup from the
    # kitchen to the office, then back to the kitchen
    assert plans["Errand/ShieldBot1"] == plans["Errand/EV3_1"] == [
        "GoTo 0 1", "PickUp 4 1", "GoTo 1 2", "PutDown 4 2",
        "PickUp 4 2", "GoTo 2 1", "PutDown 4 1"]


def test_a_request_too_long_for_the_shieldbot_is_a_located_error_and_not_sent():
    result = run_colc("goal", "send", SCRIPT, "placed(cup, office) && at(hall)",
                      "--broker", "mqtt://127.0.0.1:1", "--id", "r1")
    assert result.returncode == 1
    assert "Traceback" not in result.stderr
    assert result.stderr.splitlines()[:3] == [
        "goal:1:24: error[E0665]: the request 'goal r1: ...' takes 40 bytes, more than the "
        "32 bytes a goal may take on the script's robots (their smallest MQTT_PAYLOAD_LIMIT)",
        "    1 | placed(cup, office) && at(hall)",
        "      |                        ^~",
    ]
    assert "nothing was sent" in result.stderr


def test_an_id_too_long_for_the_answers_is_refused():
    result = run_colc("goal", "send", SCRIPT, "at(hall)", "--broker", "mqtt://127.0.0.1:1",
                      "--id", "abcdefghij")
    assert result.returncode == 2
    assert "--id 'abcdefghij': the script's robots take ids of up to 9 characters" in \
        result.stderr
