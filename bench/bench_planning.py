"""Goals and tasks: planning time and the cost of replanning on the robot, each
figure beside a reference from the same run (compare within a run only).

    python bench/bench_planning.py [--repeat N] [--no-firmware]

- planning time (every goal of the script through colc's engine, Fast Downward
  or pyperplan, commonlang/planning/engines.py, and the on-board code it becomes)
  of errands over 5, 20, 50 and 100 world objects, with the plans' cost, beside the
  time colc takes to compile a script of the same shape without goals (parse,
  check, lower, generate: the rest of `colc build`), medians of N runs; the
  engines' share of it;
- for each errand: the grounded domain's size, the on-board search's RAM estimate,
  and whether it fits an Uno;
- the engines' own command lines (Fast Downward lama-first and A* LM-cut,
  pyperplan greedy hFF and A* LM-cut) on the same PDDL, time and plan cost beside
  colc's, for the errands and a building where costs matter (a lift at cost 10,
  stairs at 2 a floor);
- an unreachable goal among 20 items: colc's located error beside pyperplan's
  search on the same PDDL;
- the Delivery example's firmware (avr-gcc, `colc build --compile`): flash and RAM
  with goals and on-board replanning, beside the same errand written as its plain
  metamethod calls (what the plans are, without replanning);
- how long the Uno takes to replan after the injected failure of the Delivery
  scenario (simavr), beside the failed GoTo's own duration;
- on-board replanning for 5 and 20 world objects (a 3-room errand and the 4 x 4
  grid of tests/fixtures/goals/Grid.commonlang), on the Uno (avr-size's flash and
  RAM, the replan after a bump in simavr, cycle-counted) and the EV3 (program
  size; the search's time in CPython on this machine, for the same tables), beside
  the same scripts built by a reference checkout (default: `main`, checked out in a
  temporary git worktree), whose replanning was generated CommonLang.

    python bench/bench_planning.py --onboard-only [--reference REF]
"""

from __future__ import annotations

import argparse
import itertools
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from commonlang import targets  # noqa: E402
from commonlang.diagnostics import Reporter  # noqa: E402
from commonlang.driver import compile_file  # noqa: E402
from commonlang.frontend.parser import parse  # noqa: E402
from commonlang.frontend.source import SourceFile  # noqa: E402
from commonlang.planning import engines  # noqa: E402
from commonlang.planning.expand import planned  # noqa: E402
from commonlang.planning.solve import solve  # noqa: E402
from commonlang.robots.files import search_path  # noqa: E402

SIZES = (5, 20, 50, 100)
METAS = """metamethodscollection {
    meta boolean GoTo(int origin, int destination);
    meta void PickUp(int item, int room);
    meta void PutDown(int item, int room);
    meta void Idle(int time);
    meta void Log(string text);
}
"""


def errand(objects: int, goals=True, targets="(LegoMindstormsEV3, EV3_1)") -> str:
    """A script over `objects` world objects: rooms on a ring (three in five of the
    objects) and items, each item to be brought half way round the ring. Without
    goals: the same script with Idle() where the goals stand (the reference). For
    the EV3 by default: an Uno's RAM check would refuse the largest errand."""
    rooms = max(2, objects * 3 // 5)
    items = objects - rooms
    room = [f"r{i}" for i in range(rooms)]
    item = [f"i{i}" for i in range(items)]
    lines = [f"script Errand{objects} targets {targets} {{"]
    if goals:
        lines += ["    world {", f"        room {', '.join(room)};"]
        if item:
            lines.append(f"        item {', '.join(item)};")
        for i in range(rooms):
            a, b = room[i], room[(i + 1) % rooms]
            lines += [f"        path({a}, {b});", f"        path({b}, {a});"]
        lines += [f"        at({room[0]});", "        free();"]
        lines += [f"        placed({it}, {room[(k * 3) % rooms]});" for k, it in enumerate(item)]
        lines.append("    }")
    lines.append("    void loop() {")
    for k, it in enumerate(item[:3]):
        target = room[((k * 3) + rooms // 2) % rooms]
        lines.append(f"        achieve placed({it}, {target});" if goals else
                     "        Idle(1);")
    lines += ["        Idle(100);", "    }", "}", ""]
    return "\n".join(lines) + METAS


def median_time(action, repeat):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        action()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def planning_figures(repeat):
    """colc's planning of every goal of an errand (reachability, the engine, colc's
    check of each plan, and the on-board code it becomes), beside the rest of a
    compile of the same script without goals."""
    print(f"colc's planning (engine: {engines.describe()}; every goal, and the on-board "
          "code it becomes) beside the rest of a compile")
    print(f"{'objects':>8} {'goals':>5} {'actions':>8} {'facts':>6} {'steps':>6} "
          f"{'cost':>5} {'planning':>10} {'engines':>9} {'reference':>10}  "
          "RAM estimate (Uno: 2048 B; tables and search may take half)")
    folder = Path(tempfile.mkdtemp(prefix="colc-bench-planning-"))
    for objects in SIZES:
        text = errand(objects)
        path = folder / f"Errand{objects}.commonlang"
        path.write_text(text)
        reference_path = folder / f"Plain{objects}.commonlang"
        reference_path.write_text(errand(objects, goals=False))
        source = SourceFile(str(path), text)
        folders = search_path(str(path))
        result = {}

        def plan_once(source=source, folders=folders, result=result):
            engines._MEMO.clear()          # each run plans, as a fresh build does
            reporter = Reporter()
            _, plans = planned(parse(source, reporter), folders, reporter)
            result["plans"], result["errors"] = plans, reporter.errors

        planning = median_time(plan_once, repeat)
        reference = median_time(lambda p=reference_path: compile_file(p), repeat)
        plans = result["plans"].get(f"Errand{objects}")
        if plans is None:
            print(f"{objects:>8}  planning failed: {result['errors'][:1]}")
            continue
        solving = median_time(lambda plans=plans: _solve_again(plans), repeat)
        steps = sum(len(g.plan.steps) for g in plans.goals)
        cost = sum(g.plan.cost for g in plans.goals)
        needed, _ = plans.ram
        fits = "fits" if needed <= 1024 else "too big: colc build refuses it for an Uno"
        print(f"{objects:>8} {len(plans.goals):>5} {len(plans.grounded.actions):>8} "
              f"{len(plans.grounded.dynamic):>6} {steps:>6} {cost:>5} "
              f"{planning * 1000:>8.0f}ms {solving * 1000:>7.0f}ms {reference * 1000:>8.0f}ms"
              f"  {needed} B ({fits})")
        proven = [g.plan.search for g in plans.goals if not g.plan.optimal]
        if proven:
            print(f"{'':>8}   not proven optimal: {len(proven)} of {len(plans.goals)} goals "
                  f"({proven[0]})")
    print("  (planning: the whole goal stage of the front end, medians of runs; engines: "
          "the goals' reachability tests, engine runs and plan checks alone, the rest is "
          "writing and parsing the on-board code; reference: compile_file of the same "
          "script with Idle(1) for each goal and no world)")


def _solve_again(plans):
    engines._MEMO.clear()
    for goal in plans.goals:
        solve(plans.domain, plans.world, plans.grounded, goal.plan.start, goal.written)


def engine_figures():
    """The engines' own command lines on the PDDL `colc plan -o` writes, each
    goal of the errands and of a building where costs matter (the lift at cost
    10 against stairs at 2 a floor), beside colc's plans."""
    print()
    print("the engines' own command lines on the same PDDL: seconds and plan cost, summed "
          f"over the goals (each run stopped after {ENGINE_CAP_S:g} s: '>')")
    columns = [("colc", None), ("FD lama-first", ("fd", "lama-first")),
               ("FD A* LM-cut", ("fd", "seq-opt-lmcut")),
               ("pyperplan gbf hFF", ("pyperplan", "gbf hff")),
               ("pyperplan A* LM-cut", ("pyperplan", "astar lmcut"))]
    print(f"{'world':<14}" + "".join(f"{name:>22}" for name, _ in columns))
    folder = Path(tempfile.mkdtemp(prefix="colc-bench-engines-"))
    worlds = [(f"errand {n}", errand(n), None) for n in SIZES]
    worlds += [(f"building {floors}x", building(floors), building_kinds) for floors in (6, 12)]
    for label, text, kinds in worlds:
        here = folder / label.replace(" ", "_")
        here.mkdir()
        if kinds:
            kinds(here)
        path = here / "World.commonlang"
        path.write_text(text)
        engines._MEMO.clear()
        start = time.perf_counter()
        reporter = Reporter()
        _, plans = planned(parse(SourceFile(str(path), text), reporter), search_path(str(path)),
                           reporter)
        colc_time = time.perf_counter() - start
        (script,) = plans.values()
        cells = [f"{colc_time:7.2f}s {sum(g.plan.cost for g in script.goals):>5}"
                 f"{'' if all(g.plan.optimal for g in script.goals) else '~'}"]
        for _, (engine, config) in columns[1:]:
            total, cost, stopped = 0.0, 0, False
            for goal in script.goals:
                seconds, steps = _run_engine(engine, config, script, goal, here)
                total += seconds
                if steps is None:
                    stopped = True
                    break
                cost += _cost(script, steps)
            cells.append(f"{'>' if stopped else ' '}{total:6.2f}s {'-' if stopped else cost:>5}"
                         " ")
        print(f"{label:<14}" + "".join(f"{c:>22}" for c in cells))
    print("  (colc: its whole goal stage, '~' where a plan is not proven optimal; FD: the "
          "up-fast-downward wheel's driver, translation included; pyperplan reads no costs: "
          "its plans are costed with the robot files' costs here)")


ENGINE_CAP_S = 60.0


def _run_engine(engine, config, script, goal, folder):
    """(seconds, the plan's steps or None when stopped) of one engine run on the
    goal's PDDL, as colc plan -o writes it."""
    from commonlang.planning.pddl import domain_text, problem_text

    costs = engine == "fd"
    (folder / "d.pddl").write_text(domain_text(script.domain, costs=costs))
    (folder / "p.pddl").write_text(problem_text(script.domain, script.world, goal.plan.start,
                                                goal.written, costs=costs))
    if engine == "fd":
        command = engines.FastDownward.find().command("--plan-file", "plan", "--alias", config,
                                                      "d.pddl", "p.pddl")
        plan = folder / "plan"
    else:
        search, heuristic = config.split()
        command = [sys.executable, "-m", "pyperplan", "-s", search, "-H", heuristic,
                   "d.pddl", "p.pddl"]
        plan = folder / "p.pddl.soln"
    plan.unlink(missing_ok=True)
    start = time.perf_counter()
    status, _ = engines._run(command, folder, ENGINE_CAP_S)
    seconds = time.perf_counter() - start
    if status is None or not plan.is_file():
        return seconds, None
    return seconds, [s for s in plan.read_text().splitlines() if s.startswith("(")]


def _cost(script, steps) -> int:
    by_name = {"(" + " ".join([a.metamethod.lower(), *(x.lower() for x in a.args)]) + ")": a
               for a in script.grounded.actions}
    return sum(by_name[s].cost for s in steps)


TAKE_LIFT = """  <metamethod name="TakeLift">
    <doc>Ride the lift from room origin to room destination.</doc>
    <param name="origin" type="int" object="room"/>
    <param name="destination" type="int" object="room"/>
    <action cost="10">
      <pre>at(origin)</pre>
      <pre>lift(origin, destination)</pre>
      <add>at(destination)</add>
      <del>at(origin)</del>
    </action>
    <body><![CDATA[
      wait_until(monotonic() + 1.0)
    ]]></body>
  </metamethod>

"""


def building_kinds(folder):
    """An EV3 kind with a lift (cost 10) beside its GoTo (cost 2), into `folder`."""
    library = ROOT / "commonlang" / "platforms" / "ev3dev" / "robots"
    kind = (library / "LegoMindstormsEV3.xml").read_text()
    kind = kind.replace('name="LegoMindstormsEV3"', 'name="LiftEV3"')
    kind = kind.replace("  <!-- Goals and tasks", TAKE_LIFT + "  <!-- Goals and tasks", 1)
    kind = kind.replace("  <world>\n", '  <world>\n    <fact name="lift" args="room room">'
                        "<doc>a lift runs between the rooms</doc></fact>\n", 1)
    (folder / "LiftEV3.xml").write_text(kind)
    config = (library / "EV3_1.xml").read_text()
    (folder / "LiftEV3_1.xml").write_text(config.replace(
        'name="EV3_1" kind="LegoMindstormsEV3"', 'name="LiftEV3_1" kind="LiftEV3"'))


def building(floors) -> str:
    """A house of `floors` floors, a landing on each, stairs between neighbouring
    landings (GoTo, cost 2) and a lift between any two (cost 10); an item on the
    ground floor to each of three floors: the lift pays from five floors up."""
    rooms = [f"f{i}" for i in range(floors)]
    lines = ["script Building targets (LiftEV3, LiftEV3_1) {", "    world {",
             f"        room {', '.join(rooms)};", "        item a, b, c;"]
    for a, b in itertools.pairwise(rooms):
        lines += [f"        path({a}, {b});", f"        path({b}, {a});"]
    lines += [f"        lift({a}, {b});" for a in rooms for b in rooms if a != b]
    lines += ["        at(f0);", "        free();", "        placed(a, f0);",
              "        placed(b, f0);", "        placed(c, f0);", "    }", "    void loop() {"]
    targets = [floors - 1, 2, floors // 2]
    lines += [f"        achieve placed({it}, f{to});" for it, to in zip("abc", targets)]
    lines += ["        Idle(100);", "    }", "}", ""]
    return "\n".join(lines) + METAS.replace("    meta void Idle",
                                            "    meta void TakeLift(int origin, int destination);\n"
                                            "    meta void Idle")


def unreachable_figures():
    """Goals out of reach among 20 items: colc's located error beside the engines'
    own command lines on the same PDDL (a search like colc's before)."""
    from commonlang.planning.domain import check_world, script_domain
    from commonlang.planning.pddl import domain_text, problem_text
    from commonlang.robots.lookup import resolve

    print()
    print("goals out of reach among 20 items: colc's located error beside the engines on "
          f"the same PDDL (stopped after {ENGINE_CAP_S:g} s: '>')")
    folder = Path(tempfile.mkdtemp(prefix="colc-bench-unreachable-"))
    cases = [("no way into the attic", "placed(i0, attic)", {("placed", ("i0", "attic"))}),
             ("two items in one hand", "carrying(i0) && carrying(i1)",
              {("carrying", ("i0",)), ("carrying", ("i1",))})]
    for label, goal_text, goal in cases:
        text = errand(20).replace("room r0,", "room attic, r0,", 1)
        text = re.sub(r"(        achieve [^;]*;\n)+", f"        achieve {goal_text};\n", text)
        path = folder / "Unreachable.commonlang"
        path.write_text(text)
        engines._MEMO.clear()
        start = time.perf_counter()
        reporter = Reporter()
        planned(parse(SourceFile(str(path), text), reporter), search_path(str(path)), reporter)
        colc_time = time.perf_counter() - start
        message = next((e.message for e in reporter.errors if e.code == "E0602"), "no error")
        print(f"  {label}: colc {colc_time * 1000:.0f} ms: {message}")
        program = parse(SourceFile(str(path), text))
        robots = resolve(program, search_path(str(path)), Reporter(), targets.available())
        script = program.scripts[0]
        domain = script_domain(script, program.metamethods, robots, Reporter(), str(path))
        world = check_world(script, domain, Reporter(), str(path))
        for costs, name in ((True, "fd"), (False, "pyperplan")):
            (folder / "d.pddl").write_text(domain_text(domain, costs=costs))
            (folder / "p.pddl").write_text(problem_text(domain, world, world.initial,
                                                        frozenset(goal), costs=costs))
            command = (engines.FastDownward.find().command("--alias", "lama-first", "d.pddl",
                                                           "p.pddl") if name == "fd" else
                       [sys.executable, "-m", "pyperplan", "-s", "gbf", "-H", "hff", "d.pddl",
                        "p.pddl"])
            start = time.perf_counter()
            status, _ = engines._run(command, folder, ENGINE_CAP_S)
            seconds = time.perf_counter() - start
            said = ">" if status is None else " "
            print(f"    reference: {'FD lama-first' if name == 'fd' else 'pyperplan gbf hFF'} "
                  f"on the same PDDL: {said}{seconds:.2f} s (exit status {status})")


def _colc(*args):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-m", "commonlang", *map(str, args)],
                          capture_output=True, text=True, env=env, timeout=600)


def _sizes(stdout):
    flash = re.search(r"Sketch uses (\d+) bytes", stdout)
    ram = re.search(r"Global variables use (\d+) bytes", stdout)
    return (int(flash.group(1)), int(ram.group(1))) if flash and ram else None


def plain_delivery() -> str:
    """The Delivery example with each `achieve` replaced by its plan's calls."""
    delivery = ROOT / "examples" / "Delivery.commonlang"
    source = SourceFile(str(delivery), delivery.read_text())
    reporter = Reporter()
    _, plans = planned(parse(source, reporter), search_path(str(delivery)), reporter)
    goals = plans["Delivery"].goals
    text = delivery.read_text()
    text = re.sub(r"    world \{.*?\n    \}\n", "", text, flags=re.S)
    for goal in goals:
        calls = "\n".join(f"        {s.metamethod}({', '.join(map(str, s.numbers))});"
                          for s in goal.plan.steps)
        text = re.sub(r"        achieve [^;]*;", lambda _: calls, text, count=1)
    return text


def firmware_figures():
    print()
    print("Delivery firmware on the Uno (avr-gcc -Os, colc build --compile)")
    folder = Path(tempfile.mkdtemp(prefix="colc-bench-planning-fw-"))
    plain = folder / "Delivery.commonlang"
    plain.write_text(plain_delivery())
    rows = [("goals + on-board replanning", ROOT / "examples" / "Delivery.commonlang"),
            ("reference: the plans as plain calls", plain)]
    for label, path in rows:
        built = _colc("build", path, "-o", folder / label.split(":")[0].replace(" ", "_"),
                      "--compile", "--target", "ShieldBot1")
        sizes = _sizes(built.stdout)
        if sizes is None:
            print(f"  {label}: build failed\n{built.stderr}")
            return
        print(f"  {label:<38} flash {sizes[0]:>6} B   RAM (globals) {sizes[1]:>5} B")
    planned_out = _colc("plan", ROOT / "examples" / "Delivery.commonlang").stdout
    estimate = re.search(r"RAM it needs on an 8-bit board: about (\d+) bytes \((.+?)\)(?:;|$)",
                         planned_out, re.MULTILINE)
    if estimate:
        print(f"  search's RAM estimate (stack + facts): {estimate.group(1)} B "
              f"({estimate.group(2)})")


def replanning_latency():
    from commonlang.sim.simulator import simulate
    from commonlang.platform.trace import printed_text

    runs = simulate(ROOT / "examples" / "Delivery.commonlang",
                    ROOT / "examples" / "scenarios" / "delivery.toml", only="ShieldBot1")
    events = [(e.t_ms, printed_text(e)) for e in runs[0].events if e.source == "out"]
    failed = next(t for t, text in events if text.startswith("colc failed"))
    replan = next(t for t, text in events if text.startswith("colc replan"))
    calls = [c for c in runs[0].calls if c.name == "GoTo"]
    print()
    print("replanning on the Uno after the injected failure (simavr)")
    print(f"  failure -> first replan logged: {replan - failed:8.1f} ms   "
          f"reference: the failed GoTo lasted {failed - calls[0].t_ms:8.1f} ms")
    print("  (both include the serial line's time for the log lines, 115200 baud)")


# ----- on-board replanning: this checkout beside a reference ---------------------

SMALL = """script Small targets (ArduinoShieldBot, ShieldBot1), (LegoMindstormsEV3, EV3_1) {
    world {
        room hall, kitchen, lab;
        item cup, book;
        path(hall, kitchen);
        path(kitchen, hall);
        path(hall, lab);
        path(lab, hall);
        path(lab, kitchen);
        path(kitchen, lab);
        at(hall);
        free();
        placed(cup, kitchen);
        placed(book, lab);
    }

    int rounds = 0;

    void loop() {
        if (rounds == 0) {
            achieve placed(cup, lab);
            rounds++;
            Log("done");
        }
        Idle(500);
    }
}
""" + METAS

# a bump in the first leg (5 objects) or the second (the grid)
BUMPS = {"Small": ("400ms", "700ms"), "Grid": ("1400ms", "1700ms")}


def _reference_checkout(ref):
    """A temporary git worktree of `ref` (removed by the caller), or None."""
    folder = Path(tempfile.mkdtemp(prefix="colc-bench-reference-")) / "tree"
    done = subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(folder),
                           ref], capture_output=True, text=True)
    if done.returncode != 0:
        print(f"  reference {ref}: git worktree failed: {done.stderr.strip()}")
        return None
    return folder


# colc from a given checkout, even where another one is pip-installed editable (its
# finder on sys.meta_path would win over PYTHONPATH)
_RUN_FROM = """import sys
sys.path.insert(0, sys.argv.pop(1))
sys.meta_path[:] = [f for f in sys.meta_path if "Editable" not in type(f).__name__]
sys.argv[0] = "colc"
from commonlang.cli.main import main
sys.exit(main())
"""


def _colc_in(tree, *args):
    env = dict(os.environ, PYTHONHASHSEED="0")
    env.pop("PYTHONPATH", None)
    return subprocess.run([sys.executable, "-c", _RUN_FROM, str(tree), *map(str, args)],
                          capture_output=True, text=True, env=env, timeout=1200)


def _scripts(folder):
    small = folder / "Small.commonlang"
    small.write_text(SMALL)
    grid = folder / "Grid.commonlang"
    grid.write_text((ROOT / "tests" / "fixtures" / "goals" / "Grid.commonlang").read_text())
    return {"Small": (5, small), "Grid": (20, grid)}


def _uno_figures(tree, name, script, folder):
    """(flash, RAM, replan ms or a reason) of one script built by checkout `tree`."""
    built = _colc_in(tree, "build", script, "-o", folder / f"{name}-uno", "--compile",
                     "--target", "ShieldBot1")
    text = built.stdout + built.stderr
    flash = re.search(r"(?:Sketch uses|uses) (\d+) bytes \((\d+)%\) of program storage", text)
    ram = re.search(r"Global variables use (\d+) bytes", text)
    sizes = (f"{flash.group(1)} B ({flash.group(2)}%)" if flash else "?",
             f"{ram.group(1)} B" if ram else "?")
    if built.returncode != 0:
        return (*sizes, "does not build: " + (text.strip().splitlines() or ["?"])[-1][:60])
    start, end = BUMPS[name]
    scenario = folder / f"{name}.toml"
    scenario.write_text(f'description = "a bump"\nduration = "40s"\n\n[inputs]\n'
                        f'bumper = [[0, false], ["{start}", true], ["{end}", false]]\n')
    run = _colc_in(tree, "sim", script, "--target", "ShieldBot1", "--scenario", scenario)
    logs = re.findall(r"^\s*([0-9.]+) ms meta Log \"(.*)\"$", run.stdout, re.MULTILINE)
    failed = next((float(t) for t, line in logs if line.startswith("colc failed")), None)
    replan = next((float(t) for t, line in logs if line.startswith("colc replan")), None)
    if failed is None or replan is None:
        return (*sizes, "no replan in the trace")
    return (*sizes, f"{replan - failed:.1f} ms")


def _ev3_figures(tree, name, script, folder):
    built = _colc_in(tree, "build", script, "-o", folder / f"{name}-ev3", "--target", "EV3_1")
    if built.returncode != 0:
        return ("does not build",)
    program = next((folder / f"{name}-ev3").rglob("*.py"))
    return (f"{len(program.read_bytes())} B",)


def _python_search_ms(script):
    """The EV3 program's own replanning (this checkout's Python back end) on the host:
    the grid's tables, the robot bumped on its plan's second leg, median of 5."""
    from commonlang.backends.python.goal_runtime import shared

    source = SourceFile(str(script), script.read_text())
    reporter = Reporter()
    _, plans = planned(parse(source, reporter), search_path(str(script)), reporter)
    tables = next(iter(plans.values())).tables
    names = {}
    exec(shared(tables, "colc_act", "colc_say"), names)       # our own generated code
    goal = tables.goals[0]
    second = tables.actions[goal.plan[1]] if len(goal.plan) > 1 else tables.actions[goal.plan[0]]
    state = names["_colc_belief"]
    first = tables.actions[goal.plan[0]]
    if len(goal.plan) > 1:
        for fact in first.delete:
            state &= ~(1 << fact)
        for fact in first.add:
            state |= 1 << fact
    for fact in second.fail_delete:
        state &= ~(1 << fact)
    times = []
    for _ in range(5):
        names["_colc_belief"] = state
        names["_colc_next"][0] = 1 if len(goal.plan) > 1 else 0
        names["_colc_detour"][:] = [[], 0, -1]
        begin = time.perf_counter()
        found = names["_colc_replan"](0)
        times.append(time.perf_counter() - begin)
    assert found[0] == 0, found
    return statistics.median(times) * 1000


def onboard_figures(reference):
    print()
    print(f"on-board replanning: this checkout beside {reference} (its replanning was "
          "generated CommonLang), the same scripts, PYTHONHASHSEED=0")
    tree = _reference_checkout(reference)
    folder = Path(tempfile.mkdtemp(prefix="colc-bench-onboard-"))
    try:
        print(f"  {'objects':>7}  {'build':<10} {'Uno flash':>14} {'Uno RAM':>9} "
              f"{'Uno replan (simavr)':<40} {'EV3 program':>12}")
        for name, (objects, script) in _scripts(folder).items():
            for label, checkout in (("this", ROOT), (reference, tree)):
                if checkout is None:
                    continue
                flash, ram, replan = _uno_figures(checkout, name, script,
                                                  folder / label.replace("/", "_"))
                (ev3,) = _ev3_figures(checkout, name, script, folder / label.replace("/", "_"))
                print(f"  {objects:>7}  {label:<10} {flash:>14} {ram:>9} {replan:<40} {ev3:>12}")
            print(f"  {objects:>7}  EV3 search (this checkout's Python, CPython on this "
                  f"host): {_python_search_ms(script):.2f} ms")
        print("  (Uno replan: from the failure's log call to the replan's, on simavr's cycle "
              "clock; it includes building the first log line)")
    finally:
        if tree is not None:
            subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(tree)],
                           capture_output=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--no-firmware", action="store_true",
                        help="skip avr-gcc and simavr (planning figures only)")
    parser.add_argument("--no-engines", action="store_true",
                        help="skip the engines' own command lines (minutes at 100 objects)")
    parser.add_argument("--onboard-only", action="store_true",
                        help="only the on-board replanning figures")
    parser.add_argument("--reference", default="main",
                        help="the git revision to compare on-board replanning with")
    args = parser.parse_args()
    if not args.onboard_only:
        planning_figures(args.repeat)
        if not args.no_engines:
            engine_figures()
            unreachable_figures()
    if not args.no_firmware:
        if not args.onboard_only:
            firmware_figures()
            replanning_latency()
        onboard_figures(args.reference)


if __name__ == "__main__":
    main()
