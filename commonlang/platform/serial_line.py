"""The serial line protocol of boards that reach MQTT through `colc bridge` (SDK):
framing, line check and field escapes of the lines a board and the bridge trade
(commonlang/messaging/line.py holds it and its description)."""

from commonlang.messaging.line import PREFIX, crc16, escape, frame, unescape, unframe

__all__ = ['PREFIX', 'crc16', 'escape', 'frame', 'unescape', 'unframe']
