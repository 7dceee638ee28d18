"""The serial side of `colc bridge` without a board: the line check (a stray or
changed byte never forges a line), the poll's epoch / taken / topics fields, and
topics the board sends that no broker would take. Also the topic rules they share
with `colc check` (commonlang/messaging/topics.py)."""

from __future__ import annotations

import random

import pytest

from commonlang.messaging.bridge import SEND_TRIES, Bridge, BrokerAddress
from commonlang.messaging.line import crc16, frame, unframe
from commonlang.messaging.topics import filter_problem, topic_problem


class FakeClient:
    """Records what the bridge asks of the broker."""

    def __init__(self):
        self.subscribed, self.published = [], []

    def subscribe(self, topic):
        self.subscribed.append(topic)

    def publish(self, topic, payload):
        self.published.append((topic, payload))


@pytest.fixture
def bridge():
    sent, notes = [], []
    bridge = Bridge("fake", BrokerAddress("127.0.0.1", 1), show=notes.append,
                    open_serial=lambda name, baud: None)
    bridge.serial = type("S", (), {"write": lambda self, data: sent.append(data)})()
    bridge.client = FakeClient()
    bridge.broker_up, bridge.fresh, bridge.epoch, bridge.next_seq = True, False, 40, 7
    bridge.sent, bridge.notes = sent, notes
    return bridge


def board_says(bridge, body):
    bridge._board_line(frame(body).rstrip(b"\n"))
    return bridge.sent.pop() if bridge.sent else None


def test_the_check_is_crc16_ccitt_false_with_the_length():
    assert crc16(b"123456789") == 0x29B1          # the catalogue's check value
    assert frame("idle") == b"@mqtt idle *04%04X\n" % crc16(b"idle")
    assert unframe(b"noise\xff" + frame("up 3")[:-1]) == ("up 3", None)
    assert unframe(b"@mqtt poll") == (None, "unframed")


LINES = [frame("pub fleet/coordinator done")[:-1], frame("pub a\\sb x@y")[:-1],
         frame("sub fleet/#")[:-1]]


@pytest.mark.parametrize("line", LINES)
def test_no_single_stray_or_changed_byte_forges_a_line(line, bridge):
    """Every byte value inserted at every place, and every byte changed to every
    other value: the line is either refused or exactly what was sent."""
    original = unframe(line)[0]
    for at in range(len(line) + 1):
        for value in range(256):
            if value == 10:
                continue                  # a newline splits the line: two lines
            body, problem = unframe(line[:at] + bytes([value]) + line[at:])
            assert problem or body == original, (at, value)
            if at < len(line) and value != line[at]:
                body, problem = unframe(line[:at] + bytes([value]) + line[at + 1:])
                assert problem, (at, value)


def test_random_noise_forges_no_publication(bridge):
    rng = random.Random(7)
    line = frame("pub fleet/coordinator done")
    for _ in range(20000):
        damaged = bytearray(line)
        for _ in range(rng.randint(1, 4)):
            at = rng.randrange(len(damaged) + 1)
            if rng.random() < 0.5:
                damaged.insert(at, rng.randrange(256))
            elif at < len(damaged):
                damaged[at] = rng.randrange(256)
        for raw in bytes(damaged).split(b"\n"):
            bridge._board_line(raw.rstrip(b"\r"))
    forged = [p for p in bridge.client.published if p != ("fleet/coordinator", "done")]
    assert forged == []
    assert bridge.client.subscribed == []
    assert not any(n.startswith("robot:") and "\ufffd" in n for n in bridge.notes)


def test_up_until_the_board_has_the_epoch_and_every_subscription(bridge):
    assert board_says(bridge, "poll 0 0 2") == frame("up 40")        # a board new to us
    assert board_says(bridge, "sub a") is None
    assert board_says(bridge, "poll 40 0 2") == frame("up 40")       # one 'sub' got lost
    board_says(bridge, "sub a")
    board_says(bridge, "sub b")
    assert board_says(bridge, "poll 40 0 2") == frame("idle")
    bridge.fresh = True                                               # broker reconnected
    assert board_says(bridge, "poll 40 0 2") == frame("up 41")
    assert bridge.client.subscribed == ["a", "b"]


def test_a_message_goes_again_until_the_board_took_it(bridge):
    bridge.topics = ["t"]
    bridge.epoch_topics = {"t"}
    bridge.inbox.extend([("t", "one"), ("t", "two")])
    assert board_says(bridge, "poll 40 0 1") == frame("msg 7 t one")
    assert board_says(bridge, "poll 40 0 1") == frame("msg 7 t one")   # not taken: again
    assert board_says(bridge, "poll 40 7 1") == frame("msg 8 t two")
    assert board_says(bridge, "poll 40 8 1") == frame("idle")
    bridge.inbox.append(("t", "lost"))
    answers = [board_says(bridge, "poll 40 8 1") for _ in range(SEND_TRIES + 1)]
    assert answers == [frame("msg 9 t lost")] * SEND_TRIES + [frame("idle")]
    assert sum("the board did not take" in n for n in bridge.notes) == 1


def test_a_message_longer_than_the_board_line_is_dropped_not_sent_forever(bridge):
    bridge.epoch_topics = {"t"}
    bridge.inbox.extend([("t", "\n" * 50), ("t", "fits")])
    assert board_says(bridge, "poll 40 0 1") == frame("msg 7 t fits")
    assert any("longer than the board's line" in n for n in bridge.notes)


def test_topics_the_board_computed_are_checked_and_ignored_once(bridge):
    for _ in range(3):
        board_says(bridge, "sub bad/#/filter")
        board_says(bridge, "pub out/# x")
        board_says(bridge, "sub ")
    assert bridge.client.subscribed == [] and bridge.client.published == []
    assert bridge.topics == []
    assert sum("bad/#/filter" in n for n in bridge.notes) == 1
    assert sum("out/#" in n for n in bridge.notes) == 1
    # what the board counts as its topics, the bridge counts too: no endless 'up'
    assert board_says(bridge, "poll 0 0 2") == frame("up 40")
    board_says(bridge, "sub bad/#/filter")
    board_says(bridge, "sub ok")
    assert board_says(bridge, "poll 40 0 2") == frame("idle")
    assert bridge.client.subscribed == ["ok"]


def test_an_older_board_and_a_damaged_line_are_named_once(bridge):
    for _ in range(3):
        bridge._board_line(b"@mqtt poll")
        bridge._board_line(frame("poll 40 0 0")[:-1].replace(b"poll", b"pol!"))
        bridge._board_line(b"\x07\xfe\xff")
    assert bridge.sent == []
    assert sum("older line protocol" in n for n in bridge.notes) == 1
    assert sum("damaged line" in n for n in bridge.notes) == 1
    assert sum("neither text nor protocol lines" in n for n in bridge.notes) == 1
    bridge._board_line(b"hello @ robot")
    assert bridge.notes[-1] == "robot: hello @ robot"


@pytest.mark.parametrize("text", ["a", "#", "+", "a/#", "a/+/b", "+/+", "/", "a//b", "$SYS/#",
                                  "caf\u00e9/+"])
def test_valid_filters(text):
    assert filter_problem(text) is None


@pytest.mark.parametrize("text, problem", [
    ("", "empty"), ("a/#/b", "'#' must be"), ("#/a", "'#' must be"), ("a#", "'#' must be"),
    ("a+/b", "'+' must be"), ("a/b+", "'+' must be"), ("a\nb", "control character"),
    ("a\u0000", "control character"), ("x" * 65536, "longer than MQTT's"),
    ("a\ufffe", "non-character"), ("a/" * 200, "more than 200 levels")])
def test_invalid_filters(text, problem):
    assert problem in filter_problem(text)


def test_topics_to_publish_to():
    assert topic_problem("fleet/a b") is None
    assert "wildcard '+'" in topic_problem("a/+/b")
    assert "wildcard '+' and '#'" in topic_problem("+/#")
    assert "empty" in topic_problem("")


def test_a_burst_while_the_board_polls_is_not_called_a_silent_board(bridge):
    class Message:
        def __init__(self, payload):
            self.topic, self.payload = "t", payload

    bridge.topics, bridge.epoch_topics = ["t"], {"t"}
    taken = 0
    for i in range(100):              # three messages arrive for every poll
        bridge._on_message(None, None, Message(b"m%d" % i))
        if i % 3:
            continue
        answer = board_says(bridge, f"poll 40 {taken} 1")
        taken = int(answer.split()[2]) if answer.startswith(b"@mqtt msg") else taken
    assert not any("not polling" in n for n in bridge.notes)
    assert sum("waiting for the board" in n for n in bridge.notes) == 1
