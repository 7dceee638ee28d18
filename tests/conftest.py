"""Fixtures for every test: an isolated cache and a predictable environment."""

from __future__ import annotations

import pytest


@pytest.fixture(autouse=True)
def isolated_cache(tmp_path_factory, monkeypatch):
    """Each test session validates robot files itself (no validation cache from outside)."""
    cache = tmp_path_factory.getbasetemp() / "xdg-cache"
    monkeypatch.setenv("XDG_CACHE_HOME", str(cache))
    monkeypatch.delenv("COLC_PATH", raising=False)
    monkeypatch.setenv("NO_COLOR", "1")
