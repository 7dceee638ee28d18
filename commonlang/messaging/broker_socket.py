"""The host side's connection to a broker, opened without blocking (docs/runtime.md).

`colc bridge` and `colc sim --fleet --broker` reach a broker the way the Python
robots' service layer does (commonlang/backends/python/runtime/mqtt_link.py, which
must stay self-contained in each generated program, so this is its host twin):
the TCP connect and the TLS handshake advance a step at a time, and paho-mqtt
frames packets on the socket opened here.

    BrokerSocket(address)   one attempt; step() -> True once ready, raises OSError
    tls_context(address)    the TLS settings of an mqtts:// address
    tls_problem(exc, name)  what a failed handshake means, in words
    hand_to(client, sock)   make paho's next connect() use that socket
"""

from __future__ import annotations

import errno
import os
import select
import socket
import ssl

# OpenSSL's X509_V_ERR_HOSTNAME_MISMATCH, X509_V_ERR_IP_ADDRESS_MISMATCH
_NAME_MISMATCH = (62, 64)


def tls_context(address) -> ssl.SSLContext | None:
    """None for a plain address; else its CA file (the system's authorities
    without one), client certificate and key, and the insecure flag."""
    if not address.tls:
        return None
    context = ssl.create_default_context(cafile=address.ca_file or None)
    if address.cert_file:
        context.load_cert_chain(address.cert_file, address.key_file or None)
    if address.insecure:
        context.check_hostname = False
        context.verify_mode = ssl.CERT_NONE
    return context


def tls_problem(exc: BaseException, broker: str) -> str | None:
    """The cause of a failed TLS handshake, named; None when it is not one."""
    message = str(exc)
    detail = getattr(exc, "verify_message", None) or message
    if getattr(exc, "verify_code", None) in _NAME_MISMATCH:
        return f"the certificate of the broker {broker} is not for that host name ({detail})"
    if "CERTIFICATE_VERIFY_FAILED" in message:
        return (f"the certificate of the broker {broker} is not trusted ({detail}; "
                "--ca-file names the authority that signed it)")
    if isinstance(exc, (ssl.SSLEOFError, ConnectionResetError)) or \
            "WRONG_VERSION_NUMBER" in message or "UNEXPECTED_EOF" in message:
        return (f"the broker {broker} did not answer the TLS handshake: is it a plain "
                "MQTT port (mqtt://, usually 1883)?")
    if isinstance(exc, ssl.SSLError):
        return f"TLS with the broker {broker} failed ({message})"
    return None


class BrokerSocket:
    """One connection attempt, TCP then (for mqtts://) TLS, without blocking but
    for the name lookup of a host name."""

    def __init__(self, host: str, port: int, context: ssl.SSLContext | None) -> None:
        self.host, self.context = host, context
        family, kind, proto, _, where = socket.getaddrinfo(host, port, 0,
                                                           socket.SOCK_STREAM)[0]
        self.sock: socket.socket = socket.socket(family, kind, proto)
        self.sock.setblocking(False)
        code = self.sock.connect_ex(where)
        if code not in (0, errno.EINPROGRESS, errno.EWOULDBLOCK, errno.EALREADY):
            self.close()
            raise OSError(code, os.strerror(code))
        self.stage = "tcp"

    def step(self) -> bool:
        """True once ready; OSError (ssl.SSLError among them) when it failed."""
        if self.stage == "tcp":
            if not select.select([], [self.sock], [], 0)[1]:
                return False
            code = self.sock.getsockopt(socket.SOL_SOCKET, socket.SO_ERROR)
            if code:
                raise OSError(code, os.strerror(code))
            if self.context is None:
                self.stage = "ready"
                return True
            self.sock = self.context.wrap_socket(self.sock, server_hostname=self.host,
                                                 do_handshake_on_connect=False)
            self.stage = "tls"
        if self.stage == "tls":
            sock = self.sock
            assert isinstance(sock, ssl.SSLSocket)      # (wrapped at the stage before)
            try:
                sock.do_handshake()
            except (ssl.SSLWantReadError, ssl.SSLWantWriteError):
                return False
            self.stage = "ready"
        return True

    def close(self) -> None:
        try:
            self.sock.close()
        except OSError:
            pass


class BufferedStream:
    """The socket as paho sees it: reads come from a buffer filled up to 64 KB at a
    time, so a burst costs a system call per 64 KB, not three a packet (paho reads
    a packet's header a byte at a time)."""

    def __init__(self, sock) -> None:
        self.sock = sock
        self.data = b""
        self.at = 0

    def recv(self, size: int, flags: int = 0) -> bytes:
        if self.at >= len(self.data):
            data = self.sock.recv(65536)     # BlockingIOError when nothing came
            if not data:
                return data
            self.data, self.at = data, 0
        piece = self.data[self.at:self.at + size]
        self.at += len(piece)
        return piece

    def readable(self) -> bool:
        if self.at < len(self.data):
            return True
        if isinstance(self.sock, ssl.SSLSocket) and self.sock.pending():
            return True
        return bool(select.select([self.sock], [], [], 0)[0])

    def __getattr__(self, name):
        return getattr(self.sock, name)


def hand_to(client, sock) -> None:
    """paho (1.x and 2.x) opens its socket in this one method: give it ours,
    buffered."""
    stream = BufferedStream(sock)
    client._create_socket_connection = lambda: stream


def readable(sock) -> bool:
    """Whether a read would find something (buffered, or TLS's decrypted bytes)."""
    if sock is None:
        return False
    if isinstance(sock, BufferedStream):
        return sock.readable()
    if isinstance(sock, ssl.SSLSocket) and sock.pending():
        return True
    return bool(select.select([sock], [], [], 0)[0])
