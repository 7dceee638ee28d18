"""`textx generate X.commonlang --target python_pi`: the Pi programs of a script's
target pairs, through colc's own pipeline (registered under textx_generators)."""

from commonlang.platform.textx import target_generator

python_pi = target_generator("python_pi",
                             "Python 3 (gpiozero) programs for the script's Raspberry Pi "
                             "target pairs")
