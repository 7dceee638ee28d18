"""Who may come in: the studio's door, an ASGI middleware in front of every request.

Three checks, in this order, before any of the app's code runs (and so before a
request's body is read):
- the Host names this server (127.0.0.1, localhost or [::1] with its port): a page of
  another site cannot reach it through a DNS name that points at 127.0.0.1;
- an Origin, when a browser sends one, is this server's own: another site's page
  cannot make it read, write or run anything;
- the request carries this launch's token, as Jupyter does it: `?token=` in the
  address colc prints (the first visit), then a cookie the answer to that visit
  sets, or an `Authorization: token ...` header (scripts). Another user of the same
  computer reaches 127.0.0.1 too; without the token they get 403.

The cookie's name carries the port: browsers send a host's cookies to all its
ports, so two studios on one computer keep their tokens apart.
"""

from __future__ import annotations

import hmac
import secrets
from collections.abc import Mapping
from typing import TYPE_CHECKING
from urllib.parse import parse_qs

from starlette.responses import PlainTextResponse

if TYPE_CHECKING:
    from starlette.types import Scope

LOOPBACK_NAMES = ("127.0.0.1", "localhost", "[::1]")
TOKEN_BYTES = 24            # 32 URL-safe characters: Jupyter uses 24 bytes too


def new_token() -> str:
    """A fresh random token for one launch."""
    return secrets.token_urlsafe(TOKEN_BYTES)


def cookie_name(port: int) -> str:
    return f"colc-studio-token-{port}"


def _headers(scope) -> dict:
    return {k.decode("latin-1").lower(): v.decode("latin-1")
            for k, v in scope.get("headers", [])}


def _cookies(header: str) -> dict[str, str]:
    out: dict[str, str] = {}
    for part in header.split(";"):
        name, _, value = part.strip().partition("=")
        if name:
            out.setdefault(name, value)
    return out


def _same(given, token) -> bool:
    # constant time: a token is not guessed one character at a time
    return isinstance(given, str) and hmac.compare_digest(given.encode(), token.encode())


class Door:
    """ASGI middleware: refuse a request for another host, from another origin or
    without the token (403, nothing else happens); a first visit with `?token=`
    gets the cookie that lets the page's later requests and its websocket in."""

    def __init__(self, app, port_of, token: str) -> None:
        if not token:
            raise ValueError("the studio needs a token")
        self.app = app
        self.port_of = port_of          # the port the server listens on (known once bound)
        self.token = token

    def allowed_hosts(self) -> set[str]:
        port = self.port_of()
        return {f"{name}:{port}" for name in LOOPBACK_NAMES}

    def refusal(self, scope: Scope, headers: Mapping[str, str]) -> tuple[str | None, bool]:
        """Why a request may not come in, or None (and whether it brought the token
        in its address, so its answer sets the cookie)."""
        hosts = self.allowed_hosts()
        host = headers.get("host", "")
        origin = headers.get("origin")
        if host not in hosts:
            return f"host '{host}' is not this studio's (it serves {min(hosts)})", False
        if origin is not None and origin not in {f"http://{h}" for h in hosts}:
            return f"requests from '{origin}' are refused", False
        query = parse_qs(scope.get("query_string", b"").decode("latin-1"))
        if any(_same(given, self.token) for given in query.get("token", [])):
            return None, True
        if _same(_cookies(headers.get("cookie", "")).get(cookie_name(self.port_of())),
                 self.token):
            return None, False
        scheme, _, given = headers.get("authorization", "").partition(" ")
        if scheme.lower() == "token" and _same(given.strip(), self.token):
            return None, False
        return ("this studio needs its token: open the address `colc studio` printed "
                "(it ends in ?token=...)"), False

    async def __call__(self, scope, receive, send):
        if scope["type"] not in ("http", "websocket"):
            return await self.app(scope, receive, send)
        why, from_address = self.refusal(scope, _headers(scope))
        if why is None:
            if from_address and scope["type"] == "http":
                send = self._setting_cookie(send)
            return await self.app(scope, receive, send)
        if scope["type"] == "websocket":
            await receive()                 # websocket.connect
            await send({"type": "websocket.close", "code": 1008, "reason": why[:120]})
            return
        response = PlainTextResponse(f"colc studio: {why}\n", status_code=403)
        await response(scope, receive, send)

    def _setting_cookie(self, send):
        cookie = (f"{cookie_name(self.port_of())}={self.token}; Path=/; HttpOnly; "
                  f"SameSite=Strict").encode("latin-1")

        async def sending(message) -> None:
            if message["type"] == "http.response.start":
                message = {**message, "headers": [*message.get("headers", []),
                                                  (b"set-cookie", cookie)]}
            await send(message)
        return sending
