"""Goals and tasks (commonlang/planning): planning with pyperplan at compile time,
validating every plan, the PDDL `colc plan` prints, what `achieve` and `observe`
become in the program, and the checks of robot files' actions."""

from __future__ import annotations

import re
import shutil

import pytest
from colc_testing import ROOT, SHIPPED_ROBOTS, run_colc

from commonlang.diagnostics import CompileError, Reporter
from commonlang.driver import CompileOptions, compile_file
from commonlang.frontend.parser import parse
from commonlang.frontend.source import SourceFile, read_source
from commonlang.planning import expand, goal_tables
from commonlang.planning.engines import FastDownward, Pyperplan
from commonlang.planning.expand import planned
from commonlang.planning.solve import Plan, Unreachable, solve, validate
from commonlang.robots.files import RobotFileError, read_kind, search_path

DELIVERY = ROOT / "examples" / "Delivery.commonlang"
GOALS = ROOT / "tests" / "fixtures" / "goals"
LIBRARY = SHIPPED_ROBOTS
# both engines colc names, each really run (Fast Downward from the test extra's wheel)
ENGINES = [FastDownward.find(), Pyperplan()]


def grid_script(side, items, name="Big") -> str:
    """A script over a side x side grid of rooms, ways both ways between neighbours,
    and `items` items in the first rooms, the first brought to the far corner."""
    rooms = [f"r{r}_{c}" for r in range(side) for c in range(side)]
    things = [f"i{k}" for k in range(items)]
    lines = [f"script {name} targets (ArduinoShieldBot, ShieldBot1) {{", "    world {",
             f"        room {', '.join(rooms)};", f"        item {', '.join(things)};"]
    for r in range(side):
        for c in range(side):
            for dr, dc in ((0, 1), (1, 0)):
                if r + dr < side and c + dc < side:
                    a, b = f"r{r}_{c}", f"r{r + dr}_{c + dc}"
                    lines += [f"        path({a}, {b});", f"        path({b}, {a});"]
    lines += ["        at(r0_0);", "        free();"]
    lines += [f"        placed({it}, {rooms[k % len(rooms)]});" for k, it in enumerate(things)]
    lines += ["    }", "    void loop() {",
              f"        achieve placed(i0, r{side - 1}_{side - 1});", "        Idle(100);",
              "    }", "}", "metamethodscollection {",
              "    meta boolean GoTo(int origin, int destination);",
              "    meta void PickUp(int item, int room);",
              "    meta void PutDown(int item, int room);", "    meta void Idle(int time);",
              "    meta void Log(string text);", "}"]
    return "\n".join(lines) + "\n"


def plans_of(path, config_paths=()):
    source = read_source(str(path), "CommonLang file")
    reporter = Reporter()
    _, plans = planned(parse(source), search_path(source.path, config_paths), reporter)
    assert not reporter.errors, reporter.errors
    return plans


def test_the_delivery_goals_are_planned_in_order_and_every_plan_validates():
    delivery = plans_of(DELIVERY)["Delivery"]
    first, second = delivery.goals
    assert [s.text for s in first.plan.steps] == [
        "GoTo(hall, kitchen)", "PickUp(cup, kitchen)", "GoTo(kitchen, office)",
        "PutDown(cup, office)"]
    # the second goal starts where the first left the robot: in the office
    assert ("at", ("office",)) in second.plan.start
    assert len(second.plan.steps) == 6
    for goal in (first, second):
        assert validate(goal.plan, goal.written) is None
        assert goal.written <= goal.plan.end
    assert first.plan.cost == 2 + 1 + 2 + 1            # GoTo costs 2


def test_validation_catches_a_plan_whose_steps_cannot_run():
    """The validator is colc's own reading of the robot files, not the planner's."""
    goal = plans_of(DELIVERY)["Delivery"].goals[0]
    steps = goal.plan.steps
    swapped = Plan([steps[1], steps[0], *steps[2:]], goal.plan.start, goal.plan.end)
    assert validate(swapped, goal.written) == \
        "step 1, PickUp(cup, kitchen), needs at(kitchen)"
    short = Plan(steps[:3], goal.plan.start, goal.plan.end)
    assert validate(short, goal.written) == "the goal's placed(cup, office) do not hold"


def test_a_goal_out_of_reach_is_proven_so_before_any_search():
    delivery = plans_of(DELIVERY)["Delivery"]
    no_way = delivery.world.initial - {("path", ("hall", "kitchen")),
                                       ("path", ("hall", "lab"))}
    goal = frozenset({("placed", ("cup", "office"))})
    with pytest.raises(Unreachable, match=r"^no action can make placed\(cup, office\) true$"):
        solve(delivery.domain, delivery.world, delivery.grounded, no_way, goal)


@pytest.mark.parametrize("engine", ENGINES, ids=lambda e: e.name)
def test_each_engine_proves_no_plan_where_the_relaxation_cannot(engine):
    """One way into the kitchen and none back: relaxed (nothing made false) the robot
    stays in the hall too, so only a search sees that the cup cannot be brought out."""
    delivery = plans_of(DELIVERY)["Delivery"]
    one_way = delivery.world.initial - {("path", ("kitchen", "hall")),
                                        ("path", ("kitchen", "office"))}
    goal = frozenset({("placed", ("cup", "hall"))})
    assert solve(delivery.domain, delivery.world, delivery.grounded, one_way, goal,
                 use=engine) is None


def test_colc_plan_prints_the_pddl_and_the_validated_plans(tmp_path):
    result = run_colc("plan", DELIVERY, "-o", tmp_path)
    assert result.returncode == 0, result.stderr
    out = result.stdout
    assert "(define (domain delivery)" in out
    assert "(:requirements :strips :typing :action-costs)" in out
    assert "(:action goto\n    :parameters (?origin - room ?destination - room)" in out
    assert ";; goal 1 (line 30): achieve placed(cup, office)" in out
    assert ";; plan (validated: 4 step(s), cost 6; search: Fast Downward lama-first, proven " \
           "optimal by A* with LM-cut)\n" \
           "(goto hall kitchen)\n(pickup cup kitchen)\n(goto kitchen office)\n" \
           "(putdown cup office)\n" in out
    assert re.search(r";; RAM it needs on an 8-bit board: about \d+ bytes", out)
    written = sorted(p.name for p in tmp_path.iterdir())
    assert written == ["Delivery-domain.pddl", "Delivery-goal1.pddl", "Delivery-goal2.pddl",
                       "Delivery-unitcost-domain.pddl", "Delivery-unitcost-goal1.pddl",
                       "Delivery-unitcost-goal2.pddl"]
    assert (tmp_path / "Delivery-domain.pddl").read_text() in out


def test_the_printed_pddl_without_costs_is_what_pyperplan_solves(tmp_path):
    """pyperplan's own command line, on the files: the same plan as colc's."""
    import subprocess
    import sys

    from commonlang.planning.pddl import domain_text, problem_text

    delivery = plans_of(DELIVERY)["Delivery"]
    goal = delivery.goals[0]
    (tmp_path / "d.pddl").write_text(domain_text(delivery.domain, costs=False))
    (tmp_path / "p.pddl").write_text(problem_text(delivery.domain, delivery.world,
                                                  goal.plan.start, goal.written,
                                                  costs=False))
    done = subprocess.run([sys.executable, "-m", "pyperplan", "-s", "astar", "-H", "lmcut",
                           str(tmp_path / "d.pddl"), str(tmp_path / "p.pddl")],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    soln = (tmp_path / "p.pddl.soln").read_text().split("\n")
    assert [line for line in soln if line] == [
        "(goto hall kitchen)", "(pickup cup kitchen)", "(goto kitchen office)",
        "(putdown cup office)"]


def test_an_unreachable_goal_is_a_located_error_through_the_cli():
    result = run_colc("build", ROOT / "tests" / "errors" / "goals.commonlang", "-o",
                      "/nonexistent/never-written")
    assert result.returncode == 1
    assert "goals.commonlang:18:9: error[E0602]: this goal cannot be reached: no action can make " \
           "placed(cup, attic) true\n   18 |         achieve placed(cup, attic);\n" \
           "      |         ^~~~~~~" in result.stderr


def test_goal_words_stay_names_in_scripts_that_use_them():
    outputs = compile_file(GOALS / "GoalWords.commonlang").outputs
    python = next(o.text for o in outputs if o.target.name == "python_ev3")
    assert "achieve = _wrap(achieve + n)" in python and "observe(world)" in python
    assert "colc_" not in python


def test_achieve_and_observe_become_calls_of_the_back_ends_goal_runtime():
    outputs = compile_file(GOALS / "Sensed.commonlang").outputs
    python = next(o.text for o in outputs if o.target.name == "python_ev3")
    sketch = next(o.text for o in outputs if o.target.name == "arduino")
    plans = plans_of(GOALS / "Sensed.commonlang")["Sensed"]
    fact = plans.tables.facts.index("path(dock, bench)")
    assert f"colc_observe({fact}, False)\n    else:\n        colc_observe({fact}, True)\n" \
           "    colc_achieve(1)" in python
    assert f"colc_observe({fact}, false);" in sketch and "colc_achieve(1);" in sketch
    # the replanning is each language's own: int bit sets in Python, tables in flash
    # and a search without recursion in C++ (no CommonLang search is generated)
    assert "def _colc_search(goal, start, deepest, budget):" in python
    assert "const uint16_t colcPlanSteps[" in sketch and "PROGMEM" in sketch
    header = "static uint8_t colcSearch(uint8_t goal, uint8_t deepest, uint32_t budget) {"
    body = sketch[sketch.index(header) + len(header):].split("\n}\n")[0]
    assert "colcSearch(" not in body        # no recursion: its stack is colcLevels
    # the compile-time plan is in the tables, in the order the planner gave
    first = plans.tables.goals[0].plan
    assert [plans.tables.actions[a].text for a in first][:2] == ["GoTo(dock, bench)",
                                                                  "PickUp(box, bench)"]


def test_too_big_for_the_board_is_a_located_error_that_says_what_to_change(monkeypatch):
    monkeypatch.setattr(expand, "ram_needed", lambda tables: (1500, "how it adds up"))
    with pytest.raises(CompileError) as raised:
        compile_file(DELIVERY)
    (error,) = raised.value.diagnostics
    assert (error.line, error.col, error.code) == (8, 5, "E0603")   # the world block
    assert error.message == ("the goals' tables and replanning on the robot need about "
                             "1500 bytes of RAM, more than half of the 2048 bytes of board "
                             "'uno' (ArduinoShieldBot)")
    assert error.notes[0] == "how it adds up"
    assert "fewer objects or fewer goals, or target a robot kind on a bigger board" \
        in error.notes[1]


def test_a_program_over_the_unos_flash_is_refused_before_anything_is_written(tmp_path):
    """A grid of 7 x 7 rooms and 12 items: its tables alone would take most of an
    Uno's flash, and the build says so at the world block, writing nothing."""
    script = tmp_path / "Big.commonlang"
    script.write_text(grid_script(7, 12))
    result = run_colc("build", script, "-o", tmp_path / "out")
    assert result.returncode == 1, result.stdout
    assert re.search(r"Big\.commonlang:2:5: error\[E0603\]: the goals' tables and "
                     r"replanning on the robot need about \d+ bytes of flash, more than half "
                     r"of the 32256 bytes of board 'uno' \(ArduinoShieldBot\)",
                     result.stderr), result.stderr
    assert "    2 |     world {\n      |     ^~~~~" in result.stderr
    assert not (tmp_path / "out").exists()


def test_the_estimate_counts_tables_levels_and_learnt_facts():
    delivery = plans_of(DELIVERY)["Delivery"]
    tables = delivery.tables
    needed, how = goal_tables.ram_needed(tables)
    assert needed == (2 * tables.fact_bytes + (tables.depth + 1) * tables.fact_bytes +
                      4 * tables.depth + 2 * tables.plan_max +
                      goal_tables.LEARNT_SLOTS * 8 + 160)
    assert how.startswith(f"{len(tables.facts)} facts in {tables.fact_bytes} B")
    flash, _ = goal_tables.flash_needed(tables)
    assert flash > goal_tables._CODE_FLASH


def test_search_limits_come_from_the_domain():
    delivery = plans_of(DELIVERY)["Delivery"]
    tables = delivery.tables
    longest = max(len(g.plan) for g in tables.goals)
    assert tables.depth == max(4, longest)
    assert tables.nodes == max(1000, 8 * len(tables.actions) * tables.depth)
    assert tables.plan_max == longest + tables.depth


def test_the_regression_of_a_plan_is_what_its_rest_needs():
    delivery = plans_of(DELIVERY)["Delivery"]
    tables = delivery.tables
    goal = tables.goals[0]
    names = tables.facts
    assert [names[f] for f in goal.need[-1]] == ["placed(cup, office)"]
    # before the first step: at the hall, a way to the kitchen, the cup there, free
    assert {names[f] for f in goal.need[0]} >= {"at(hall)", "path(hall, kitchen)",
                                                  "placed(cup, kitchen)", "free()"}


# ----- robot files ------------------------------------------------------------------

def _kind_copy(tmp_path, name, edit):
    text = (LIBRARY / "ArduinoShieldBot.xml").read_text()
    new = edit(text).replace('name="ArduinoShieldBot"', f'name="{name}"')
    path = tmp_path / f"{name}.xml"
    path.write_text(new)
    return path


def test_an_action_over_an_undeclared_fact_is_an_error_at_its_line(tmp_path):
    path = _kind_copy(tmp_path, "BadBot",
                      lambda t: t.replace("<pre>at(origin)</pre>", "<pre>att(origin)</pre>"))
    with pytest.raises(RobotFileError) as raised:
        read_kind(path, "BadBot")
    (error,) = raised.value.diagnostics
    line = path.read_text().split("\n").index("      <pre>att(origin)</pre>") + 1
    assert (error.file, error.line) == (str(path), line)
    assert error.message.startswith("action 'GoTo' uses fact 'att', which the kind's <world> "
                                    "does not declare")


def test_only_a_boolean_metamethod_can_fail(tmp_path):
    path = _kind_copy(tmp_path, "BadBot", lambda t: t.replace(
        '<metamethod name="GoTo" returns="boolean">', '<metamethod name="GoTo" returns="int">'))
    with pytest.raises(RobotFileError) as raised:
        read_kind(path, "BadBot")
    assert any("only a boolean metamethod can fail" in d.message
               for d in raised.value.diagnostics)


def test_kinds_of_one_script_must_declare_the_same_actions(tmp_path):
    _kind_copy(tmp_path, "DearBot", lambda t: t.replace('<action cost="2" can-fail="true">',
                                                        '<action cost="5" can-fail="true">'))
    shutil.copy(LIBRARY / "ShieldBot1.xml", tmp_path / "DearBot1.xml")
    config = (tmp_path / "DearBot1.xml").read_text()
    (tmp_path / "DearBot1.xml").write_text(
        config.replace('name="ShieldBot1" kind="ArduinoShieldBot"',
                       'name="DearBot1" kind="DearBot"'))
    script = DELIVERY.read_text().replace(
        "(LegoMindstormsEV3, EV3_1)", "(DearBot, DearBot1)")
    (tmp_path / "Two.commonlang").write_text(script)
    with pytest.raises(CompileError) as raised:
        compile_file(tmp_path / "Two.commonlang", CompileOptions(config_paths=[tmp_path]))
    messages = [(d.line, d.col, d.message) for d in raised.value.diagnostics]
    assert (7, 58, "robot kinds ArduinoShieldBot and DearBot of script 'Delivery' declare "
            "action 'GoTo' differently") in messages


def test_colc_plan_on_a_script_without_goals():
    result = run_colc("plan", ROOT / "examples" / "MyScript.commonlang")
    assert result.returncode == 0
    assert "has no world block and no goals to plan" in result.stdout


def test_a_generated_member_is_placed_at_the_world_block():
    source = read_source(str(DELIVERY), "CommonLang file")
    program, _ = planned(parse(source), search_path(source.path), Reporter())
    script = program.scripts[0]
    generated = [m for m in script.methods if getattr(m, "generated", False)]
    assert {m.name for m in generated} == {"colc_achieve", "colc_observe", "colc_act",
                                            "colc_say"}
    assert {(m.line, m.col) for m in generated} == {(8, 5)}
    # the parsed tree itself is left as it was (the language server reuses it)
    original = parse(SourceFile(str(DELIVERY), DELIVERY.read_text()))
    assert not any(getattr(m, "generated", False) for m in original.scripts[0].methods)


def test_colc_doc_documents_facts_and_actions(tmp_path):
    result = run_colc("doc", "-o", tmp_path / "site")
    assert result.returncode == 0, result.stderr
    page = (tmp_path / "site" / "kind-LegoMindstormsEV3.html").read_text()
    assert '<tr id="fact-placed"><td><code>placed(item, room)</code></td>' \
           "<td>the item lies in the room</td></tr>" in page
    goto = page[page.index('id="meta-GoTo"'):]
    goto = goto[:goto.index("</section>")]
    assert "cost 2; can fail (returns false)" in goto
    assert "<th>needs</th><td><code>at(origin)</code>, <code>path(origin, destination)</code>" \
           in goto
    assert "<code>path(origin, destination)</code> no longer holds" in goto


def test_colc_robots_reads_a_script_with_goals():
    result = run_colc("robots", "--script", DELIVERY)
    assert result.returncode == 0, result.stderr
    assert "GoTo" in result.stdout and "Traceback" not in result.stderr
