"""CompileOptions.leave_out: the pairs it names (Script/Configuration) are not
compiled, and the rest are compiled exactly as without it (the studio simulates the
robots a simulator can run this way)."""

from __future__ import annotations

from colc_testing import ROOT

from commonlang.driver import CompileOptions, compile_file
from commonlang.sim.simulator import compile_script, plan

MESSAGES = ROOT / "examples" / "Messages.commonlang"


def test_left_out_pairs_are_not_compiled_and_the_others_are_unchanged():
    every = {(o.script, o.config): o.text for o in compile_file(MESSAGES).outputs}
    assert len(every) == 3
    left = compile_file(MESSAGES, CompileOptions(leave_out=frozenset({"Follower/EV3_1"})))
    assert {(o.script, o.config): o.text for o in left.outputs} == {
        k: v for k, v in every.items() if k != ("Follower", "EV3_1")}
    # a configuration's name alone is no pair's name here: it leaves nothing out
    assert len(compile_file(MESSAGES, CompileOptions(leave_out=frozenset({"EV3_1"})))
               .outputs) == 3


def test_a_plan_leaves_out_the_robots_named():
    script = compile_script(str(MESSAGES), leave_out=frozenset({"Coordinator/EV3_1"}))
    ready = plan(str(MESSAGES), ready=script)
    assert [(o.script, o.config) for o, *_ in ready.targets] == [
        ("Follower", "ShieldBot1"), ("Follower", "EV3_1")]
