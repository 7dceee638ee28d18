"""colc's shipped targets: each sub-folder with a target.toml (arduino/, python_ev3/).
colc finds them through the `colc.targets` entry point like any other target
package; the textX generators below are registered in pyproject.toml under
`textx_generators`, so `textx generate x.commonlang --target arduino` works."""

from commonlang.frontend.textx_language import target_generator

arduino = target_generator("arduino", "Arduino C++ sketches for the script's Arduino target pairs")
python_ev3 = target_generator("python_ev3",
                              "Python (ev3dev2) programs for the script's EV3 target pairs")
