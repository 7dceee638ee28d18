"""The one line a missing optional dependency gets names the extra that really holds
it, read from the installed package's metadata (commonlang/platform/extras.py)."""

from __future__ import annotations

import pytest

from commonlang.platform.extras import DISTRIBUTIONS, MissingExtra, missing_extra, require


@pytest.mark.parametrize("module, extra", [("ev3dev2", "sim"), ("matplotlib", "sim"),
                                           ("uvicorn", "studio"), ("distributed", "sweep")])
def test_a_missing_module_names_its_extra(module, extra):
    found = missing_extra(ModuleNotFoundError(f"No module named '{module}'", name=module),
                          "colc something")
    assert str(found) == (f"colc something needs {DISTRIBUTIONS[module]}, which is not "
                          f"installed: pip install 'colc[{extra}]'")


def test_a_module_of_no_extra_is_a_bug_not_a_missing_extra():
    assert missing_extra(ModuleNotFoundError("x", name="commonlang.nothing"), "colc x") is None


def test_require_raises_only_for_what_is_absent():
    require("json", "colc itself")
    with pytest.raises(MissingExtra, match="pip install no_such_module_here"):
        require("no_such_module_here", "colc test")
