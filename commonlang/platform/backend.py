"""What a back end builds on (SDK): the Backend protocol a `colc.backends` entry
point names, the Writer base that spells IR statements and expressions with a
language's precedence, and the target-neutral IR (ir) it writes from.
(commonlang/backends/ holds them, and colc's own C++ and Python back ends.)

Since SDK 1.1 also colc's Python back end and writer (PythonBackend, PythonWriter),
for a platform whose language is a dialect of Python (MicroPython, say): it extends
them with what its dialect lacks instead of spelling Python again."""

from typing import TYPE_CHECKING

from commonlang.backends.backend import Backend
from commonlang.backends.python.backend import PythonBackend
from commonlang.backends.python.writer import PythonWriter
from commonlang.backends.writer import INDENT, Writer
from commonlang.middle import ir

if TYPE_CHECKING:
    # what a back end's methods are handed, named for a platform's annotations
    from commonlang.backends.generate import GenerateOptions as GenerateOptions
    from commonlang.robots.model import Parameter as Parameter
    from commonlang.targets import Target as Target

__all__ = ["INDENT", "Backend", "PythonBackend", "PythonWriter", "Writer", "ir"]
