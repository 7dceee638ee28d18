"""The studio's web server: the page, its static assets, a JSON API and a websocket.

Starlette (on uvicorn) serves it: an ASGI app whose API tests run in-process
with Starlette's TestClient, websocket included, and uvicorn, the server it is
made for. It listens on the loopback interface only; door.py decides who may come
in (this host, this origin, this launch's token) before anything else runs, and
incoming.py reads what comes in with limits (body size while it arrives, strict
JSON).

API (JSON in and out; errors are {"error": message} with 400, 403, 404, 409, 413, or
503 while the studio stops):
  GET  /api/session             the folder, the file to open, the files and scenarios
  GET  /api/file?name=N         {"name", "text"}
  PUT  /api/file                {"name", "text", "create"?} -> saved (create: only a
                                file that does not exist yet, else 409)
  GET  /api/palette?name=N      the robot palette (palette.py)
  POST /api/text                {"name", "text"} -> the view of that text (analysis.py)
  POST /api/blocks              {"name", "blocks"} -> the view of those blocks
  POST /api/simulate            {"name", "text", "scenario"?, "target"?, "duration_ms"?,
                                "fleet"?, "seed"?} (simulation.py)
  WS   /ws                      {"id", "kind": text|blocks|simulate|build|flash, ...}:
                                replies {"id", "kind": "view"|"simulation"|"line"|
                                "done"|"error", ...}; build and flash stream their lines
"""

from __future__ import annotations

import asyncio
import traceback
from collections.abc import Callable
from pathlib import Path

from starlette.applications import Starlette
from starlette.responses import FileResponse, JSONResponse, PlainTextResponse, Response
from starlette.routing import Mount, Route, WebSocketRoute
from starlette.staticfiles import StaticFiles
from starlette.websockets import WebSocket, WebSocketDisconnect

from commonlang.editor.vocabulary import vocabulary
from commonlang.studio import analysis, jobs
from commonlang.studio import simulation as simulator
from commonlang.studio.door import Door
from commonlang.studio.folder import SCENARIO_SUFFIX, Folder, FolderError
from commonlang.studio.incoming import RequestError, parse_object, read_body
from commonlang.studio.palette import palette
from commonlang.studio.stopping import Jobs, Stopping

STATIC = Path(__file__).resolve().parent / "static"


def create_app(root: str | Path, first_file: str | None = None,
               port_of: Callable[[], int] = lambda: 8000, *, token: str,
               running: Jobs | None = None) -> Door:
    """The studio app for a folder; `first_file` (a name inside it) opens first.
    Every request needs `token` (door.py); `running` counts the jobs (simulate,
    build, flash) so that stopping the server can end them (stopping.py)."""
    folder = Folder(root)
    running = running if running is not None else Jobs()

    async def body(request) -> dict:
        return parse_object(await read_body(request))

    def text_field(data, key, required=True):
        value = data.get(key)
        if value is None and not required:
            return None
        if not isinstance(value, str):
            raise RequestError(400, f"'{key}' must be a string")
        return value

    def guarded(handler):
        async def run(request):
            try:
                return JSONResponse(await handler(request))
            except RequestError as exc:
                return JSONResponse({"error": str(exc)}, status_code=exc.status)
            except FolderError as exc:
                return JSONResponse({"error": str(exc)}, status_code=403)
            except FileNotFoundError as exc:
                return JSONResponse({"error": f"no file '{exc}'"}, status_code=404)
            except FileExistsError as exc:
                return JSONResponse({"error": f"'{exc}' exists already"}, status_code=409)
            except Stopping as exc:
                return JSONResponse({"error": str(exc)}, status_code=503)
        return run

    async def index(request):
        page = STATIC / "index.html"
        if not page.is_file():
            return PlainTextResponse("colc studio: the page is not built "
                                     "(cd studio/web && npm ci && npm run build)\n", 500)
        return FileResponse(page, headers={"Cache-Control": "no-store"})

    async def session(request):
        words = vocabulary()
        return {"folder": str(folder.root), "file": first_file, "files": folder.listing(),
                "scenarios": folder.listing(SCENARIO_SUFFIX),
                "vocabulary": {"keywords": list(words.keywords), "types": list(words.types),
                               "booleans": list(words.booleans)}}

    async def read_file(request):
        name = request.query_params.get("name", "")
        return {"name": name, "text": folder.read(name)}

    async def save_file(request):
        data = await body(request)
        name, text = text_field(data, "name"), text_field(data, "text")
        if data.get("create") is True and folder.resolve(name).exists():
            raise FileExistsError(name)
        folder.save(name, text)
        return {"name": name, "saved": True, "files": folder.listing()}

    async def robot_palette(request):
        path = folder.resolve(request.query_params.get("name", ""))
        return await asyncio.to_thread(palette, path)

    def view(data):
        name = text_field(data, "name")
        path = folder.resolve(name)
        if "blocks" in data:
            if not isinstance(data["blocks"], dict):
                raise RequestError(400, "'blocks' must be a Blockly workspace (an object)")
            return analysis.view_of_blocks(path, data["blocks"])
        return analysis.view_of_text(path, text_field(data, "text"))

    async def text_view(request):
        data = await body(request)
        data.pop("blocks", None)
        return await asyncio.to_thread(view, data)

    async def blocks_view(request):
        data = await body(request)
        if "blocks" not in data:
            raise RequestError(400, "'blocks' is missing")
        return await asyncio.to_thread(view, data)

    def simulation(data):
        path = folder.resolve(text_field(data, "name"))
        scenario = text_field(data, "scenario", required=False)
        duration = data.get("duration_ms")
        if duration is not None and (not isinstance(duration, (int, float)) or
                                     isinstance(duration, bool) or
                                     not 0 < duration <= 600_000):
            raise RequestError(400, "'duration_ms' must be a number of milliseconds "
                                    "up to 600000")
        seed = data.get("seed", 0)
        if not isinstance(seed, int) or isinstance(seed, bool):
            raise RequestError(400, "'seed' must be an integer")
        with running.job():
            return simulator.simulate(
                path, text_field(data, "text"),
                folder.resolve(scenario, SCENARIO_SUFFIX) if scenario else None,
                text_field(data, "target", required=False), duration,
                fleet=data.get("fleet") is True, seed=seed, stopping=running.stopping)

    async def simulate(request):
        return await asyncio.to_thread(simulation, await body(request))

    def command(data, emit):
        path = folder.resolve(text_field(data, "name"))
        kind = data.get("kind")
        argv = [kind, str(path), "-o", str(folder.root / "build")]
        if kind == "build" and data.get("compile"):
            argv.append("--compile")
        target = text_field(data, "target", required=False)
        if target:
            argv += ["--target", target]
        if kind == "flash":
            # the deployers' own options: a board's serial port, an SSH robot's host
            for key in ("port", "host"):
                value = text_field(data, key, required=False)
                if value:
                    argv += [f"--{key}", value]
        with running.job():
            return jobs.run_command(argv, emit)

    async def socket(ws: WebSocket):
        await ws.accept()
        loop = asyncio.get_running_loop()
        try:
            while True:
                message = await ws.receive()
                if message["type"] == "websocket.disconnect":
                    return
                try:
                    # a binary frame is read as UTF-8 JSON too (parse_object says
                    # when it is not)
                    data = parse_object(message.get("text") or message.get("bytes") or b"")
                except RequestError as exc:
                    await ws.send_json({"kind": "error", "error": str(exc)})
                    continue
                asked = data.get("id")
                kind = data.get("kind")
                try:
                    if kind in ("text", "blocks"):
                        if kind == "text":
                            data.pop("blocks", None)
                        result = await asyncio.to_thread(view, data)
                        await ws.send_json({"id": asked, "kind": "view", **result})
                    elif kind == "simulate":
                        result = await asyncio.to_thread(simulation, data)
                        await ws.send_json({"id": asked, "kind": "simulation", **result})
                    elif kind in ("build", "flash"):
                        queue: asyncio.Queue[tuple[str, str]] = asyncio.Queue()

                        def emit(stream, line, queue=queue) -> None:
                            loop.call_soon_threadsafe(queue.put_nowait, (stream, line))
                        job = asyncio.ensure_future(asyncio.to_thread(command, data, emit))
                        while not (job.done() and queue.empty()):
                            try:
                                stream, line = await asyncio.wait_for(queue.get(), 0.1)
                            except asyncio.TimeoutError:
                                continue
                            await ws.send_json({"id": asked, "kind": "line",
                                                "stream": stream, "line": line})
                        await ws.send_json({"id": asked, "kind": "done", "job": kind,
                                            "status": job.result()})
                    else:
                        raise RequestError(400, f"unknown kind of message '{kind}'")
                except (RequestError, FolderError, FileNotFoundError, Stopping) as exc:
                    await ws.send_json({"id": asked, "kind": "error", "error": str(exc)})
                except WebSocketDisconnect:
                    raise
                except Exception as exc:
                    traceback.print_exc()
                    await ws.send_json({"id": asked, "kind": "error",
                                        "error": f"colc studio failed: {type(exc).__name__}: "
                                                 f"{exc} (a bug: please report it)"})
        except WebSocketDisconnect:
            return

    routes = [
        Route("/", index),
        Route("/favicon.ico", lambda request: Response(status_code=204)),
        Route("/api/session", guarded(session)),
        Route("/api/file", guarded(read_file), methods=["GET"]),
        Route("/api/file", guarded(save_file), methods=["PUT"]),
        Route("/api/palette", guarded(robot_palette)),
        Route("/api/text", guarded(text_view), methods=["POST"]),
        Route("/api/blocks", guarded(blocks_view), methods=["POST"]),
        Route("/api/simulate", guarded(simulate), methods=["POST"]),
        WebSocketRoute("/ws", socket),
    ]
    if STATIC.is_dir():
        routes.append(Mount("/static", StaticFiles(directory=STATIC), name="static"))
    app = Starlette(routes=routes)
    return Door(app, port_of, token)
