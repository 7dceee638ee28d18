"""`colc studio [FILE]`: CommonLang Studio, a block editor with live code and
simulation, served on this computer (docs/studio.md)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING

from commonlang.cli.options import DeprecatedAlias
from commonlang.platform.errors import UsageError

if TYPE_CHECKING:
    from commonlang.console import Console
    from commonlang.platform.options import Subcommands

DEFAULT_PORT = 8765
GRACEFUL_S = 10                 # what uvicorn waits for open connections when stopping


def register(sub: Subcommands) -> None:
    p = sub.add_parser("studio", help="open CommonLang Studio: blocks, text, generated code "
                                      "and simulation in the browser",
                       description="Serve CommonLang Studio on 127.0.0.1 for the current "
                                   "folder: edit a script as blocks or text, see the checker's "
                                   "diagnostics and every robot's generated program live, "
                                   "simulate, build and flash. Only .commonlang files in this "
                                   "folder (and below) can be opened and saved.")
    p.add_argument("file", nargs="?", metavar="FILE",
                   help="the .commonlang file to open first (inside the current folder)")
    # (--port is a serial port in every other command: the studio's is --http-port)
    p.add_argument("--http-port", type=int, default=DEFAULT_PORT, metavar="N",
                   help=f"the TCP port the studio serves on (default {DEFAULT_PORT}; 0: any "
                        f"free port)")
    p.add_argument("--port", dest="http_port", type=int, action=DeprecatedAlias,
                   new="--http-port N", help=argparse.SUPPRESS)
    p.add_argument("--no-browser", action="store_true",
                   help="only print the address (with its token); do not open a browser")
    p.add_argument("--token", metavar="TOKEN",
                   help="the token every request must carry (default: a new random one "
                        "per launch, printed in the address)")
    p.set_defaults(func=run_studio, failed_note=None)


def _studio_server(config, running):
    """A uvicorn server whose SIGTERM and Ctrl+C first end the studio's running jobs
    and their child processes (stopping.py): a worker thread in a simulation would
    otherwise keep the process, and its simavr, alive."""
    import uvicorn

    class StudioServer(uvicorn.Server):
        def handle_exit(self, sig, frame) -> None:
            running.stop()
            super().handle_exit(sig, frame)

    return StudioServer(config)


def run_studio(args: argparse.Namespace, console: Console) -> int:
    import socket
    import threading
    import webbrowser

    from commonlang.platform.extras import require

    for module in ("starlette", "uvicorn", "websockets", "psutil"):
        require(module, "colc studio")
    import uvicorn
    import uvicorn.config

    from commonlang.studio.door import new_token
    from commonlang.studio.incoming import MAX_REQUEST_BYTES
    from commonlang.studio.server import create_app
    from commonlang.studio.stopping import Jobs
    root = Path.cwd().resolve()
    first = None
    if args.file is not None:
        from commonlang.studio.folder import Folder, FolderError

        try:
            relative = Path(args.file).resolve().relative_to(root).as_posix()
            Folder(root).resolve(relative)
        except (ValueError, FolderError):
            raise UsageError(f"{args.file}: the studio opens .commonlang files inside the "
                             f"folder it is started in ({root}); start it there") from None
        if not (root / relative).is_file():
            raise UsageError(f"{args.file}: no such file")
        first = relative
    if not 0 <= args.http_port <= 65535:
        raise UsageError(f"--http-port {args.http_port}: a port is 0 to 65535")
    token = new_token() if args.token is None else args.token
    if not token or not all(c.isalnum() or c in "-_.~" for c in token):
        raise UsageError("--token: a token is one or more letters, digits, '-', '_', '.' "
                         "or '~' (it goes into the address)")
    listener = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    listener.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        listener.bind(("127.0.0.1", args.http_port))
    except OSError as exc:
        listener.close()
        raise UsageError(f"--http-port {args.http_port}: cannot listen there ({exc.strerror}); "
                         f"choose another port, or 0 for any free one") from None
    # listening before the address is printed: a browser (or a test) that connects at
    # once waits in the backlog until uvicorn serves, instead of being refused
    listener.listen(64)
    port = listener.getsockname()[1]
    running = Jobs()
    app = create_app(root, first, port_of=lambda: port, token=token, running=running)
    # uvicorn's own websockets implementation; older releases have only the legacy one
    ws = "websockets-sansio" if "websockets-sansio" in uvicorn.config.WS_PROTOCOLS \
        else "websockets"
    server = _studio_server(uvicorn.Config(
        app, log_level="warning", ws=ws, lifespan="off", ws_max_size=MAX_REQUEST_BYTES,
        timeout_graceful_shutdown=GRACEFUL_S), running)
    url = f"http://127.0.0.1:{port}/?token={token}"
    console.info(f"colc studio: {root} at {url} (Ctrl+C stops it)")
    console.out.flush()
    if not args.no_browser:
        threading.Timer(0.5, webbrowser.open, (url,)).start()
    server.run(sockets=[listener])
    return 0
