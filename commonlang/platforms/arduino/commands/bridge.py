"""`colc bridge`: relay MQTT for a board that has only a serial line (docs/mqtt.md)."""

from __future__ import annotations

import argparse
import sys
from typing import TYPE_CHECKING

from commonlang.platform.errors import UsageError
from commonlang.platform.options import add_baud_option, add_duration_option, add_port_option

if TYPE_CHECKING:
    from commonlang.platform.options import CommandConsole, Subcommands


def register(sub: Subcommands) -> None:
    p = sub.add_parser("bridge", help="relay MQTT between a board's serial port and a broker",
                       description="Relay between a board's serial line (the @mqtt line "
                                   "protocol of the Shield-Bot kind) and an MQTT broker, "
                                   "reconnecting on either side. Stop with Ctrl-C.")
    add_port_option(p)
    p.add_argument("--broker", required=True, metavar="URL",
                   help="mqtt://[user[:password]@]host[:port], or mqtts://... for TLS "
                        "(port 8883 unless given)")
    tls = p.add_argument_group("TLS (mqtts://; docs/mqtt.md, \"A broker in the cloud\")")
    tls.add_argument("--ca-file", metavar="PEM",
                     help="the certificate authorities to trust (default: the system's)")
    tls.add_argument("--cert-file", metavar="PEM", help="a client certificate")
    tls.add_argument("--key-file", metavar="PEM", help="the client certificate's key")
    tls.add_argument("--insecure", action="store_true",
                     help="do not check the broker's certificate (self-signed test brokers only)")
    add_baud_option(p)
    # (a bare number was seconds here: it stays so, with a warning, for one release)
    add_duration_option(p, legacy_unit="s")
    p.add_argument("--payload-limit", type=int, default=32, metavar="BYTES",
                   help="longest payload the board takes (ShieldBot1: 32)")
    p.add_argument("--topic-limit", type=int, default=31, metavar="BYTES",
                   help="longest topic the board takes (ShieldBot1: 31)")
    p.set_defaults(func=run_bridge, failed_note=None)


def run_bridge(args: argparse.Namespace, console: CommandConsole) -> int:
    from commonlang.platform.bridge import Bridge, BridgeError, parse_broker

    try:
        broker = parse_broker(args.broker, args.ca_file, args.cert_file, args.key_file,
                              args.insecure)
    except BridgeError as exc:
        raise UsageError(str(exc)) from None
    port = args.port
    if port == "auto":
        from commonlang.platforms.arduino import choose_port

        port = choose_port("auto")

    def show(line) -> None:
        console.info(line)
        sys.stdout.flush()

    bridge = Bridge(port, broker, baud=args.baud, show=show,
                    topic_limit=args.topic_limit, payload_limit=args.payload_limit)
    show(f"colc bridge: {port} <-> {broker.url}")
    if broker.insecure:
        show("colc bridge: TLS without checking the broker's certificate (--insecure)")
    try:
        bridge.run(None if args.duration is None else args.duration / 1000)
    except KeyboardInterrupt:
        pass
    finally:
        bridge.close()
    return 0
