"""Teams in a simulated fleet: the Relay's two programs (the Shield-Bot's firmware in
simavr behind its bridge, the EV3's program on python-ev3dev2) on the virtual
broker: the hand-over message is in the merged trace, the EV3 takes the cup only
after it, and both robots do their whole part of the plan."""

from __future__ import annotations

from colc_testing import ROOT, run_colc

RELAY = ROOT / "examples" / "Relay.commonlang"


def test_the_relay_hands_the_cup_on_through_the_broker(tmp_path):
    trace = tmp_path / "relay.trace"
    done = run_colc("sim", RELAY, "--fleet", "--duration", "5s", "--trace", trace,
                    timeout=300)
    assert done.returncode == 0, done.stderr
    events = [line.split(" ", 2) for line in trace.read_text().splitlines()
              if not line.startswith("#")]

    def first(robot, text):
        return next(float(t) for t, who, what in events
                    if who.startswith(robot) and what.startswith(text))
    put = first("Relay_ShieldBot1", "meta PutDown 3 1")
    received = first("Relay_EV3_1", 'receive colc/relay/ev3_1 "g1handover1" from '
                                    "Relay_ShieldBot1")
    take = first("Relay_EV3_1", "meta PickUp 3 1")
    confirmed = first("Relay_ShieldBot1", 'receive colc/relay/shieldbot1 "g1handover1ok"')
    assert put < received < take < confirmed
    # the EV3 drove to the kitchen meanwhile: its own ways need no hand-over
    assert first("Relay_EV3_1", "meta GoTo 2 1") < put
    # both robots did their whole part: the cup ends in the office
    assert take < first("Relay_EV3_1", "meta GoTo 1 2") < first("Relay_EV3_1",
                                                              "meta PutDown 3 2")
    assert first("Relay_ShieldBot1", "meta Idle") > confirmed
