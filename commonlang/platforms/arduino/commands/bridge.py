"""`colc bridge`: relay MQTT for a board that has only a serial line (docs/mqtt.md)."""

from __future__ import annotations

import sys

from commonlang.platform.errors import UsageError


def register(sub):
    p = sub.add_parser("bridge", help="relay MQTT between a board's serial port and a broker",
                       description="Relay between a board's serial line (the @mqtt line "
                                   "protocol of the Shield-Bot kind) and an MQTT broker, "
                                   "reconnecting on either side. Stop with Ctrl-C.")
    p.add_argument("--port", required=True,
                   help="serial port of the board, or 'auto' for the one Arduino-like port")
    p.add_argument("--broker", required=True, metavar="URL",
                   help="mqtt://[user[:password]@]host[:port]")
    p.add_argument("--baud", type=int, default=115200, help="serial speed (default 115200)")
    p.add_argument("--duration", type=float, metavar="SECONDS",
                   help="stop after this many seconds (default: run until Ctrl-C)")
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
        bridge.run(args.duration)
    except KeyboardInterrupt:
        pass
    finally:
        bridge.close()
    return 0
