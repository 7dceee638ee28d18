"""`textx generate X.commonlang --target micropython_microbit`: the micro:bit programs
of a script's target pairs, through colc's own pipeline (textx_generators)."""

from commonlang.platform.textx import target_generator

micropython_microbit = target_generator("micropython_microbit",
                                        "MicroPython programs for the script's micro:bit "
                                        "target pairs")
