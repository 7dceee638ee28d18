"""`colc bridge`: relay MQTT for a board that has only a serial line (docs/mqtt.md)."""

from __future__ import annotations

import sys

from commonlang.platform.errors import UsageError
from commonlang.platform.options import add_baud_option, add_duration_option, add_port_option


def register(sub):
    p = sub.add_parser("bridge", help="relay MQTT between a board's serial port and a broker",
                       description="Relay between a board's serial line (the @mqtt line "
                                   "protocol of the Shield-Bot kind) and an MQTT broker, "
                                   "reconnecting on either side. Stop with Ctrl-C.")
    add_port_option(p)
    p.add_argument("--broker", required=True, metavar="URL",
                   help="mqtt://[user[:password]@]host[:port]")
    add_baud_option(p)
    # (a bare number was seconds here: it stays so, with a warning, for one release)
    add_duration_option(p, legacy_unit="s")
    p.add_argument("--payload-limit", type=int, default=32, metavar="BYTES",
                   help="longest payload the board takes (ShieldBot1: 32)")
    p.add_argument("--topic-limit", type=int, default=31, metavar="BYTES",
                   help="longest topic the board takes (ShieldBot1: 31)")
    p.set_defaults(func=run_bridge, failed_note=None)


def run_bridge(args, console):
    from commonlang.platform.bridge import Bridge, BridgeError, parse_broker

    try:
        broker = parse_broker(args.broker)
    except BridgeError as exc:
        raise UsageError(str(exc)) from None
    port = args.port
    if port == "auto":
        from commonlang.platforms.arduino import choose_port

        port = choose_port("auto")

    def show(line):
        console.info(line)
        sys.stdout.flush()

    bridge = Bridge(port, broker, baud=args.baud, show=show,
                    topic_limit=args.topic_limit, payload_limit=args.payload_limit)
    show(f"colc bridge: {port} <-> mqtt://{broker.host}:{broker.port}")
    try:
        bridge.run(None if args.duration is None else args.duration / 1000)
    except KeyboardInterrupt:
        pass
    finally:
        bridge.close()
    return 0
