"""Seeded hypothesis draws depend on the seed alone, not on which of colc's modules
are loaded (tests/conftest.py turns off Hypothesis's constants of local modules)."""

from __future__ import annotations

import subprocess
import sys

from colc_testing import ROOT

DRAW = '''
import sys
sys.path[:0] = [{tests!r}]
import conftest  # noqa: F401 -- what pytest loads first
if sys.argv[1] == "colc":
    import commonlang.driver, commonlang.sim.simulator  # noqa: F401 -- constants galore
from hypothesis import HealthCheck, given, settings, strategies as st
drawn = []
@settings(max_examples=300, derandomize=True, database=None, deadline=None,
          suppress_health_check=list(HealthCheck))
@given(st.lists(st.integers() | st.text(max_size=5), max_size=8))
def collect(value):
    drawn.append(value)
collect()
print(repr(drawn))
'''


def draws(imports: str) -> str:
    done = subprocess.run([sys.executable, "-c", DRAW.format(tests=str(ROOT / "tests")),
                           imports], capture_output=True, text=True, check=True,
                          timeout=300)
    return done.stdout


def test_seeded_draws_do_not_depend_on_the_modules_loaded():
    assert draws("none") == draws("colc")


def test_the_hook_turned_off_is_the_one_hypothesis_calls():
    from hypothesis.internal.conjecture import providers

    assert providers._get_local_constants().integers == set()
    assert "_get_local_constants()" in open(providers.__file__).read()
