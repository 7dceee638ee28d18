"""The host's side of goals at run time (`colc goal send`): one short MQTT session
that subscribes to a robot's answers, publishes a goal and waits for the answer
with the request's id (formats: planning/goal_requests.py).
"""

from __future__ import annotations

import queue
import time


class GoalClientError(Exception):
    """The broker could not be reached or refused the session."""


class GoalClient:
    """A paho-mqtt client on a BrokerAddress (messaging/bridge.py), used as a
    context manager: connected on entry (or GoalClientError), closed on exit."""

    CONNECT_S = 5.0

    def __init__(self, broker):
        self.broker = broker
        self.answers = queue.Queue()
        self.subscribed = queue.Queue()
        self.client = None

    def __enter__(self):
        import paho.mqtt.client as mqtt

        connected = queue.Queue()
        client = mqtt.Client(mqtt.CallbackAPIVersion.VERSION2)
        if self.broker.username:
            client.username_pw_set(self.broker.username, self.broker.password or None)
        if self.broker.tls:
            client.tls_set(ca_certs=self.broker.ca_file or None,
                           certfile=self.broker.cert_file or None,
                           keyfile=self.broker.key_file or None)
            client.tls_insecure_set(self.broker.insecure)
        client.on_connect = lambda c, u, flags, reason, props: connected.put(reason)
        client.on_subscribe = lambda c, u, mid, reasons, props: self.subscribed.put(mid)
        client.on_message = lambda c, u, message: self.answers.put(
            message.payload.decode("utf-8", "replace"))
        where = f"{self.broker.host}:{self.broker.port}"
        try:
            client.connect(self.broker.host, self.broker.port, keepalive=30)
        except OSError as exc:
            raise GoalClientError(f"cannot reach the broker {where} ({exc})") from None
        client.loop_start()
        self.client = client
        try:
            reason = connected.get(timeout=self.CONNECT_S)
        except queue.Empty:
            self.__exit__()
            raise GoalClientError(f"no answer from the broker {where} within "
                                  f"{self.CONNECT_S:g} s") from None
        if reason.is_failure:
            self.__exit__()
            raise GoalClientError(f"the broker {where} refused the connection: {reason}")
        return self

    def __exit__(self, *exc):
        if self.client is not None:
            self.client.disconnect()
            self.client.loop_stop()
            self.client = None

    def listen(self, topic: str) -> None:
        """Subscribe to `topic` and wait until the broker confirmed it, so that no
        answer published after the goal can be missed."""
        _, mid = self.client.subscribe(topic)
        deadline = time.monotonic() + self.CONNECT_S
        while time.monotonic() < deadline:
            try:
                if self.subscribed.get(timeout=deadline - time.monotonic()) == mid:
                    return
            except queue.Empty:
                break
        raise GoalClientError(f"the broker did not confirm the subscription to {topic}")

    def publish(self, topic: str, message: str) -> None:
        self.client.publish(topic, message).wait_for_publish(self.CONNECT_S)

    def answer(self, ident: str, seconds: float) -> str | None:
        """The first answer to request `ident` within `seconds`, or None."""
        heads = (f"achieved {ident}", f"given up {ident}:", f"error {ident}:")
        deadline = time.monotonic() + seconds
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                return None
            try:
                text = self.answers.get(timeout=left)
            except queue.Empty:
                return None
            if text == heads[0] or text.startswith(heads):
                return text
