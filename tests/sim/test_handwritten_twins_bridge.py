"""The hand-written twins of the messaging examples (bench/handwritten/MessagesByHand,
RelayByHand) behave like the programs colc generates for them, messages included,
so that bench/bench_firmware.py compares the sizes of two programs that do the same.

Each pair runs in a simulated fleet (colc sim --fleet's lockstep): the firmware in
simavr, on the other end of its serial line the real `colc bridge` logic, and the
virtual broker between it and the other robots. The generated program (untraced,
as `colc build` writes it) and the twin run the same fleet, once each; they must
make the same wheel moves, send the same protocol lines to the bridge (polls,
subscriptions, publications) and publish the same messages, all at the same times
within the 2 ms of docs/language.md#time (polls: the same ones at the same pace;
when exactly each goes is the service layer's own business).

- Messages: the Follower (the Shield-Bot's script), commanded by an EV3 that
  publishes on a fixed schedule (not on the Follower's answers, so that the run
  does not depend on itself): "go", "TurnRight", then, while it turns, a payload
  it does not act on and two more commands, which wait in its queue.
- Relay: the team plan's two parts, the Shield-Bot's (generated or the twin)
  handing the cup on to the EV3's (generated), through the broker.
"""

from __future__ import annotations

import dataclasses
import re

import pytest
from colc_testing import ROOT
from sim_testing import SCENARIOS
from timing_testing import SERVO_DEAD_US, TOLERANCE_MS

from commonlang.driver import CompileOptions, compile_file
from commonlang.sim.fleet import plan_fleet, run_fleet

HANDWRITTEN = ROOT / "bench" / "handwritten"

# The Coordinator of examples/Messages.commonlang replaced by a commander on a
# schedule; the Follower kept as it is, on the Shield-Bot only.
COMMANDER = """script Coordinator targets (LegoMindstormsEV3, EV3_1) {
    int round = 0;

    void setup() {
        StartConnection();
    }

    void loop() {
        StartConnection();
        Delay(100);
        round++;
        if (round == 13) {
            Publish("fleet/follower", "go");
        }
        if (round == 20) {
            Publish("fleet/follower", "TurnRight");
        }
        if (round == 23) {
            Publish("fleet/follower", "not for me");
            Publish("fleet/follower", "TurnRight");
            Publish("fleet/follower", "go");
        }
    }
}

"""


def _messages_script(tmp_path):
    text = (ROOT / "examples" / "Messages.commonlang").read_text(encoding="utf-8")
    start, follower = text.index("script Coordinator"), text.index("script Follower")
    text = text[:start] + COMMANDER + text[follower:]
    text = text.replace("script Follower targets (ArduinoShieldBot, ShieldBot1), "
                        "(LegoMindstormsEV3, EV3_1)",
                        "script Follower targets (ArduinoShieldBot, ShieldBot1)")
    assert "script Follower targets (ArduinoShieldBot, ShieldBot1) {" in text
    script = tmp_path / "Messages.commonlang"
    script.write_text(text, encoding="utf-8")
    scenario = tmp_path / "commanded.toml"
    scenario.write_text('description = "commands on a schedule"\nduration = "4s"\n'
                        '[network]\nlatency = "5ms"\n', encoding="utf-8")
    return script, scenario


CASES = {
    "Messages": (_messages_script, "Follower/ShieldBot1", "MessagesByHand"),
    "Relay": (lambda tmp_path: (ROOT / "examples" / "Relay.commonlang",
                                SCENARIOS / "relay.toml"),
              "Relay_ShieldBot1/ShieldBot1", "RelayByHand"),
}


def _run_with(plan, name, text):
    """The fleet run with the Shield-Bot's program replaced by `text`."""
    robots = [dataclasses.replace(r, output=dataclasses.replace(r.output, text=text))
              if r.name == name else r for r in plan.robots]
    fleet = run_fleet(dataclasses.replace(plan, robots=robots))
    return fleet.runs[fleet.names.index(name)]


@pytest.fixture(scope="module", params=["Messages", "Relay"])
def pair(request, tmp_path_factory):
    """(example, generated run, twin run) of the Shield-Bot in its fleet."""
    example = request.param
    make, name, twin = CASES[example]
    script, scenario = make(tmp_path_factory.mktemp(example))
    plan = plan_fleet(script, scenario)
    config = name.split("/")[1]
    (built,) = [o for o in compile_file(script, CompileOptions(only=config)).outputs
                if o.kind == "ArduinoShieldBot"]
    sketch = (HANDWRITTEN / twin / f"{twin}.ino").read_text(encoding="utf-8")
    return example, _run_with(plan, name, built.text), _run_with(plan, name, sketch)


def _moves(run):
    """[(t_ms, side, command)]: each change of a wheel's command (+1, -1, 0 from the
    pulse width; 'stopped' when its pulses stop)."""
    moves, last = [], {}
    for event in run.events:
        if event.source != "servo":
            continue
        wheel = run.robot.wheels[event.name]
        if event.detail == "stopped":
            command = None
        else:
            offset = float(event.detail.removesuffix("us")) - wheel.stop_us
            command = 0 if abs(offset) < SERVO_DEAD_US else \
                (1 if offset > 0 else -1) * wheel.forward
        if last.get(event.name, "none") != command:
            moves.append((event.t_ms, event.name, command))
            last[event.name] = command
    return moves


def _said(run, source):
    """[(t_ms, what)] of the events of one source: the protocol lines the board
    sent ('mqtt'), the messages the bridge published for it ('send')."""
    return [(e.t_ms, f"{e.name} {e.detail}") for e in run.events if e.source == source]


def _apart(ours, theirs):
    """What differs between two timelines [(t_ms, ...)]: the events, or their times
    by more than TOLERANCE_MS."""
    if [rest for _, *rest in ours] != [rest for _, *rest in theirs]:
        return [("different events", ours, theirs)]
    return [(a, b) for a, b in zip(ours, theirs) if abs(a[0] - b[0]) > TOLERANCE_MS]


def test_the_twin_drives_like_the_generated_program(pair):
    example, generated, twin = pair
    ours = _moves(generated)
    assert len(ours) >= 4, ours                 # it really drove
    assert _apart(ours, _moves(twin)) == [], example


def test_the_twin_speaks_the_protocol_like_the_generated_program(pair):
    example, generated, twin = pair
    ours, theirs = _said(generated, "mqtt"), _said(twin, "mqtt")
    verbs = [what.split()[0] for _, what in ours]
    assert "sub" in verbs and "pub" in verbs and verbs.count("poll") > 50, verbs
    # the same subscriptions and publications, each within 2 ms; and polls that
    # say the same (the bridge's epoch, each message taken, the topic count) at the
    # same pace, though not each at the same moment: when exactly one goes is the
    # service layer's business (the first step after it is due, not in a wait's
    # last millisecond: docs/runtime.md), and so whether a message taken just then
    # is acknowledged by this poll or the next
    def lines(said, polls):
        return [(t, what) for t, what in said if what.startswith("poll ") == polls]

    assert _apart(lines(ours, False), lines(theirs, False)) == [], example
    our_polls, their_polls = lines(ours, True), lines(theirs, True)
    assert {w for _, w in our_polls} == {w for _, w in their_polls}, example
    assert abs(len(our_polls) - len(their_polls)) <= len(our_polls) // 20, example


def test_the_twin_publishes_what_the_generated_program_publishes(pair):
    example, generated, twin = pair
    ours = _said(generated, "send")
    expected = {"Messages": r'fleet/coordinator "done"', "Relay": r'colc/relay/ev3_1 "g1handover1#1"'}
    assert ours and all(re.fullmatch(expected[example], what) for _, what in ours), ours
    if example == "Messages":
        # go, TurnRight, then the queued TurnRight and go: four answers
        assert len(ours) == 4, ours
    assert _apart(ours, _said(twin, "send")) == [], example
