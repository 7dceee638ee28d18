"""A stand-in for an Arduino Uno's bootloader, reachable over loopback TCP.

It answers the STK500 version 1 subset that optiboot implements, so the tests can run
the real `avrdude -c arduino -P net:127.0.0.1:PORT ...` without a board and then look
at the flash image it received. Modes let a test make it misbehave the way real boards
do: `silent` accepts the connection and never answers (a sketch running instead of the
bootloader), `signature` can be set to another chip's.

Constants are the ones of Atmel's application note AVR061 (STK500 protocol).
"""

from __future__ import annotations

import socket
import threading

# Responses and framing.
STK_OK, STK_FAILED, STK_INSYNC, STK_NOSYNC = 0x10, 0x11, 0x14, 0x15
CRC_EOP = 0x20

# Commands.
GET_SYNC, GET_SIGN_ON = 0x30, 0x31
SET_PARAMETER, GET_PARAMETER = 0x40, 0x41
SET_DEVICE, SET_DEVICE_EXT = 0x42, 0x45
ENTER_PROGMODE, LEAVE_PROGMODE, CHIP_ERASE = 0x50, 0x51, 0x52
LOAD_ADDRESS, UNIVERSAL = 0x55, 0x56
PROG_PAGE, READ_PAGE, READ_SIGN, READ_OSCCAL = 0x64, 0x74, 0x75, 0x76

# Parameters avrdude asks for; optiboot 4.4 answers major 4, minor 4, else 3.
PARM_SW_MAJOR, PARM_SW_MINOR = 0x81, 0x82

ATMEGA328P_SIGNATURE = bytes([0x1E, 0x95, 0x0F])
ATMEGA2560_SIGNATURE = bytes([0x1E, 0x98, 0x01])


class FakeBootloader:
    """Optiboot-like STK500v1 responder on 127.0.0.1:`port` (one thread per connection)."""

    def __init__(self, signature=ATMEGA328P_SIGNATURE, flash_size=32 * 1024,
                 silent=False):
        self.signature = bytes(signature)
        self.flash = bytearray(b"\xff" * flash_size)
        self.silent = silent
        self.commands: list[int] = []   # every command byte, in order
        self.pages_written = 0
        self._address = 0               # byte address (avrdude sends words)
        self._server = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        self._server.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self._server.bind(("127.0.0.1", 0))
        self._server.listen(4)
        # accept() is not woken by close() from another thread; poll instead.
        self._server.settimeout(0.1)
        self.port = self._server.getsockname()[1]
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._accept_loop, daemon=True)

    @property
    def address(self) -> str:
        """The avrdude `-P` argument that reaches this bootloader."""
        return f"net:127.0.0.1:{self.port}"

    def __enter__(self):
        self._thread.start()
        return self

    def __exit__(self, *exc):
        self._stop.set()
        self._thread.join(timeout=5)
        self._server.close()

    # -- connection handling -------------------------------------------------

    def _accept_loop(self):
        while not self._stop.is_set():
            try:
                conn, _ = self._server.accept()
            except TimeoutError:
                continue
            except OSError:
                return
            threading.Thread(target=self._serve, args=(conn,), daemon=True).start()

    def _serve(self, conn):
        with conn:
            conn.settimeout(30)
            try:
                if self.silent:
                    while conn.recv(256):
                        pass
                    return
                reader = _Reader(conn)
                while True:
                    command = reader.byte()
                    self.commands.append(command)
                    reply = self._handle(command, reader)
                    if reply is not None:
                        conn.sendall(reply)
            except (TimeoutError, ConnectionError, EOFError, OSError):
                return

    # -- the protocol --------------------------------------------------------

    def _handle(self, command, reader):
        """Read the rest of one command, act on it, return the bytes to send back."""
        if command in (GET_SYNC, ENTER_PROGMODE, LEAVE_PROGMODE, CHIP_ERASE):
            return self._framed(reader, b"")
        if command == GET_SIGN_ON:
            return self._framed(reader, b"AVR STK")
        if command == GET_PARAMETER:
            parameter = reader.byte()
            value = {PARM_SW_MAJOR: 4, PARM_SW_MINOR: 4}.get(parameter, 3)
            return self._framed(reader, bytes([value]))
        if command == SET_PARAMETER:
            reader.take(2)
            return self._framed(reader, b"")
        if command == SET_DEVICE:
            reader.take(20)
            return self._framed(reader, b"")
        if command == SET_DEVICE_EXT:
            # The first byte counts itself and the parameters after it.
            count = reader.byte()
            reader.take(count - 1)
            return self._framed(reader, b"")
        if command == LOAD_ADDRESS:
            low, high = reader.take(2)
            self._address = (low | high << 8) * 2
            return self._framed(reader, b"")
        if command == UNIVERSAL:
            reader.take(4)
            return self._framed(reader, b"\x00")
        if command == PROG_PAGE:
            length, memtype = self._block_header(reader)
            data = reader.take(length)
            reply = self._framed(reader, b"")
            if memtype == ord("F") and reply[0] == STK_INSYNC:
                self.flash[self._address:self._address + length] = data
                self.pages_written += 1
            return reply
        if command == READ_PAGE:
            length, memtype = self._block_header(reader)
            data = (self.flash[self._address:self._address + length]
                    if memtype == ord("F") else b"\xff" * length)
            return self._framed(reader, bytes(data))
        if command == READ_SIGN:
            return self._framed(reader, self.signature)
        if command == READ_OSCCAL:
            return self._framed(reader, b"\x00")
        # Unknown command: optiboot would reset; answering NOSYNC tells avrdude.
        return bytes([STK_NOSYNC])

    @staticmethod
    def _block_header(reader):
        high, low, memtype = reader.take(3)
        return high << 8 | low, memtype

    @staticmethod
    def _framed(reader, payload):
        if reader.byte() != CRC_EOP:
            return bytes([STK_NOSYNC])
        return bytes([STK_INSYNC]) + payload + bytes([STK_OK])


class _Reader:
    """Exact-length reads from a socket (TCP may split avrdude's writes)."""

    def __init__(self, conn):
        self._conn = conn
        self._buffer = b""

    def take(self, count) -> bytes:
        while len(self._buffer) < count:
            chunk = self._conn.recv(4096)
            if not chunk:
                raise EOFError
            self._buffer += chunk
        data, self._buffer = self._buffer[:count], self._buffer[count:]
        return data

    def byte(self) -> int:
        return self.take(1)[0]
