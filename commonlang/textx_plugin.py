"""textX registration: `textx check x.commonlang` and `textx generate --target ...`.

The language entry point gives textX its own metamodel (with a model processor that
runs colc's checks, so `textx check` reports semantic errors too). Generators are
made per target by `target_generator`: a target package registers one under
textX's `textx_generators` group for each of its targets (colc's own targets do so
in targets/__init__.py), and `colc` builds every target pair at once.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

from textx import GeneratorDesc, generator, language
from textx.exceptions import TextXSemanticError

if TYPE_CHECKING:
    from textx.metamodel import TextXMetaModel


def _check_processor(model: object, metamodel: TextXMetaModel) -> None:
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
def commonlang_language() -> TextXMetaModel:
    "CommonLang (CoL): one robot behaviour compiled for every robot of a fleet"
    from textx import metamodel_from_file

    from commonlang.resources import data_dir

    mm = metamodel_from_file(str(data_dir("grammar") / "commonlang.tx"), autokwd=True)
    mm.register_model_processor(_check_processor)
    return mm


def _build(model: Any, output_path: str | Path | None, target: str | None = None) -> None:
    from commonlang.driver import CompileOptions, build

    build(model._tx_filename, output_path or "build", CompileOptions(target_name=target))


@generator("commonlang", "colc")
def every_target(metamodel: TextXMetaModel, model: object, output_path: str | Path | None,
                 overwrite: bool, debug: bool, **custom_args: object) -> None:
    "the native program of every target pair of the script (as colc build)"
    _build(model, output_path)


def target_generator(target: str, description: str) -> GeneratorDesc:
    """A textX generator writing the programs of the script's target pairs whose
    robot kind uses `target`."""

    def generate(metamodel: TextXMetaModel, model: object, output_path: str | Path | None,
                 overwrite: bool, debug: bool, **custom_args: object) -> None:
        _build(model, output_path, target)

    return GeneratorDesc(language="commonlang", target=target, description=description,
                         generator=generate)
