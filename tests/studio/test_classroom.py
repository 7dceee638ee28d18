"""CommonLang Studio in a classroom (issue 24), in Debian's headless Chromium at
1366x768 through Playwright: work is never lost (unsaved marker, Ctrl/Cmd+S,
drafts after a reload, a question before a switch, New), every job's status says
what happened (a failed flash in red with its cause), the code panes keep the last
good code through a syntax error, the simulator shows the arena and the robots
moving (play, pause, step, scrub, speed, the traced call in text and blocks), a
robot that cannot be simulated is listed while the others run, the layout (code
tabs, palette groups and search, wrapping text, large text, first steps), and the
token in the browser. Screenshots go to test-artifacts/studio/ (conftest.py)."""

from __future__ import annotations

import re

import pytest

from test_browser import HELPERS, open_studio, settled, views, wait_for_view

EDIT_LINE = "MoveForward(100);"


def type_after(page, line_text, typed):
    page.locator(".cm-line", has_text=line_text).first.click()
    page.keyboard.press("End")
    page.keyboard.press("Enter")
    page.keyboard.type(typed)


def editor_text(page):
    return page.evaluate("studio.editor.state.doc.toString()")


def status_of(page):
    line = page.locator("#status")
    return line.get_attribute("data-state"), line.inner_text()


def wait_status(page, state, timeout=60000):
    page.wait_for_function(f"document.getElementById('status').dataset.state === '{state}'",
                           timeout=timeout)
    return status_of(page)[1]


def record_states(page):
    """Keep every state the status line takes from now on (window.states)."""
    page.evaluate("""(() => { window.states = []; const line = document.getElementById('status');
        if (window.stateObserver) window.stateObserver.disconnect();
        window.stateObserver = new MutationObserver(() => window.states.push(line.dataset.state));
        window.stateObserver.observe(line, { attributes: true, attributeFilter: ['data-state'] });
    })()""")


def states(page):
    return page.evaluate("window.states")


def wait_unsaved(page, flag):
    page.wait_for_function(f"document.body.dataset.unsaved === '{flag}'", timeout=10000)


def test_an_edit_shows_the_unsaved_marker_and_ctrl_s_saves_it(page, start_studio, artifacts):
    studio = start_studio()
    open_studio(page, studio)
    assert page.title() == "MyScript.commonlang — CommonLang Studio"
    before = views(page)
    type_after(page, EDIT_LINE, "TurnRight(30);")
    wait_unsaved(page, "yes")
    assert page.title() == "● MyScript.commonlang — CommonLang Studio"
    assert page.locator("#file option:checked").inner_text() == "● MyScript.commonlang"
    assert page.locator("#save").inner_text() == "Save ●"
    wait_for_view(page, before)
    page.screenshot(path=str(artifacts / "unsaved-marker.png"))
    on_disk = (studio.folder / "MyScript.commonlang").read_text()
    assert "TurnRight(30);" not in on_disk
    record_states(page)
    page.keyboard.press("Control+s")
    wait_unsaved(page, "no")
    assert wait_status(page, "succeeded") == "saved MyScript.commonlang"
    assert (studio.folder / "MyScript.commonlang").read_text() == editor_text(page)
    assert states(page)[:2] == ["running", "succeeded"]
    assert page.title() == "MyScript.commonlang — CommonLang Studio"
    assert page.locator("#file option:checked").inner_text() == "MyScript.commonlang"
    # Cmd+S (a Mac's Meta), from the blocks' side this time
    page.locator("#blocks").click(position={"x": 300, "y": 650})
    type_after(page, "TurnRight(30);", "TurnRight(15);")
    wait_unsaved(page, "yes")
    page.locator("#blocks").click(position={"x": 300, "y": 650})
    page.keyboard.press("Meta+s")
    wait_unsaved(page, "no")
    assert "TurnRight(15);" in (studio.folder / "MyScript.commonlang").read_text()


def test_a_reload_asks_first_and_offers_the_draft_back(page, start_studio, artifacts):
    studio = start_studio()
    open_studio(page, studio)
    saved = (studio.folder / "MyScript.commonlang").read_text()
    type_after(page, EDIT_LINE, "TurnRight(45);")
    wait_unsaved(page, "yes")
    draft = editor_text(page)
    asked = []

    def answer(dialog):
        asked.append(dialog.type)
        dialog.accept()                     # leave the page anyway
    page.on("dialog", answer)
    page.reload()
    page.wait_for_selector("body[data-ready=yes]", timeout=30000)
    page.evaluate(HELPERS)
    assert asked == ["beforeunload"]
    assert editor_text(page) == saved               # the file as saved ...
    bar = page.locator("#draft")
    assert bar.is_visible()                          # ... and the draft offered
    assert "A draft of MyScript.commonlang" in bar.inner_text()
    page.screenshot(path=str(artifacts / "draft-offered.png"))
    before = views(page)
    page.click("#restore")
    wait_for_view(page, before)
    assert editor_text(page) == draft
    assert page.evaluate("""studio.workspace.getAllBlocks(false)
        .some((b) => b.state_ && b.state_.name === 'TurnRight')""")
    assert page.evaluate("document.body.dataset.unsaved") == "yes"
    assert not bar.is_visible()
    # discarded, it is not offered again
    page.reload()
    page.wait_for_selector("body[data-ready=yes]", timeout=30000)
    assert bar.is_visible()
    page.click("#discard")
    page.reload()
    page.wait_for_selector("body[data-ready=yes]", timeout=30000)
    assert not bar.is_visible() and editor_text(page) == saved
    assert asked == ["beforeunload", "beforeunload"]   # no change, no question


def test_a_crash_loses_nothing_typed(page, browser_context, start_studio, artifacts):
    """A page that ends without its beforeunload (a crash, a killed browser) has
    kept its draft as it was typed."""
    studio = start_studio()
    crashing = browser_context.new_page()
    open_studio(crashing, studio)
    type_after(crashing, EDIT_LINE, "TurnRight(75);")
    crashing.wait_for_function("""Object.keys(localStorage).some((k) =>
        k.startsWith('colc-studio:draft:') && localStorage[k].includes('TurnRight(75);'))""")
    crashing.close(run_before_unload=False)
    open_studio(page, studio)
    assert page.locator("#draft").is_visible()
    page.click("#restore")
    assert "TurnRight(75);" in editor_text(page)
    page.screenshot(path=str(artifacts / "draft-after-crash.png"))


def test_switching_files_asks_before_it_discards_changes(page, start_studio, artifacts):
    studio = start_studio()
    open_studio(page, studio)
    type_after(page, EDIT_LINE, "TurnRight(60);")
    wait_unsaved(page, "yes")
    edited = editor_text(page)
    questions = []
    page.once("dialog", lambda d: (questions.append(d.message), d.dismiss()))
    page.select_option("#file", "BumpCounter.commonlang")
    page.wait_for_function("document.getElementById('file').value === 'MyScript.commonlang'")
    assert "MyScript.commonlang" in questions[0] and "not saved" in questions[0]
    assert editor_text(page) == edited and page.evaluate("studio.name") == "MyScript.commonlang"
    page.once("dialog", lambda d: (questions.append(d.message), d.accept()))
    page.select_option("#file", "BumpCounter.commonlang")
    page.wait_for_function("studio.name === 'BumpCounter.commonlang'")
    settled(page)
    assert editor_text(page) == (studio.folder / "BumpCounter.commonlang").read_text()
    assert len(questions) == 2
    # back: the discarded change is gone, and no draft of it is offered
    page.select_option("#file", "MyScript.commonlang")      # nothing to lose: no question
    page.wait_for_function("studio.name === 'MyScript.commonlang'")
    settled(page)
    assert len(questions) == 2
    assert editor_text(page) == (studio.folder / "MyScript.commonlang").read_text()
    assert not page.locator("#draft").is_visible()
    page.screenshot(path=str(artifacts / "switched-files.png"))


def test_a_change_discarded_while_a_slow_file_loads_is_not_kept_as_a_draft(page, start_studio):
    """Beyond the quick server: the next file takes longer to come than the draft's
    delay after the last key (250 ms). The discarded change must not come back as a
    draft of the file it was discarded from (a keep() still to come wrote it back)."""
    import threading

    studio = start_studio()
    open_studio(page, studio)
    loaded = threading.Event()

    def slowly(route):
        loaded.wait(1.0)                        # held for a second: the draft's delay passes
        route.continue_()

    page.route(re.compile(r".*api/file\?name=BumpCounter.*"), slowly)
    type_after(page, EDIT_LINE, "TurnRight(60);")
    page.once("dialog", lambda d: d.accept())
    page.select_option("#file", "BumpCounter.commonlang")   # at once: its keep() still to come
    page.wait_for_function("studio.name === 'BumpCounter.commonlang'")
    settled(page)
    page.unroute(re.compile(r".*api/file\?name=BumpCounter.*"))
    page.select_option("#file", "MyScript.commonlang")
    page.wait_for_function("studio.name === 'MyScript.commonlang'")
    settled(page)
    assert editor_text(page) == (studio.folder / "MyScript.commonlang").read_text()
    assert not page.locator("#draft").is_visible()


def test_new_makes_a_file_and_never_overwrites_one(page, start_studio, artifacts):
    studio = start_studio()
    open_studio(page, studio)
    page.once("dialog", lambda d: d.accept("Lesson1"))
    page.click("#new")
    page.wait_for_function("studio.name === 'Lesson1.commonlang'")
    settled(page)
    made = (studio.folder / "Lesson1.commonlang").read_text()
    # a starter with the robots of the script that was open, which compiles
    assert made.startswith("script Lesson1 targets (LegoMindstormsEV3, EV3_1), "
                           "(ArduinoShieldBot, ShieldBot1) {")
    assert editor_text(page) == made
    assert page.locator("#problems li.error").count() == 0
    assert "Lesson1.commonlang" in page.locator("#file").inner_text()
    page.screenshot(path=str(artifacts / "new-file.png"))
    page.once("dialog", lambda d: d.accept("MyScript.commonlang"))
    page.click("#new")
    assert "exists already" in wait_status(page, "failed")
    assert (studio.folder / "MyScript.commonlang").read_text() != made
    assert page.evaluate("studio.name") == "Lesson1.commonlang"


def test_a_failed_flash_is_red_with_its_cause_and_the_full_log_a_click_away(
        page, start_studio, artifacts):
    studio = start_studio()
    open_studio(page, studio)
    record_states(page)
    page.click("#build")
    assert wait_status(page, "succeeded") == "Build succeeded: the programs are in build/"
    page.click("#flash")
    page.wait_for_function("document.body.dataset.job === 'failed'", timeout=60000)
    # save, build (running, succeeded); save, flash (running, failed)
    assert states(page) == ["running", "succeeded",     # save
                            "running", "succeeded",     # build
                            "running", "succeeded",     # save
                            "running", "failed"]        # flash
    state, text = status_of(page)
    assert state == "failed"
    assert text.startswith("Flash failed: ") and "--target" in text
    colour = page.evaluate("getComputedStyle(document.getElementById('status')).backgroundColor")
    red, green, blue = map(int, re.findall(r"\d+", colour)[:3])
    assert red > 150 and green < 80 and blue < 80, colour
    assert not page.locator("#log").is_visible()
    page.click("#show-log")
    log = page.locator("#log")
    assert log.is_visible()
    assert "say which robot to flash with --target" in log.inner_text()
    assert "failed (exit status 2)" in log.inner_text()
    # long lines wrap: nothing is cut off at the right edge
    assert page.evaluate("(() => { const l = document.getElementById('log'); "
                         "return l.scrollWidth <= l.clientWidth; })()")
    page.screenshot(path=str(artifacts / "flash-failed.png"))


def test_a_syntax_error_keeps_the_last_code_dimmed_under_the_error(page, start_studio, artifacts):
    studio = start_studio()
    open_studio(page, studio)
    page.click("#tabs [data-tab='code:LegoMindstormsEV3/MyScriptEV3_1.py']")
    program = page.locator("#generated .program[data-config=EV3_1]")
    assert program.is_visible()
    good = page.evaluate("studio.generated.get('LegoMindstormsEV3/MyScriptEV3_1.py')"
                         ".view.state.doc.toString()")
    before = views(page)
    page.locator(".cm-line", has_text="TurnLeft(90);").click()
    page.keyboard.press("End")
    page.keyboard.press("Backspace")          # the ';'
    wait_for_view(page, before)
    banner = page.locator("#code-error")
    assert banner.is_visible()
    assert re.search(r"MyScript\.commonlang:8:\d+: error: expected ';'", banner.inner_text()), \
        banner.inner_text()
    assert page.locator("#generated").get_attribute("data-stale") == "yes"
    assert program.is_visible()
    assert page.evaluate("studio.generated.get('LegoMindstormsEV3/MyScriptEV3_1.py')"
                         ".view.state.doc.toString()") == good
    opacity = page.evaluate("getComputedStyle(document.querySelector("
                            "'#generated .program.active .code')).opacity")
    assert float(opacity) < 0.6
    assert page.locator("#blocks").get_attribute("class") == "stale"
    page.screenshot(path=str(artifacts / "syntax-error-keeps-code.png"))
    before = views(page)
    page.keyboard.type(";")
    wait_for_view(page, before)
    assert not banner.is_visible()
    assert page.locator("#generated").get_attribute("data-stale") == "no"


def canvas_state(page):
    return page.evaluate("""(() => { const s = studio.sim;
        return { t: s.t, bodies: s.drawn.bodies, walls: s.drawn.walls, boxes: s.drawn.boxes,
                 marks: s.drawn.marks, messages: s.drawn.messages, playing: s.playing }; })()""")


def pixel(page, x, y):
    return page.evaluate(f"""(() => {{ const c = document.getElementById('sim');
        const r = studio.sim.ratio || 1;
        return Array.from(c.getContext('2d').getImageData({x} * r, {y} * r, 1, 1).data); }})()""")


def simulate(page, scenario, seconds, fleet=False):
    page.select_option("#scenario", scenario)
    page.fill("#duration", str(seconds))
    if fleet:
        page.check("#fleet")
    record_states(page)
    page.click("#simulate")
    page.wait_for_function("['playing', 'done'].includes(document.body.dataset.sim)",
                           timeout=120000)
    page.click("#play")                       # pause: the test moves the time itself
    page.wait_for_function("!studio.sim.playing")
    assert states(page) == ["running", "succeeded"]


def seek(page, t_ms):
    """Move the scrub slider there, as a user drags it."""
    page.evaluate(f"""(() => {{ const s = document.getElementById('scrub');
        s.value = '{t_ms}'; s.dispatchEvent(new Event('input')); }})()""")


def test_the_simulation_shows_the_arena_and_both_robots_moving(page, start_studio, artifacts):
    studio = start_studio()
    open_studio(page, studio)
    simulate(page, "scenarios/whisker.toml", 3)
    assert page.locator("#panel-sim").is_visible()
    seek(page, 0)
    start = canvas_state(page)
    assert [b["name"] for b in start["bodies"]] == ["EV3_1", "ShieldBot1"]
    seek(page, 400)
    early = canvas_state(page)
    seek(page, 3000)
    end = canvas_state(page)
    for a, b in zip(start["bodies"], early["bodies"]):
        assert b["y_mm"] - a["y_mm"] > 20, (a, b)   # forward: heading 90 is +y
    for a, b in zip(start["bodies"], end["bodies"]):
        assert abs(b["x_mm"] - a["x_mm"]) + abs(b["y_mm"] - a["y_mm"]) > 50, (a, b)
        assert b["heading"] != a["heading"]         # it turned after the bump
    # each body is drawn where the page says (its colour under its centre)
    for body, colour in zip(end["bodies"], ([217, 72, 15], [25, 113, 194])):
        got = pixel(page, body["x"] + 3, body["y"] + 3)
        assert all(abs(g - c) < 60 for g, c in zip(got[:3], colour)), (body, got)
    # the whisker's bump, once on each robot (the Shield-Bot's two whiskers at once: one)
    assert start["marks"] == 0 and end["marks"] == 2
    assert page.locator("#arena").bounding_box()["width"] > 500
    page.screenshot(path=str(artifacts / "simulator-whisker.png"))
    # play, pause, speed
    seek(page, 0)
    page.select_option("#speed", "0.25")
    page.click("#play")
    page.wait_for_function("studio.sim.t > 50")
    page.click("#play")
    paused = canvas_state(page)["t"]
    page.wait_for_timeout(300)
    assert canvas_state(page)["t"] == paused and paused < 1500
    # step: to the next event, its trace line current, its call marked in text and block
    seek(page, 0)
    for _ in range(400):
        page.click("#step")
        if page.evaluate("document.body.dataset.traced") == "TurnLeft":
            break
    assert page.evaluate("document.body.dataset.traced") == "TurnLeft"
    current = page.locator("#trace li.current")
    assert "meta TurnLeft 90" in current.inner_text()
    assert float(current.get_attribute("data-t")) == pytest.approx(canvas_state(page)["t"])
    assert page.locator(".cm-traced").all_inner_texts() == ["TurnLeft"]
    assert page.evaluate("""studio.workspace.getAllBlocks(false)
        .filter((b) => b.getSvgRoot().classList.contains('blocklyHighlighted'))
        .map((b) => b.state_ && b.state_.name)""") == ["TurnLeft"]
    page.screenshot(path=str(artifacts / "simulator-traced-call.png"))
    # a trace line clicked moves the time there
    first = page.locator("#trace li").first
    first.click()
    assert canvas_state(page)["t"] == pytest.approx(float(first.get_attribute("data-t")))


def test_a_fleet_on_an_arena_shows_walls_boxes_contacts_and_messages(page, start_studio,
                                                                     artifacts):
    studio = start_studio("Messages.commonlang")
    open_studio(page, studio)
    simulate(page, "scenarios/fleet-arena.toml", 6, fleet=True)
    assert page.locator("#skipped li").count() == 0
    seek(page, 6000)
    end = canvas_state(page)
    assert end["walls"] == 4 and end["boxes"] == 1
    assert [b["name"] for b in end["bodies"]] == [
        "Coordinator/EV3_1", "Follower/ShieldBot1", "Follower/EV3_1"]
    marks = page.evaluate("studio.sim.runs.map((r) => r.marks.map((m) => m[3]))")
    assert "contact" in marks[1] and "contact" in marks[2]      # the box, the north wall
    # the "go" the coordinator sends: an arrow to each follower just after it arrives
    received = page.evaluate("""studio.sim.runs[1].marks.find((m) => m[3] === 'receive'
        && m[4].includes('"go"'))[0]""")
    seek(page, int(received) + 50)
    assert canvas_state(page)["messages"] >= 1
    page.screenshot(path=str(artifacts / "simulator-fleet-arena.png"))
    seek(page, int(received) - 50)
    assert canvas_state(page)["messages"] == 0
    # the same arena without --fleet: drawn, and the page says a single run ignores it
    page.uncheck("#fleet")
    simulate(page, "scenarios/fleet-arena.toml", 1)
    assert canvas_state(page)["walls"] == 4
    notes = page.locator("#skipped li.warning").all_inner_texts()
    assert len(notes) == 1 and "simulated only with colc sim --fleet" in notes[0]


MIXED = """script Mixed targets (LegoMindstormsEV3, EV3_1), (ESP8266ShieldBot, ShieldBotWiFi1),
        (ArduinoShieldBot, ShieldBot1) {
    void loop() {
        ReadSensors();
        if (Touching()) {
            MoveBackward(500);
            TurnLeft(90);
        } else {
            MoveForward(100);
        }
    }
}

metamethodscollection {
    meta void ReadSensors();
    meta boolean Touching();
    meta void MoveForward(int time);
    meta void MoveBackward(int time);
    meta void TurnLeft(int degrees);
}
"""


def test_a_robot_that_cannot_be_simulated_is_listed_while_the_others_run(
        page, start_studio, studio_folder, artifacts):
    (studio_folder / "Mixed.commonlang").write_text(MIXED)
    studio = start_studio("Mixed.commonlang")
    open_studio(page, studio)
    simulate(page, "scenarios/whisker.toml", 2)
    skipped = page.locator("#skipped li")
    assert skipped.count() == 1
    assert skipped.get_attribute("data-config") == "ShieldBotWiFi1"
    assert "esp8266" in skipped.inner_text() and "is not simulated" in skipped.inner_text()
    assert [b["name"] for b in canvas_state(page)["bodies"]] == ["EV3_1", "ShieldBot1"]
    state, text = status_of(page)
    assert state == "succeeded" and "not simulated: ShieldBotWiFi1" in text
    page.screenshot(path=str(artifacts / "simulator-esp8266-listed.png"))


def test_the_classroom_layout_at_1366x768(page, start_studio, artifacts):
    studio = start_studio()
    open_studio(page, studio)
    assert page.viewport_size == {"width": 1366, "height": 768}
    # the first visit shows the first steps
    assert page.locator("#guide").is_visible()
    assert "First steps" in page.locator("#guide").inner_text()
    page.screenshot(path=str(artifacts / "layout-first-steps.png"))
    # nothing is off the screen: no page scroll, every pane inside the window
    assert page.evaluate("document.documentElement.scrollWidth <= innerWidth && "
                         "document.documentElement.scrollHeight <= innerHeight")
    for pane in ("#blocks", "#text", "#stage", "#status", "#simulate", "#flash"):
        box = page.locator(pane).bounding_box()
        assert box["x"] >= 0 and box["x"] + box["width"] <= 1366.5, pane
        assert box["y"] >= 0 and box["y"] + box["height"] <= 768.5, pane
    # one code tab per robot
    tabs = page.locator("#code-tabs button").all_inner_texts()
    assert tabs == ["EV3_1 code", "ShieldBot1 code"]
    page.click("#code-tabs button >> text=ShieldBot1 code")
    assert page.locator("#generated .program[data-config=ShieldBot1]").is_visible()
    assert not page.locator("#generated .program[data-config=EV3_1]").is_visible()
    # the palette's groups, in order
    groups = page.locator(".blocklyToolboxCategory, .blocklyTreeRow").all_inner_texts()
    assert [g.strip() for g in groups] == ["Program", "Move", "Sense", "Messages", "Do",
                                           "Goals", "Logic", "Values", "My methods"]
    # the search finds blocks in every group
    page.fill("#search", "turn")
    page.wait_for_function("""(() => { const f = studio.workspace.getFlyout();
        return f && f.isVisible() && f.getWorkspace().getTopBlocks(false).length > 0; })()""")
    found = page.evaluate("""studio.workspace.getFlyout().getWorkspace().getTopBlocks(false)
        .map((b) => b.state_ ? b.state_.name : b.type)""")
    assert set(found) == {"TurnLeft", "TurnRight"}, found
    page.screenshot(path=str(artifacts / "layout-search.png"))
    page.fill("#search", "if")
    page.wait_for_function("""studio.workspace.getFlyout().getWorkspace().getTopBlocks(false)
        .every((b) => b.type === 'cl_if')""")
    page.fill("#search", "")
    # the text wraps: a long line makes no horizontal scrolling
    type_after(page, EDIT_LINE, "// " + "a long comment for the class " * 12)
    assert page.evaluate("(() => { const s = document.querySelector('#text .cm-scroller'); "
                         "return s.scrollWidth <= s.clientWidth; })()")
    # large text, for a projector, kept across a reload
    size = page.evaluate("getComputedStyle(document.querySelector('#text .cm-content')).fontSize")
    page.click("#large")
    large = page.evaluate("getComputedStyle(document.querySelector('#text .cm-content')).fontSize")
    assert float(large.rstrip("px")) >= float(size.rstrip("px")) + 3
    assert page.evaluate("studio.workspace.getScale()") > 1
    page.click("#tabs [data-tab=sim]")
    page.screenshot(path=str(artifacts / "layout-large-text.png"))
    page.once("dialog", lambda d: d.accept())
    page.reload()
    page.wait_for_selector("body[data-ready=yes]", timeout=30000)
    assert page.evaluate("document.body.classList.contains('large')")
    assert not page.locator("#guide").is_visible()       # shown once, on the first visit
    page.click("#large")


def test_the_browser_needs_the_token_then_keeps_it_in_a_cookie(page, start_studio, artifacts):
    studio = start_studio()
    refused = page.goto(studio.base)
    assert refused.status == 403
    assert "needs its token" in page.inner_text("body")
    page.screenshot(path=str(artifacts / "token-refused.png"))
    open_studio(page, studio)                            # the printed address
    assert page.evaluate("document.cookie") == ""        # HttpOnly: no script reads it
    # the token leaves the address bar (a projector shows it) and the history
    assert page.url == studio.base
    assert page.evaluate("history.length") >= 1 and "token" not in page.evaluate("location.href")
    # the cookie now lets the page in without the token in the address
    again = page.goto(studio.base)
    assert again.status == 200
    page.wait_for_selector("body[data-ready=yes]", timeout=30000)
    assert page.evaluate("studio.view.generated.length") == 2     # the websocket works too
