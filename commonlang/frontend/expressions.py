"""Operators of CommonLang expressions and their precedence (docs/language.md#precedence).

This table is the one place the precedence lives: the parser applies it to the flat
operand/operator lists the grammar produces, and the editor grammar reads the
operator spellings from here.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TypeVar

# loosest (1) to tightest; every binary operator is left-associative
BINARY_PRECEDENCE = {
    "||": 1, "!||": 1,
    "&&": 2, "!&&": 2,
    "==": 3, "!=": 3,
    "<": 4, ">": 4, "<=": 4, ">=": 4,
    "+": 5, "-": 5,
    "*": 6, "/": 6, "%": 6,
}
UNARY_PRECEDENCE = 7
UNARY_OPERATORS = ("-", "!")

LOGICAL = {"||", "&&", "!||", "!&&"}
EQUALITY = {"==", "!="}
RELATIONAL = {"<", ">", "<=", ">="}
ARITHMETIC = {"+", "-", "*", "/", "%"}

# The negated forms are sugar: `a !&& b` is `!(a && b)`, `a !|| b` is `!(a || b)`.
NEGATED = {"!&&": "&&", "!||": "||"}

INT32_MIN, INT32_MAX = -(2 ** 31), 2 ** 31 - 1


# an operand (a syntax node, or textX's) and the token an operator came from
_Operand = TypeVar("_Operand")
_Token = TypeVar("_Token")


def fold_precedence(operands: Sequence[_Operand], operators: Sequence[tuple[str, _Token]],
                    make_binary: Callable[[str, _Token, _Operand, _Operand], _Operand]
                    ) -> _Operand:
    """Turn `a op b op c ...` into a left-associative tree by precedence.

    `operators` are (symbol, token) pairs; `make_binary(symbol, token, left, right)`
    builds a node. Shunting-yard: linear in the length of the chain.
    """
    values = [operands[0]]
    pending: list[tuple[str, _Token]] = []

    def reduce() -> None:
        symbol, token = pending.pop()
        right = values.pop()
        left = values.pop()
        values.append(make_binary(symbol, token, left, right))

    for (symbol, token), operand in zip(operators, operands[1:]):
        level = BINARY_PRECEDENCE[symbol]
        while pending and BINARY_PRECEDENCE[pending[-1][0]] >= level:
            reduce()
        pending.append((symbol, token))
        values.append(operand)
    while pending:
        reduce()
    return values[0]
