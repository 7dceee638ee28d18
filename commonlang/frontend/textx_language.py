"""textX registration: `textx check x.commonlang` and `textx generate --target ...`.

The language entry point gives textX its own metamodel (with a model processor that
runs colc's checks, so `textx check` reports semantic errors too); the generators
run colc's pipeline for the target pairs of one target.
"""

from __future__ import annotations

from textx import generator, language
from textx.exceptions import TextXSemanticError


def _check_processor(model, metamodel):
    from commonlang.diagnostics import CompileError
    from commonlang.driver import compile_file

    filename = getattr(model, "_tx_filename", None)
    if not filename:
        return  # parsed from a string: nothing on disk to resolve robots against
    try:
        compile_file(filename)
    except CompileError as exc:
        errors = [d for d in exc.diagnostics if d.severity.value == "error"]
        first = errors[0]
        text = "\n".join(f"{d.location}: {d.message}" for d in errors)
        raise TextXSemanticError(text, line=first.line, col=first.col, filename=first.file)


@language("commonlang", "*.commonlang")
def commonlang_language():
    "CommonLang (CoL): one robot behaviour compiled for every robot of a fleet"
    from textx import metamodel_from_file

    from commonlang.resources import data_dir

    mm = metamodel_from_file(str(data_dir("grammar") / "commonlang.tx"), autokwd=True)
    mm.register_model_processor(_check_processor)
    return mm


def _generate(target_name, model, output_path):
    from commonlang.driver import build

    build(model._tx_filename, output_path or "build", target_name=target_name)


@generator("commonlang", "arduino")
def arduino_generator(metamodel, model, output_path, overwrite, debug, **custom_args):
    "Arduino C++ sketches for the script's Arduino target pairs"
    _generate("arduino", model, output_path)


@generator("commonlang", "python_ev3")
def python_ev3_generator(metamodel, model, output_path, overwrite, debug, **custom_args):
    "Python (ev3dev2) programs for the script's EV3 target pairs"
    _generate("python_ev3", model, output_path)
