"""The checker's and lowering's memo of constant values keeps no frames alive.

A stored exception with a traceback kept every frame it had passed through, and
with them the checker and its locals, for as long as the syntax tree lived: 11 MB
of a 10,000-line script's peak memory (bench/bench_compiler.py prints the peak).
"""

from commonlang import targets
from commonlang.driver import check_source, read_source
from commonlang.frontend import syntax as s
from commonlang.middle.lower import lower

SCRIPT = """script Memo targets (ArduinoShieldBot, ShieldBot1), (LegoMindstormsEV3, EV3_1) {
    int counter = 0;
    void loop() {
        counter = counter + 1 * 2;
        if (counter > 3 && Touching()) { counter = 0 - counter; }
        Log("n " + counter);
    }
}
metamethodscollection {
    meta boolean Touching();
    meta void Log(string text);
}
"""


def _expressions(node, seen):
    if id(node) in seen:
        return
    seen.add(id(node))
    if isinstance(node, s.Expr):
        yield node
    if isinstance(node, list):
        for item in node:
            yield from _expressions(item, seen)
    elif isinstance(node, s.Node):
        for name in node.__dataclass_fields__:
            if name not in ("symbol", "callee", "constant"):
                yield from _expressions(getattr(node, name, None), seen)


def test_no_stored_exception_carries_a_traceback(tmp_path):
    path = tmp_path / "Memo.commonlang"
    path.write_text(SCRIPT)
    front = check_source(read_source(str(path), "CommonLang file"), ())
    assert not front.reporter.errors
    for script in front.checked.scripts:
        for pair in script.script.targets:
            robot = front.robots[(pair.kind, pair.config)]
            lower(front.checked, script, robot, targets.load(robot.kind.target),
                  front.reporter, path.name, {})
    memos = [e.constant for e in _expressions(front.program, set())
             if isinstance(e.constant, Exception)]
    assert memos, "the script has expressions that are not constant"
    assert all(memo.__traceback__ is None for memo in memos)
