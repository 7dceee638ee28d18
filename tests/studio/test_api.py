"""The studio server's API (commonlang/studio/server.py), in-process through
Starlette's TestClient: what it answers, and what it refuses."""

from __future__ import annotations

import os
import shutil

import pytest

from starlette.testclient import TestClient
from starlette.websockets import WebSocketDisconnect

from colc_testing import ROOT
from commonlang.studio.server import create_app

PORT = 8123
BASE = f"http://127.0.0.1:{PORT}"
TOKEN = "a-test-token-of-this-launch"
WITH_TOKEN = {"Authorization": f"token {TOKEN}"}


@pytest.fixture
def folder(tmp_path):
    work = tmp_path / "work"
    (work / "scenarios").mkdir(parents=True)
    for name in ("MyScript", "BumpCounter"):
        shutil.copy(ROOT / "examples" / f"{name}.commonlang", work)
    shutil.copy(ROOT / "examples" / "scenarios" / "whisker.toml", work / "scenarios")
    (tmp_path / "Secret.commonlang").write_text("outside\n")
    return work


@pytest.fixture
def client(folder):
    app = create_app(folder, "MyScript.commonlang", port_of=lambda: PORT, token=TOKEN)
    with TestClient(app, base_url=BASE, headers=WITH_TOKEN) as c:
        yield c


def test_the_session_names_the_folder_its_files_and_scenarios(client, folder):
    session = client.get("/api/session").json()
    assert session["folder"] == str(folder.resolve())
    assert session["file"] == "MyScript.commonlang"
    assert session["files"] == ["BumpCounter.commonlang", "MyScript.commonlang"]
    assert session["scenarios"] == ["scenarios/whisker.toml"]
    assert "metamethodscollection" in session["vocabulary"]["keywords"]


def test_the_page_and_its_bundle_are_served(client):
    page = client.get("/")
    assert page.status_code == 200 and 'src="static/studio.js"' in page.text
    bundle = client.get("/static/studio.js")
    assert bundle.status_code == 200 and len(bundle.content) > 100_000
    assert client.get("/static/media/sprites.png").status_code == 200


def test_a_file_is_read_and_saved(client, folder):
    text = client.get("/api/file", params={"name": "MyScript.commonlang"}).json()["text"]
    assert text == (folder / "MyScript.commonlang").read_text()
    answer = client.put("/api/file", json={"name": "MyScript.commonlang", "text": "x\n"})
    assert answer.status_code == 200
    assert (folder / "MyScript.commonlang").read_text() == "x\n"
    assert client.put("/api/file", json={"name": "New.commonlang", "text": "y\n"}).status_code \
        == 200
    assert (folder / "New.commonlang").read_text() == "y\n"


@pytest.mark.parametrize("name", ["../Secret.commonlang", "/etc/passwd",
                                  "sub/../../Secret.commonlang", "scenarios/whisker.toml", "MyScript.py", "", "~/x.commonlang",
                                  "a\\..\\..\\Secret.commonlang"])
def test_paths_outside_the_folder_or_not_commonlang_are_refused(client, name):
    assert client.get("/api/file", params={"name": name}).status_code == 403
    answer = client.put("/api/file", json={"name": name, "text": "pwned"})
    assert answer.status_code == 403, answer.text
    assert "error" in answer.json()


def test_a_symbolic_link_out_of_the_folder_is_refused(client, folder):
    os.symlink(folder.parent / "Secret.commonlang", folder / "Link.commonlang")
    assert client.get("/api/file", params={"name": "Link.commonlang"}).status_code == 403
    assert client.put("/api/file", json={"name": "Link.commonlang", "text": "pwned"}) \
        .status_code == 403
    assert (folder.parent / "Secret.commonlang").read_text() == "outside\n"
    assert "Link.commonlang" not in client.get("/api/session").json()["files"]


def test_a_missing_file_is_404(client):
    assert client.get("/api/file", params={"name": "Nope.commonlang"}).status_code == 404


@pytest.mark.parametrize("body", [b"not json", b"[1, 2]", b'{"name": 3, "text": "x"}',
                                  b'{"name": "MyScript.commonlang"}'])
def test_bad_requests_are_400(client, body):
    for path in ("/api/text", "/api/blocks", "/api/simulate"):
        answer = client.post(path, content=body, headers={"Content-Type": "application/json"})
        assert answer.status_code == 400, (path, body, answer.text)
        assert answer.json()["error"]


def test_a_huge_request_is_413(client):
    answer = client.post("/api/text", content=b"x" * 4_000_001)
    assert answer.status_code == 413


@pytest.mark.parametrize("origin", ["http://evil.example", f"http://127.0.0.1:{PORT + 1}",
                                    "null", f"https://127.0.0.1:{PORT}"])
def test_foreign_origins_are_refused(client, folder, origin):
    before = (folder / "MyScript.commonlang").read_text()
    answer = client.put("/api/file", json={"name": "MyScript.commonlang", "text": "x"},
                        headers={"Origin": origin})
    assert answer.status_code == 403
    assert client.get("/api/session", headers={"Origin": origin}).status_code == 403
    assert (folder / "MyScript.commonlang").read_text() == before
    with pytest.raises(WebSocketDisconnect):
        with client.websocket_connect(f"ws://127.0.0.1:{PORT}/ws",
                                      headers={"Origin": origin}) as ws:
            ws.receive_json()


def test_the_own_origin_is_served(client):
    for host in ("127.0.0.1", "localhost"):
        answer = client.get("/api/session", headers={"Origin": f"http://{host}:{PORT}"})
        assert answer.status_code == 200


@pytest.mark.parametrize("host", ["evil.example", f"evil.example:{PORT}", "127.0.0.1:1",
                                  "192.168.1.2:8123", ""])
def test_another_host_name_is_refused(folder, host):
    """DNS rebinding: a name of another site that points at 127.0.0.1."""
    app = create_app(folder, None, port_of=lambda: PORT, token=TOKEN)
    with TestClient(app, base_url=BASE, headers=WITH_TOKEN) as c:
        assert c.get("/api/session", headers={"Host": host}).status_code == 403


def test_the_view_of_a_text_has_blocks_diagnostics_and_the_generated_programs(client, folder):
    text = (folder / "MyScript.commonlang").read_text()
    view = client.post("/api/text", json={"name": "MyScript.commonlang", "text": text}).json()
    assert view["diagnostics"] == []
    assert view["blocks"]["blocks"]["blocks"][0]["type"] == "cl_comment"
    paths = sorted(g["path"] for g in view["generated"])
    assert paths == ["ArduinoShieldBot/MyScriptShieldBot1/MyScriptShieldBot1.ino",
                     "LegoMindstormsEV3/MyScriptEV3_1.py"]
    sketch = next(g for g in view["generated"] if g["language"] == "cpp")["text"]
    assert "void loop()" in sketch and "generated from MyScript.commonlang" in sketch
    assert {r["config"] for r in view["robots"]} == {"EV3_1", "ShieldBot1"}


def test_an_error_is_in_the_text_and_on_its_block(client, folder):
    text = (folder / "MyScript.commonlang").read_text().replace("TurnLeft(90)", 'TurnLeft("x")')
    view = client.post("/api/text", json={"name": "MyScript.commonlang", "text": text}).json()
    errors = [d for d in view["diagnostics"] if d["severity"] == "error"]
    assert len(errors) == 1 and errors[0]["line"] == 8
    assert errors[0]["code"] == "E0309"             # the page can link `colc explain`
    on_blocks = [d for d in view["block_diagnostics"] if d["severity"] == "error"]
    assert len(on_blocks) == 1 and on_blocks[0]["message"] == errors[0]["message"]
    assert view["generated"] == []


def test_a_text_that_does_not_parse_keeps_its_diagnostic_and_no_blocks(client):
    view = client.post("/api/text", json={"name": "MyScript.commonlang",
                                          "text": "script {"}).json()
    assert view["blocks"] is None
    assert view["diagnostics"][0]["line"] == 1


def test_blocks_become_text(client, folder):
    text = (folder / "BumpCounter.commonlang").read_text()
    blocks = client.post("/api/text", json={"name": "BumpCounter.commonlang",
                                            "text": text}).json()["blocks"]
    view = client.post("/api/blocks", json={"name": "BumpCounter.commonlang",
                                            "blocks": blocks}).json()
    assert view["text"] == text
    # the EV3 lacks LightOn: the compiler's warning lands on the LightOn block
    lacking = [d for d in view["block_diagnostics"] if "LightOn" in d["message"]]
    assert lacking and all(d["severity"] == "warning" for d in lacking)


def test_the_palette_has_every_metamethod_with_types_and_docs(client):
    palette = client.get("/api/palette", params={"name": "MyScript.commonlang"}).json()
    move = next(m for m in palette["metamethods"] if m["name"] == "MoveForward")
    assert move["params"] == [["int", "time"]] and move["returns"] == "void"
    assert all(d["doc"] for d in move["docs"])
    assert set(move["kinds"]) >= {"ArduinoShieldBot", "LegoMindstormsEV3"}
    assert palette["configurations"]["EV3_1"] == "LegoMindstormsEV3"
    # the facts the robot kinds' <world> declare, for the Goals blocks
    placed = next(f for f in palette["facts"] if f["name"] == "placed")
    assert placed["types"] == ["item", "room"] and all(d["doc"] for d in placed["docs"])
    assert {f["name"] for f in palette["facts"]} >= {"at", "path", "carrying", "free"}


def test_the_websocket_gives_views_and_refuses_nonsense(client, folder):
    text = (folder / "MyScript.commonlang").read_text()
    with client.websocket_connect(f"ws://127.0.0.1:{PORT}/ws") as ws:
        ws.send_json({"id": 1, "kind": "text", "name": "MyScript.commonlang", "text": text})
        view = ws.receive_json()
        assert view["id"] == 1 and view["kind"] == "view" and len(view["generated"]) == 2
        ws.send_text("[]")
        assert ws.receive_json()["kind"] == "error"
        ws.send_json({"id": 2, "kind": "text", "name": "../Secret.commonlang", "text": text})
        refused = ws.receive_json()
        assert refused["kind"] == "error" and "outside" in refused["error"]
        ws.send_json({"id": 3, "kind": "format-disk"})
        assert ws.receive_json()["kind"] == "error"


def test_simulate_runs_colc_sim_and_returns_paths_and_traces(client, folder):
    text = (folder / "MyScript.commonlang").read_text()
    result = client.post("/api/simulate", json={
        "name": "MyScript.commonlang", "text": text, "scenario": "scenarios/whisker.toml",
        "target": "EV3_1", "duration_ms": 2000}).json()
    assert result["ok"], result
    (run,) = result["runs"]
    assert run["config"] == "EV3_1" and run["end"][0] == 2000
    assert any(e[1] == "meta" and e[2] == "MoveForward" for e in run["events"])
    assert len(run["path"]) > 10
    assert client.post("/api/simulate", json={
        "name": "MyScript.commonlang", "text": text, "scenario": "../x.toml"}).status_code == 403
    assert client.post("/api/simulate", json={
        "name": "MyScript.commonlang", "text": text, "duration_ms": -1}).status_code == 400


def test_build_streams_the_commands_lines(client, folder):
    with client.websocket_connect(f"ws://127.0.0.1:{PORT}/ws") as ws:
        ws.send_json({"id": 7, "kind": "build", "name": "MyScript.commonlang"})
        lines = []
        while True:
            message = ws.receive_json()
            if message["kind"] != "line":
                break
            lines.append(message["line"])
        assert message == {"id": 7, "kind": "done", "job": "build", "status": 0}
        assert any(line.startswith("colc: wrote ") for line in lines)
        assert (folder / "build" / "LegoMindstormsEV3" / "MyScriptEV3_1.py").is_file()
        # a flash without a robot attached: the command's own error, in the page
        ws.send_json({"id": 8, "kind": "flash", "name": "MyScript.commonlang"})
        lines = []
        while (message := ws.receive_json())["kind"] == "line":
            lines.append(message["line"])
        assert message["status"] == 2
        assert any("--target" in line for line in lines)


def test_simulate_a_fleet_like_colc_sim_fleet(client, folder):
    shutil.copy(ROOT / "examples" / "Messages.commonlang", folder)
    shutil.copy(ROOT / "examples" / "scenarios" / "messages.toml", folder / "scenarios")
    result = client.post("/api/simulate", json={
        "name": "Messages.commonlang", "text": (folder / "Messages.commonlang").read_text(),
        "scenario": "scenarios/messages.toml", "duration_ms": 3000, "fleet": True}).json()
    assert result["ok"], result
    labels = [run["label"] for run in result["runs"]]
    assert labels == ["Coordinator/EV3_1", "Follower/ShieldBot1", "Follower/EV3_1"]
    sources = {e[1] for run in result["runs"] for e in run["events"]}
    assert {"send", "receive"} <= sources


def job_lines(ws, message):
    ws.send_json(message)
    lines = []
    while (answer := ws.receive_json())["kind"] == "line":
        lines.append(answer["line"])
    return lines, answer


def test_build_compiles_firmware_and_deploy_names_its_failure(client, folder):
    with client.websocket_connect(f"ws://127.0.0.1:{PORT}/ws") as ws:
        lines, done = job_lines(ws, {"id": 1, "kind": "build", "name": "MyScript.commonlang",
                                     "compile": True})
        assert done["status"] == 0, lines
        assert any(line.startswith("Sketch uses ") for line in lines)
        assert (folder / "build" / "ArduinoShieldBot" / "MyScriptShieldBot1" /
                "MyScriptShieldBot1.ino.hex").is_file()
        # deploying to an EV3 whose name does not resolve: ssh's own cause, as
        # `colc flash` prints it
        lines, done = job_lines(ws, {"id": 2, "kind": "flash", "name": "MyScript.commonlang",
                                     "target": "EV3_1", "host": "robot.invalid"})
        assert done["status"] == 1
        assert any("Could not resolve hostname robot.invalid" in line for line in lines), lines


def test_simulate_lists_a_robot_it_cannot_run_and_runs_the_others(client, folder):
    """simavr runs no ESP8266: the others still run (alone or as a fleet), and the
    page says which one did not, and why."""
    text = (folder / "MyScript.commonlang").read_text().replace(
        "(ArduinoShieldBot, ShieldBot1)",
        "(ESP8266ShieldBot, ShieldBotWiFi1), (ArduinoShieldBot, ShieldBot1)")
    request = {"name": "MyScript.commonlang", "text": text,
               "scenario": "scenarios/whisker.toml", "duration_ms": 1000}
    result = client.post("/api/simulate", json=request).json()
    assert result["ok"], result
    assert [r["config"] for r in result["runs"]] == ["EV3_1", "ShieldBot1"]
    (skipped,) = result["skipped"]
    assert (skipped["config"], skipped["kind"]) == ("ShieldBotWiFi1", "ESP8266ShieldBot")
    assert "esp8266" in skipped["reason"]
    # the one it cannot run, chosen alone: nothing runs, and it says why
    alone = client.post("/api/simulate", json={**request, "target": "ShieldBotWiFi1"}).json()
    assert not alone["ok"] and alone["skipped"][0]["config"] == "ShieldBotWiFi1"
    # as a fleet too: the others run together, the ESP8266 is listed
    fleet = client.post("/api/simulate", json={**request, "fleet": True}).json()
    assert fleet["ok"], fleet
    assert [r["label"] for r in fleet["runs"]] == ["MyScript/EV3_1", "MyScript/ShieldBot1"]
    assert [s["config"] for s in fleet["skipped"]] == ["ShieldBotWiFi1"]
    # the same result as without the ESP8266 in the file: it is only left out
    plain = client.post("/api/simulate", json={
        **request, "text": (folder / "MyScript.commonlang").read_text()}).json()
    assert [r["events"] for r in plain["runs"]] == [r["events"] for r in result["runs"]]


def test_simulate_marks_the_bumps_where_they_happened(client, folder):
    text = (folder / "MyScript.commonlang").read_text()
    result = client.post("/api/simulate", json={
        "name": "MyScript.commonlang", "text": text, "scenario": "scenarios/whisker.toml",
        "duration_ms": 1500}).json()
    assert result["arena"] is None and result["skipped"] == []
    for run in result["runs"]:
        (bump,) = [m for m in run["marks"] if m[3] == "bump"]
        assert bump[0] == 450.0                     # the scenario's bump
        at = max((p for p in run["path"] if p[0] <= 450.0), key=lambda p: p[0])
        assert bump[1:3] == pytest.approx(at[1:3], abs=5.0)
        assert bump[2] > 20                         # it had driven forward (+y) by then
        assert run["radius_mm"] > 30
    # the Shield-Bot's two whiskers pressed at once are one bump
    shield = next(r for r in result["runs"] if r["config"] == "ShieldBot1")
    assert "left_whisker" in shield["marks"][0][4] and "right_whisker" in shield["marks"][0][4]


def test_simulate_a_fleet_on_an_arena_gives_walls_boxes_contacts_and_messages(client, folder):
    shutil.copy(ROOT / "examples" / "Messages.commonlang", folder)
    shutil.copy(ROOT / "examples" / "scenarios" / "fleet-arena.toml", folder / "scenarios")
    result = client.post("/api/simulate", json={
        "name": "Messages.commonlang", "text": (folder / "Messages.commonlang").read_text(),
        "scenario": "scenarios/fleet-arena.toml", "fleet": True}).json()
    assert result["ok"], result
    arena = result["arena"]
    assert arena["walls"][2] == [2000.0, 1500.0, 0.0, 1500.0]
    assert arena["wall_names"][:4] == ["edge south", "edge east", "edge north", "edge west"]
    assert arena["boxes"] == [[900.0, 720.0, 1100.0, 900.0]]
    runs = {r["label"]: r for r in result["runs"]}
    assert runs["Follower/EV3_1"]["path"][0][1:3] == [1600.0, 1330.0]     # its [start]
    contacts = {label: [m[4] for m in r["marks"] if m[3] == "contact"]
                for label, r in runs.items()}
    assert "contact: edge north" in contacts["Follower/EV3_1"]
    assert "contact: obstacle 1" in contacts["Follower/ShieldBot1"]
    sent = [m for m in runs["Coordinator/EV3_1"]["marks"] if m[3] == "send"]
    got = [m for m in runs["Follower/ShieldBot1"]["marks"] if m[3] == "receive"]
    assert sent and got and got[0][0] > sent[0][0]
    assert got[0][4].endswith("from Coordinator/EV3_1")


def test_the_view_names_every_call_with_its_place(client, folder):
    text = (folder / "MyScript.commonlang").read_text()
    view = client.post("/api/text", json={"name": "MyScript.commonlang", "text": text}).json()
    lines = text.splitlines()
    assert [c["name"] for c in view["calls"]] == [
        "ReadSensors", "Touching", "MoveBackward", "TurnLeft", "MoveForward"]
    for call in view["calls"]:
        assert lines[call["line"] - 1][call["col"] - 1:].startswith(call["name"] + "(")
