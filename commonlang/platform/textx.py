"""A platform's textX generators (SDK): `target_generator` makes the generator of one
target, which a platform registers under textX's `textx_generators` group, so that
`textx generate x.commonlang --target NAME` writes that target's programs."""

from __future__ import annotations

from commonlang.textx_plugin import target_generator

__all__ = ["target_generator"]
