"""The EV3 platform's target: the sub-folder python_ev3/ with its target.toml, found
through the `colc.targets` entry point. The textX generator below is registered
under `textx_generators` (`textx generate x.commonlang --target python_ev3`)."""

from commonlang.platform.textx import target_generator

python_ev3 = target_generator("python_ev3",
                              "Python (ev3dev2) programs for the script's EV3 target pairs")
