"""The Shield-Bot's messaging metamethods take C text (docs/robots.md, "String
parameters as C text"): literals from flash, computed strings from RAM, and the
bridge's tables sized by the script's literals when it passes only literals. This
runs both -- topics, filters and payloads computed at run time, and the same as
literals, with a space, an '@' and a wildcard to escape and match -- in a
simulated fleet (the firmware in simavr behind the real bridge logic, an EV3 on the
virtual broker), and checks what arrives on each side."""

from __future__ import annotations

import pytest

from commonlang.sim.fleet import simulate_fleet

SCRIPT = """script Board targets (ArduinoShieldBot, ShieldBot1) {
    int n = 2;

    void setup() {
        StartConnection();
        Subscribe("to board " + n);
        Subscribe("all/" + "#");
    }

    void loop() {
        StartConnection();
        if (ReceivedMessage("go " + n)) {
            Publish("from board " + n, "got @ " + n);
        }
        if (ReceivedMessage("all" + "!")) {
            Publish("from board " + n, "all " + n);
        }
        Delay(20);
    }
}

script Commander targets (LegoMindstormsEV3, EV3_1) {
    int round = 0;

    void setup() {
        StartConnection();
        Subscribe("from board 2");
    }

    void loop() {
        StartConnection();
        Delay(100);
        round++;
        if (round == 12) {
            Publish("to board 2", "go 2 and a payload over the board's limit");
        }
        if (round == 15) {
            Publish("to board 2", "go 3");
            Publish("to board 2", "go 2");
        }
        if (round == 20) {
            Publish("all/robots", "all!");
        }
    }
}

metamethodscollection {
    meta void StartConnection();
    meta void Subscribe(string topic);
    meta void Publish(string topic, string message);
    meta boolean ReceivedMessage(string message);
    meta void Delay(int time);
}
"""


# the same with literals only: the tables sized by them, and escaping and wildcard
# matching kept because these literals need them (a space, an '@', a '#')
LITERAL = SCRIPT.replace('"to board " + n', '"to board 2"').replace('"all/" + "#"', '"all/#"') \
    .replace('"go " + n', '"go 2"').replace('"all" + "!"', '"all!"') \
    .replace('"from board " + n, "got @ " + n', '"from board 2", "got @ 2"') \
    .replace('"from board " + n, "all " + n', '"from board 2", "all 2"')


@pytest.mark.parametrize("text", [SCRIPT, LITERAL], ids=["computed", "literal"])
def test_topics_and_payloads_go_through_the_bridge(tmp_path, text):
    assert text == SCRIPT or "+" not in text.split("script Commander")[0]
    script = tmp_path / "Texts.commonlang"
    script.write_text(text, encoding="utf-8")
    scenario = tmp_path / "texts.toml"
    scenario.write_text('description = "computed texts"\nduration = "3s"\n'
                        '[network]\nlatency = "5ms"\n', encoding="utf-8")
    fleet = simulate_fleet(script, scenario)
    board = fleet.runs[fleet.names.index("Board/ShieldBot1")]
    commander = fleet.runs[fleet.names.index("Commander/EV3_1")]
    subscribed = [e.detail for e in board.events if e.source == "mqtt" and e.name == "sub"]
    assert subscribed[:2] == ['"to\\\\sboard\\\\s2"', '"all/#"'], subscribed
    sent = [(e.name, e.detail) for e in board.events if e.source == "send"]
    # "go 3" is not for it (nor the long one); "go 2" and, through the wildcard, "all!" are (a trace
    # spells a topic's spaces \\s)
    topic = "from\\sboard\\s2"
    assert sent == [(topic, '"got @ 2"'), (topic, '"all 2"')], sent
    # a payload over the board's limit (32 bytes) is not for it: the bridge drops
    # it and says so (docs/mqtt.md), and the board never sees it
    said = [e.detail for e in board.events if e.source == "net" and e.name == "bridge"]
    assert any("longer than the board takes" in text for text in said), said
    heard = [(e.name, e.detail.split(" from ")[0]) for e in commander.events
             if e.source == "receive"]
    assert heard == sent, heard


LONG = """script Board targets (ArduinoShieldBot, ShieldBot1) {
    string topic = "long/";
    int i = 0;

    void setup() {
        StartConnection();
        while (i < 120) {
            topic = topic + "t";
            i++;
        }
        i = 0;
        while (i < 8) {
            Publish(topic, "m" + i);
            i++;
        }
    }

    void loop() {
        StartConnection();
        Delay(20);
    }
}

script Listener targets (LegoMindstormsEV3, EV3_1) {
    void setup() {
        StartConnection();
        Subscribe("long/#");
    }

    void loop() {
        StartConnection();
        Delay(20);
    }
}

metamethodscollection {
    meta void StartConnection();
    meta void Subscribe(string topic);
    meta void Publish(string topic, string message);
    meta void Delay(int time);
}
"""


def test_a_computed_topic_longer_than_the_checked_room_goes_whole_or_not_at_all(tmp_path):
    """Pub lines of 147 bytes, more than the room bridgeBegin() looks for (109),
    eight in a row in setup(): those the ring has room for go out whole, the
    others are taken back whole. (Written on without looking, one of them ran
    over the lines not yet sent: the bridge saw a damaged line and lost three
    messages.)"""
    script = tmp_path / "Long.commonlang"
    script.write_text(LONG, encoding="utf-8")
    scenario = tmp_path / "long.toml"
    scenario.write_text('description = "long topics"\nduration = "2s"\n'
                        '[network]\nlatency = "5ms"\n', encoding="utf-8")
    fleet = simulate_fleet(script, scenario)
    board = fleet.runs[fleet.names.index("Board/ShieldBot1")]
    listener = fleet.runs[fleet.names.index("Listener/EV3_1")]
    said = [e.detail for e in board.events if e.source == "net" and e.name == "bridge"]
    assert not any("damaged" in text for text in said), said
    heard = [(e.name, e.detail.split(" from ")[0]) for e in listener.events
             if e.source == "receive"]
    topic = "long/" + "t" * 120
    assert heard and all(name == topic for name, _ in heard), heard
    numbers = [int(detail.strip('"m')) for _, detail in heard]
    # the first lines fit the ring (384 bytes); then the row finds it full
    assert 2 <= len(numbers) < 8 and numbers[:2] == [0, 1] and numbers == sorted(set(numbers)), \
        numbers
