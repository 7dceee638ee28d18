"""Fixtures for every test: an isolated cache and a predictable environment."""

from __future__ import annotations

import os
import signal
import time

import pytest
from colc_testing import run_cache
from hypothesis.internal.conjecture import providers

from lanes import is_slow, lanes_of, slow_tests, unmeasured_modules
from hypothesis.internal.constants_ast import Constants

# Hypothesis (6.155) mixes the literal constants of the non-test modules loaded at the
# time, colc's own, into what it draws. The seeded CI slices (tests/differential,
# tests/fuzz) would then draw other inputs whenever colc's code gains a constant, or
# when another test happened to import more of colc first (test_a_seeded_sample_
# covers_every_feature passed alone and failed in the whole suite): a seeded draw
# must depend on its seed alone. hypothesis is pinned, so this private hook is known;
# tests/test_seeded_draws.py fails if it moves.
_NO_LOCAL_CONSTANTS = Constants()
providers._get_local_constants = lambda: _NO_LOCAL_CONSTANTS

# A test run started as a background job (`cmd &` in a script, nohup, some CI
# runners) starts with Ctrl-C ignored, and an ignored signal stays ignored in every
# program it starts: the robots that the tests stop with SIGINT, as a person stops
# them on the robot, would run on until killed. Each test process takes Python's
# own handler back, so its children start with the default, as from a terminal.
if signal.getsignal(signal.SIGINT) == signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)


@pytest.fixture(autouse=True)
def isolated_cache(tmp_path_factory, monkeypatch):
    """Each test session validates robot files itself (no validation cache from
    outside); the processes of one `pytest -n` run share their cache (run_cache)."""
    cache = run_cache(tmp_path_factory)
    monkeypatch.setenv("XDG_CACHE_HOME", str(cache))
    monkeypatch.delenv("COLC_PATH", raising=False)
    monkeypatch.setenv("NO_COLOR", "1")


def pytest_configure(config):
    """When this run started, for the processes of a `pytest -n` run alike (they
    inherit the environment): what an earlier run left may be cleared, not what
    another process of this one wrote (tests/studio/conftest.py's screenshots)."""
    if not hasattr(config, "workerinput"):
        os.environ["COLC_TEST_RUN_STARTED"] = repr(time.time())


def pytest_collection_modifyitems(config, items):
    """Mark each test with its lanes (tests/lanes.py) and `slow` when measured so, or
    when its module is new and needs a tool (until tools/slow_tests.py measures it)."""
    slow, measured = slow_tests()
    for item in items:
        lanes = lanes_of(item.path)
        for lane in lanes:
            item.add_marker(lane)
        if is_slow(item.nodeid.split("[")[0].removeprefix("tests/"), lanes, slow, measured):
            item.add_marker("slow")


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    """A set-up of a second or more is kept in the junit file (--junitxml) as the
    test's property `setup`: tools/slow_tests.py counts a module's first set-up (its
    module fixtures) towards the module, which the fast lane pays while it keeps any
    of the module's tests."""
    outcome = yield
    report = outcome.get_result()
    if report.when == "setup" and report.duration >= 1.0:
        item.user_properties.append(("setup", f"{report.duration:.2f}"))


def pytest_terminal_summary(terminalreporter, config):
    """Name the test modules tests/slow_tests.txt has no figures for: their lane is a
    guess until a run measures them. (From the folder, not the collected items: with
    pytest-xdist this process collects nothing.)"""
    unmeasured = unmeasured_modules()
    if unmeasured:
        terminalreporter.write_line(
            f"lanes: {len(unmeasured)} test module(s) not measured in tests/slow_tests.txt; "
            "run them with --junitxml=new.xml, then python tools/slow_tests.py "
            "--add 2 new.xml: " + ", ".join(unmeasured))
