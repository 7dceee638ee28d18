"""The MQTT bridge for boards without network hardware (SDK): `colc bridge` links a
board's serial line (serial_line.py) to a broker; a platform whose boards talk that
line protocol runs it, or a simulated fleet member stands behind it
(commonlang/messaging/bridge.py holds it)."""

from commonlang.messaging.bridge import Bridge, BridgeError, BrokerAddress, parse_broker

__all__ = ["Bridge", "BridgeError", "BrokerAddress", "parse_broker"]
