"""Fixtures for every test: an isolated cache and a predictable environment."""

from __future__ import annotations

import pytest
from hypothesis.internal.conjecture import providers

from lanes import lanes_of, slow_tests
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


@pytest.fixture(autouse=True)
def isolated_cache(tmp_path_factory, monkeypatch):
    """Each test session validates robot files itself (no validation cache from outside)."""
    cache = tmp_path_factory.getbasetemp() / "xdg-cache"
    monkeypatch.setenv("XDG_CACHE_HOME", str(cache))
    monkeypatch.delenv("COLC_PATH", raising=False)
    monkeypatch.setenv("NO_COLOR", "1")


def pytest_collection_modifyitems(config, items):
    """Mark each test with its lanes (tests/lanes.py) and `slow` when measured so."""
    slow = slow_tests()
    for item in items:
        for lane in lanes_of(item.path):
            item.add_marker(lane)
        if item.nodeid.split("[")[0].removeprefix("tests/") in slow:
            item.add_marker("slow")
