"""What a back end builds on (SDK): the Backend protocol a `colc.backends` entry
point names, the Writer base that spells IR statements and expressions with a
language's precedence, and the target-neutral IR (ir) it writes from.
(commonlang/backends/ holds them, and colc's own C++ and Python back ends.)"""

from commonlang.backends.backend import Backend
from commonlang.backends.writer import INDENT, Writer
from commonlang.middle import ir

__all__ = ["INDENT", "Backend", "Writer", "ir"]
