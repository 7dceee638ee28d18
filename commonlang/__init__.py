"""colc — the CommonLang compiler: one robot behaviour, a native program per robot."""

import os as _os

__version__ = "0.1.0"

# The data packages colc registers at its plug-in points (commonlang.targets,
# commonlang.metamethods) sit inside the package in a wheel, but at the top of the
# repository in a checkout. When this package is imported from a checkout -- as
# `python -m commonlang` or `python -c ...` run in its root does, even with colc
# installed -- they are found at the top of the repository too.
_here = _os.path.dirname(_os.path.abspath(__file__))
if not _os.path.isdir(_os.path.join(_here, "targets")) and \
        _os.path.isfile(_os.path.join(_os.path.dirname(_here), "targets", "__init__.py")):
    __path__.append(_os.path.dirname(_here))  # noqa: F821 -- a package's own __path__
