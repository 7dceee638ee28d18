"""colc — the CommonLang compiler: one robot behaviour, a native program per robot."""

__version__ = "0.1.0"
