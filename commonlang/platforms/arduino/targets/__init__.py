"""The Arduino platform's target: the sub-folder arduino/ with its target.toml, found
through the `colc.targets` entry point like any other target package. The textX
generator below is registered under `textx_generators`, so `textx generate
x.commonlang --target arduino` works."""

from commonlang.platform.textx import target_generator

arduino = target_generator("arduino", "Arduino C++ sketches for the script's Arduino target pairs")
