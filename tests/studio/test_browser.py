"""CommonLang Studio in a real browser: `colc studio` serving Debian's headless
Chromium, driven by Playwright as a user would (drag and drop, typing, buttons).
Screenshots are kept (conftest.py says where)."""

from __future__ import annotations

import json

import pytest

from colc_testing import ROOT
from studio_testing import free_port
from commonlang.driver import compile_file
from commonlang.frontend.formatter import format_text

# Helpers the tests call in the page; they only read where things are on the
# screen: every change is made with the mouse and the keyboard.
HELPERS = """
window.t = {
  Blockly: studio.Blockly,
  flyout(pred) {
    const fw = studio.workspace.getFlyout().getWorkspace();
    return fw.getTopBlocks(false).find((b) => pred(b));
  },
  screen(ws, x, y) {
    const c = this.Blockly.utils.svgMath.wsToScreenCoordinates(ws, new this.Blockly.utils.Coordinate(x, y));
    return [c.x, c.y];
  },
  grab(block) {
    const r = block.pathObject.svgPath.getBoundingClientRect();
    return [r.left + 12, r.top + 10];
  },
  connection(block, which) {
    const c = which === 'out' ? block.outputConnection : which === 'prev' ? block.previousConnection
      : which === 'next' ? block.nextConnection : block.getInput(which).connection;
    return this.screen(block.workspace, c.x, c.y);
  },
  byLabel(type, label) {
    return studio.workspace.getAllBlocks(false).find((b) => b.type === type &&
      (label === null || (b.state_ ? b.state_.name : b.getFieldValue('CONFIG') || b.getFieldValue('NAME')) === label));
  },
};
"""


def generated_text(page, language):
    """The generated program of that language the page shows (read from its editor:
    the screen holds only the lines in view)."""
    path = page.locator(f"#generated .program[data-language={language}]").get_attribute(
        "data-path")
    return page.evaluate(f"studio.generated.get({json.dumps(path)}).view.state.doc.toString()")


def open_studio(page, studio):
    page.goto(studio.url)
    page.wait_for_selector("body[data-ready=yes]", timeout=30000)
    page.evaluate(HELPERS)


def views(page):
    return int(page.evaluate("document.body.dataset.views || '0'"))


def wait_for_view(page, before, timeout=20000):
    page.wait_for_function(f"Number(document.body.dataset.views || 0) > {before}",
                           timeout=timeout)
    page.wait_for_timeout(400)      # the page may ask once more (declarations it added)
    settled(page)


def workspace_calls(page):
    return page.evaluate("""studio.workspace.getAllBlocks(true)
        .filter((b) => b.type === 'cl_call_stmt' || b.type === 'cl_call')
        .map((b) => [b.state_.name, b.inputList.filter((i) => i.name.startsWith('ARG'))
            .map((i) => i.connection.targetBlock() && i.connection.targetBlock().getFieldValue('NUM'))])""")


def settled(page):
    """Wait until the page has no edit waiting for the server's answer."""
    page.wait_for_function("(document.body.dataset.pending || '0') === '0'", timeout=20000)


def open_category(page, name):
    settled(page)
    page.locator(".blocklyToolboxCategory, .blocklyTreeRow").filter(has_text=name).first.click()
    page.wait_for_timeout(250)


def drag_in(page, category, flyout_pred, which, target_js, target_which):
    """Drag a block of the palette so that its connection `which` meets the connection
    `target_which` of the block `target_js` finds (None: drop it on empty workspace)."""
    open_category(page, category)
    for _ in range(30):                 # scroll the palette until the block is in view
        below, x, y = page.evaluate(f"""() => {{
            const r = t.flyout({flyout_pred}).pathObject.svgPath.getBoundingClientRect();
            const f = document.getElementById('blocks').getBoundingClientRect();
            return [r.bottom + 10 - f.bottom, r.left + 10, (f.top + f.bottom) / 2]; }}""")
        if below <= 0:
            break
        page.mouse.move(x, y)
        page.mouse.wheel(0, min(below + 40, 300))
        page.wait_for_timeout(100)
    grab, own = page.evaluate(f"""() => {{
        const b = t.flyout({flyout_pred});
        if (!b) throw new Error('no such block in the palette: ' + {json.dumps(flyout_pred)});
        return [t.grab(b), {'null' if which is None else f't.connection(b, {json.dumps(which)})'}];
    }}""")
    if target_js is None:
        box = page.locator("#blocks").bounding_box()
        drop = [box["x"] + box["width"] * 0.45, box["y"] + 60]
    else:
        target = page.evaluate(f"() => t.connection({target_js}, {json.dumps(target_which)})")
        drop = [grab[0] + target[0] - own[0], grab[1] + target[1] - own[1]]
    page.mouse.move(*grab)
    page.mouse.down()
    page.mouse.move(grab[0] + 30, grab[1] + 10, steps=4)
    page.mouse.move(*drop, steps=12)
    page.mouse.up()
    page.wait_for_timeout(150)



def type_in_field(page, block_js, field, text):
    # in view first, as a user scrolls the workspace to reach a block at its edge
    page.evaluate(f"""() => {{ const b = ({block_js});
        b.workspace.scrollBoundsIntoView(b.getBoundingRectangleWithoutChildren()); }}""")
    page.wait_for_timeout(100)
    box = page.evaluate(f"""() => {{
        const r = ({block_js}).getField({json.dumps(field)}).getSvgRoot().getBoundingClientRect();
        return [r.left + r.width / 2, r.top + r.height / 2];
    }}""")
    page.mouse.click(*box)
    page.wait_for_selector(".blocklyHtmlInput", timeout=5000)  # the field's editor
    page.keyboard.press("Control+A")
    page.keyboard.type(text)
    page.keyboard.press("Enter")
    page.wait_for_timeout(100)


def test_the_script_shows_as_blocks_with_the_robot_palette_and_the_generated_code(
        page, start_studio, artifacts):
    """The issue's 'done when': colc studio examples/MyScript.commonlang --no-browser
    --port N shows the script as blocks, the robots' metamethods in the palette and
    the generated C++ and Python."""
    port = free_port()
    studio = start_studio("MyScript.commonlang", port)
    assert studio.base == f"http://127.0.0.1:{port}/" and len(studio.token) >= 32
    open_studio(page, studio)
    assert [name for name, _ in workspace_calls(page)] == [
        "ReadSensors", "Touching", "MoveBackward", "TurnLeft", "MoveForward"]
    assert page.evaluate("t.byLabel('cl_script', null).getFieldValue('NAME')") == "MyScript"
    sketch, program = (generated_text(page, language) for language in ("cpp", "python"))
    expected = {o.target.backend: o.text for o in
                compile_file(studio.folder / "MyScript.commonlang").outputs}
    assert sketch.strip() == expected["cpp"].strip()
    assert program.strip() == expected["python"].strip()
    # the robot blocks, grouped by what they do: each metamethod in one group
    palette, group_of = [], {}
    for group in ("Move", "Sense", "Messages", "Do"):
        open_category(page, group)
        shown = page.evaluate("""studio.workspace.getFlyout().getWorkspace().getTopBlocks(false)
            .map((b) => [b.state_.name, b.getFieldValue('LACKING') || '', b.tooltip])""")
        palette += shown
        group_of.update((name, group) for name, _, _ in shown)
    names = [name for name, _, _ in palette]
    assert len(names) == len(set(names)), names
    assert {"MoveForward", "TurnLeft", "Touching", "LightOn", "Brightness"} <= set(names)
    assert [group_of[n] for n in ("MoveForward", "TurnLeft", "Touching", "Brightness",
                                  "ReceivedMessage", "Publish", "LightOn")] == \
        ["Move", "Move", "Sense", "Sense", "Messages", "Messages", "Do"]
    # the EV3 has no LightOn: its block says so; every block has its robot docs
    assert dict((n, lack) for n, lack, _ in palette)["LightOn"] == "(not on EV3_1)"
    assert all(tip.startswith(("void ", "int ", "boolean ", "string ")) for _, _, tip in palette)
    page.screenshot(path=str(artifacts / "myscript.png"))


def test_myscript_built_by_drag_and_drop(page, start_studio, studio_folder, artifacts):
    (studio_folder / "Blank.commonlang").write_text("")
    studio = start_studio("Blank.commonlang")
    open_studio(page, studio)
    script = "t.byLabel('cl_script', null)"
    drag_in(page, "Program", "(b) => b.type === 'cl_script'", None, None, None)
    drag_in(page, "Program", "(b) => b.getFieldValue('CONFIG') === 'EV3_1'", "prev", script,
            "TARGETS")
    drag_in(page, "Program", "(b) => b.getFieldValue('CONFIG') === 'ShieldBot1'", "prev",
            "t.byLabel('cl_target', 'EV3_1')", "next")
    drag_in(page, "Program", "(b) => b.type === 'cl_method' && b.getFieldValue('NAME') === 'loop'",
            "prev", script, "MEMBERS")
    loop = "t.byLabel('cl_method', 'loop')"
    robot = "(b) => b.state_ && b.state_.name === '{}'"
    drag_in(page, "Sense", robot.format("ReadSensors"), "prev", loop, "BODY")
    drag_in(page, "Logic", "(b) => b.type === 'cl_if' && b.state_.else && !b.state_.elseif",
            "prev", "t.byLabel('cl_call_stmt', 'ReadSensors')", "next")
    the_if = "t.byLabel('cl_if', null)"
    drag_in(page, "Sense", robot.format("Touching"), "out", the_if, "IF0")
    drag_in(page, "Move", robot.format("MoveForward"), "prev", the_if, "ELSE")
    drag_in(page, "Move", robot.format("MoveBackward"), "prev", the_if, "DO0")
    drag_in(page, "Move", robot.format("TurnLeft"), "prev",
            "t.byLabel('cl_call_stmt', 'MoveBackward')", "next")
    type_in_field(page, "t.byLabel('cl_call_stmt', 'MoveBackward').getInputTargetBlock('ARG0')",
                  "NUM", "500")
    before = views(page)
    type_in_field(page, "t.byLabel('cl_call_stmt', 'TurnLeft').getInputTargetBlock('ARG0')",
                  "NUM", "90")
    wait_for_view(page, before)
    page.screenshot(path=str(artifacts / "drag-and-drop.png"))
    example = (ROOT / "examples" / "MyScript.commonlang").read_text(encoding="utf-8")
    # the example less its opening comment: the blocks have none
    expected = format_text(example[example.index("script "):])
    text = page.evaluate("studio.editor.state.doc.toString()")
    assert text == expected
    (studio_folder / "Expected.commonlang").write_text(expected)
    generated = {o.target.backend: o.text.replace("Expected.commonlang", "Blank.commonlang")
                 for o in compile_file(studio_folder / "Expected.commonlang").outputs}
    shown = {language: generated_text(page, language) for language in ("cpp", "python")}
    assert {k: v.strip() for k, v in shown.items()} == \
        {k: v.strip() for k, v in generated.items()}
    assert page.locator("#problems li.error").count() == 0


def test_editing_the_text_updates_the_blocks(page, start_studio, artifacts):
    studio = start_studio("MyScript.commonlang")
    open_studio(page, studio)
    before = views(page)
    page.locator(".cm-line", has_text="MoveForward(100);").click()
    page.keyboard.press("End")
    page.keyboard.press("Enter")
    page.keyboard.type("TurnLeft(45);")
    wait_for_view(page, before)
    assert workspace_calls(page)[-2:] == [["MoveForward", [100]], ["TurnLeft", [45]]]
    in_else = page.evaluate("""t.byLabel('cl_if', null).getInputTargetBlock('ELSE')
        .getNextBlock().state_.name""")
    assert in_else == "TurnLeft"
    page.screenshot(path=str(artifacts / "text-to-blocks.png"))


def test_an_error_shows_on_its_block_and_in_the_text(page, start_studio, artifacts):
    studio = start_studio("MyScript.commonlang")
    open_studio(page, studio)
    before = views(page)
    page.locator(".cm-line", has_text="TurnLeft(90);").locator("text=90").dblclick()
    page.keyboard.type("true")
    wait_for_view(page, before)
    warned = page.evaluate("""studio.workspace.getAllBlocks(false)
        .filter((b) => b.getIcon(t.Blockly.icons.IconType.WARNING))
        .map((b) => [b.type, b.getFieldValue('VALUE'),
                     b.getIcon(t.Blockly.icons.IconType.WARNING).getText()])""")
    assert len(warned) == 1, warned
    block_type, value, message = warned[0]
    assert (block_type, value) == ("cl_bool", "true")
    assert "error:" in message and "int" in message
    assert page.locator(".cm-lintRange-error").count() == 1
    assert "8:" in page.locator("#problems li.error").inner_text()
    # colc generates nothing for a program with errors: the panes keep the last
    # code that compiled, dimmed, under the error (issue 24)
    assert page.locator("#generated .program").count() == 2
    assert page.locator("#generated").get_attribute("data-stale") == "yes"
    banner = page.locator("#code-error").inner_text()
    assert ":8:" in banner and "last that compiled" in banner
    page.screenshot(path=str(artifacts / "error-on-block.png"))


GOALS = """studio.workspace.getAllBlocks(true).filter((b) => b.type === 'cl_achieve')
    .map((b) => b.inputList.map((i) => i.connection.targetBlock())
        .map((f) => f ? `${f.getFieldValue('NAME')}(${f.getFieldValue('ARGS')})` : null))"""


def test_delivery_shows_its_world_and_goals_and_a_fact_is_added_by_hand(
        page, start_studio, artifacts):
    studio = start_studio("Delivery.commonlang")
    open_studio(page, studio)
    assert page.evaluate(GOALS) == [["placed(cup, office)"],
                                    ["placed(book, kitchen)", "at(hall)"]]
    world = page.evaluate("""(() => { const out = [];
        for (let b = t.byLabel('cl_world', null).getInputTargetBlock('ENTRIES'); b;
             b = b.getNextBlock()) if (b.type !== 'cl_comment') out.push(b.type);
        return out; })()""")
    assert world == ["cl_objects"] * 2 + ["cl_world_fact"] * 12
    # a fact fits only a fact socket, and only a fact fits there
    checks = page.evaluate("""(() => { const a = t.byLabel('cl_achieve', null);
        return [a.getInput('FACT0').connection.getCheck(),
                a.getInputTargetBlock('FACT0').outputConnection.getCheck()]; })()""")
    assert checks == [["fact"], ["fact"]]
    page.screenshot(path=str(artifacts / "delivery.png"))
    # a second fact for the first goal: the context menu adds its socket, the
    # Goals palette gives the fact (its object named by its type, not yet an object)
    first = "t.byLabel('cl_achieve', null)"
    spot = page.evaluate(f"t.grab({first})")
    page.mouse.click(*spot, button="right")
    page.locator(".blocklyContextMenu .blocklyMenuItem", has_text="add a fact").click()
    page.wait_for_timeout(200)
    before = views(page)
    drag_in(page, "Goals", "(b) => b.type === 'cl_fact' && b.getFieldValue('NAME') === 'at'",
            "out", first, "FACT1")
    wait_for_view(page, before)
    text = page.evaluate("studio.editor.state.doc.toString()")
    assert "        achieve placed(cup, office) && at(room);\n" in text
    warned = page.evaluate("""studio.workspace.getAllBlocks(false)
        .filter((b) => b.getIcon(t.Blockly.icons.IconType.WARNING))
        .map((b) => [b.type, b.getIcon(t.Blockly.icons.IconType.WARNING).getText()])""")
    assert len(warned) == 1 and warned[0][0] == "cl_fact", warned
    assert "unknown world object 'room'" in warned[0][1]
    before = views(page)
    type_in_field(page, f"{first}.getInputTargetBlock('FACT1')", "ARGS", "hall")
    wait_for_view(page, before)
    text = page.evaluate("studio.editor.state.doc.toString()")
    assert "        achieve placed(cup, office) && at(hall);\n" in text
    assert page.locator("#problems li.error").count() == 0
    assert page.evaluate(GOALS)[0] == ["placed(cup, office)", "at(hall)"]
    page.screenshot(path=str(artifacts / "delivery-goal-edited.png"))


def test_the_simulation_animates_the_robots_and_their_trace(page, start_studio, artifacts):
    studio = start_studio("MyScript.commonlang")
    open_studio(page, studio)
    page.select_option("#scenario", "scenarios/whisker.toml")
    page.fill("#duration", "3")
    page.click("#simulate")
    page.wait_for_function("document.body.dataset.sim === 'done'", timeout=60000)
    frames = int(page.locator("#sim").get_attribute("data-frames"))
    assert frames > 10
    assert page.locator("#sim").get_attribute("data-t") == "3000"
    trace = page.locator("#trace li").all_inner_texts()
    assert any("EV3_1: meta MoveForward 100" in line for line in trace)
    assert any("ShieldBot1: meta MoveForward 100" in line for line in trace)
    assert any("input" in line for line in trace)        # the scenario's whisker
    # the canvas has been drawn on
    drawn = page.evaluate("""(() => { const c = document.getElementById('sim');
        const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
        let n = 0; for (let i = 3; i < d.length; i += 4) if (d[i]) n++; return n; })()""")
    assert drawn > 200
    page.screenshot(path=str(artifacts / "simulation.png"))


def test_build_and_flash_show_the_commands_progress_and_errors(page, start_studio, artifacts):
    studio = start_studio("MyScript.commonlang")
    open_studio(page, studio)
    page.click("#build")
    page.wait_for_function("document.body.dataset.job === 'done'", timeout=60000)
    log = page.locator("#log").inner_text()
    assert "colc: wrote " in log and "MyScriptShieldBot1.ino" in log
    assert (studio.folder / "build" / "LegoMindstormsEV3" / "MyScriptEV3_1.py").is_file()
    # flashing needs a robot: without --target the command says so, in the page
    page.click("#flash")
    page.wait_for_function("document.body.dataset.job === 'failed'", timeout=60000)
    log = page.locator("#log").inner_text()
    assert "say which robot to flash with --target" in log
    assert "failed (exit status 2)" in log
    page.screenshot(path=str(artifacts / "build-and-flash.png"))


@pytest.mark.parametrize("where", ["../outside", "/"])
def test_colc_studio_refuses_a_file_outside_its_folder(studio_folder, where):
    from colc_testing import run_colc

    result = run_colc("studio", f"{where}/x.commonlang", "--no-browser", cwd=studio_folder)
    assert result.returncode == 2
    assert "inside the folder it is started in" in result.stderr
