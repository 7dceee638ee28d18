"""The top-level names a helper's native code defines (backends/native_names.py),
which decide the helpers a program keeps: a helper is emitted when emitted code
mentions a name it defines."""

from __future__ import annotations

from commonlang.backends.cpp.backend import CppBackend
from commonlang.backends.native_names import defined_names_in

NOT_CODE = CppBackend.not_code


def test_a_function_after_an_attribute_is_what_is_defined():
    code = ("__attribute__((noinline)) void servoPulses(uint16_t left) {\n"
            "    pulse(left);\n"
            "}\n"
            "uint8_t high = 3;\n")
    assert defined_names_in(code, NOT_CODE) == {"servoPulses", "high"}


def test_code_that_mentions_an_attribute_does_not_pull_in_a_helper_that_has_one():
    """`__attribute__` is no name a helper defines, so another helper's
    `__attribute__((noinline))` does not make the first one reachable."""
    first = "__attribute__((noinline)) void servoPulses(uint16_t left) {\n}\n"
    second = "__attribute__((noinline)) void other() {\n}\n"
    mentioned = {"__attribute__", "noinline", "void", "other"}
    assert not defined_names_in(first, NOT_CODE) & mentioned
    assert defined_names_in(second, NOT_CODE) == {"other"}
