"""colc's cache folder (SDK): where a platform keeps what it builds once and reuses
(a built core, a simulator harness), keyed by everything it was made from."""

from commonlang.resources import cache_root

__all__ = ["cache_root"]
