"""The one flow from a .commonlang file to programs (STYLE.md):

    read -> parse -> check -> resolve robots -> lower (per target pair) -> generate
    -> emit

`compile_file` runs everything but the emit step and returns the programs in
memory; `build` also writes them. Library code raises CompileError; only the CLI
prints.
"""

from __future__ import annotations

import gc
import os
import sys
from contextlib import contextmanager
from dataclasses import dataclass, replace
from pathlib import Path

from commonlang.backends import targets
from commonlang.frontend.checker import check
from commonlang.diagnostics import CompileError, Diagnostic, Reporter, Severity
from commonlang.emit import write_files
from commonlang.backends.generate import generate
from commonlang.middle.lower import lower
from commonlang.robots.parameters import check_defines
from commonlang.frontend.parser import parse
from commonlang.robots.files import search_path
from commonlang.robots.lookup import check_parameter_roles, check_signatures, resolve
from commonlang.robots.names import check_robot_names
from commonlang.frontend.source import read_source


@dataclass
class Output:
    """One generated program."""

    script: str
    kind: str
    config: str
    target: object          # targets.Target
    path: str               # relative to the output folder, e.g. 'ArduinoShieldBot/X/X.ino'
    text: str
    program: object         # the ir.Program it was generated from


@dataclass
class CompileResult:
    outputs: list
    diagnostics: list       # warnings (errors raise)


@contextmanager
def collector_paused():
    """Pause CPython's cyclic GC while compiling.

    A compile builds hundreds of thousands of small objects that all stay alive
    until it ends; every collection would walk them all again, which makes big
    inputs superlinear. Nothing is lost: collection resumes afterwards.
    """
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


@contextmanager
def deep_recursion(limit=20000):
    """Let the recursive stages handle deeply nested expressions (e.g. a sum of a
    few thousand terms); a RecursionError beyond this is reported as an error."""
    previous = sys.getrecursionlimit()
    sys.setrecursionlimit(max(previous, limit))
    try:
        yield
    finally:
        sys.setrecursionlimit(previous)


def target_choices(program) -> list:
    """How to name each target pair with --target: its configuration, or
    Script/Configuration when several scripts target that configuration."""
    pairs = [(s.name, p.config) for s in program.scripts for p in s.targets]
    configs = [config for _, config in pairs]
    return sorted({config if configs.count(config) == 1 else f"{script}/{config}"
                   for script, config in pairs})


def _target_names(script, pair):
    """The names that select a target pair with --target."""
    return (pair.kind, pair.config, script.name, f"{script.name}/{pair.config}")


def _sorted(diagnostics):
    return sorted(diagnostics, key=lambda d: (d.file, d.line, d.col))


def compile_file(path, *args, **kwargs) -> "CompileResult":
    """Compile one file in memory; raises CompileError with every diagnostic.

    `only`, when given, keeps the target pairs it names: a configuration, a kind, a
    script, or `Script/Configuration`; `target_name` keeps those whose kind uses that target (e.g. 'arduino');
    `trace` instruments every metamethod to report its calls (for the simulator);
    `defines` maps build parameter names to their -D values.
    """
    with collector_paused(), deep_recursion():
        try:
            return _compile_file(path, *args, **kwargs)
        except RecursionError as exc:
            line, col = _deepest_position(exc.__traceback__)
            raise CompileError([Diagnostic(
                Severity.ERROR, "expressions or statements are nested too deeply to compile",
                str(path), line, col,
                notes=["split the expression with local variables, or long else-if chains "
                       "into methods"])]) from None


def _deepest_position(traceback) -> tuple:
    """(line, col) of the innermost piece of the file a stage was working on when
    the stack ran out: a syntax node, or the parser's position; (0, 0) if none.

    The limits the checker and parser enforce (brackets, loops, expression depth)
    keep ordinary input away from this; it is the safety net for the shapes they
    do not measure, such as thousands of `else if` in a row."""
    from commonlang.frontend.syntax import Node

    frames = []
    while traceback is not None:
        frames.append(traceback.tb_frame)
        traceback = traceback.tb_next
    for frame in reversed(frames):
        for value in frame.f_locals.values():
            if isinstance(value, Node) and getattr(value, "line", 0):
                return value.line, value.col
            position = getattr(value, "_tx_position", None)
            parser = getattr(getattr(value, "_tx_parser", None), "pos_to_linecol", None)
            if isinstance(position, int) and parser is not None:
                return parser(position)
            # the parser of this file (robot files are read by lxml, not recursively)
            if hasattr(value, "pos_to_linecol") and isinstance(getattr(value, "position",
                                                                        None), int):
                return value.pos_to_linecol(value.position)
    return 0, 0


@dataclass
class FrontEnd:
    """A parsed and checked file with its robots: what every later stage starts from."""

    program: object         # syntax.Program (annotated by the checker)
    checked: object         # checker.CheckedProgram
    robots: dict            # (kind, config) -> robots.Robot, for pairs that resolved
    folders: list           # where robot files were looked up
    reporter: Reporter      # every diagnostic so far


def check_source(source, config_paths=(), console=None, environ=None) -> FrontEnd:
    """Parse, check and resolve the robots of a file's text (which may be unsaved
    editor text: robot files are looked up next to `source.path`).

    A syntax error raises CompileError; every other problem is in `.reporter`.
    """
    reporter = Reporter()
    program = parse(source, reporter)
    checked = check(program, reporter)
    folders = search_path(source.path, config_paths, environ)
    robots = resolve(program, folders, reporter, targets.available(), console)
    check_robot_names(robots, reporter)
    check_signatures(program, robots, reporter)
    check_parameter_roles(program, robots, reporter)
    return FrontEnd(program, checked, robots, folders, reporter)


def _compile_file(path, config_paths=(), strict=False, console=None,
                  line_directives="native", only=None, target_name=None,
                  trace=False, defines=None) -> CompileResult:
    source = read_source(str(path), "CommonLang file")
    front = check_source(source, config_paths, console)
    program, checked, robots, reporter = front.program, front.checked, front.robots, \
        front.reporter
    defines = dict(defines or {})
    check_defines(defines, robots, reporter, program.file)
    if reporter.errors:
        raise CompileError(_sorted(reporter.diagnostics))
    outputs, seen = [], {}
    display_name = os.path.basename(str(path))
    for checked_script in checked.scripts:
        script = checked_script.script
        for pair in script.targets:
            if only is not None and only not in _target_names(script, pair):
                continue
            robot = robots[(pair.kind, pair.config)]
            if target_name is not None and robot.kind.target != target_name:
                continue
            target = targets.load(robot.kind.target)
            ir_program = lower(checked, checked_script, robot, target, reporter, display_name,
                               defines)
            for rel, text in generate(ir_program, target, line_directives, trace).items():
                rel = f"{robot.kind.name}/{rel}"
                if rel in seen:
                    reporter.error(f"target pair ({pair.kind}, {pair.config}) of script "
                                   f"'{script.name}' would overwrite '{rel}', already "
                                   f"generated for {seen[rel]}", program.file, pair.line,
                                   pair.col)
                    continue
                seen[rel] = f"script '{script.name}'"
                outputs.append(Output(script.name, pair.kind, pair.config, target, rel, text,
                                      ir_program))
    if only is not None and not outputs and not reporter.errors:
        reporter.error(f"no target pair names '{only}' (targets: "
                       f"{', '.join(target_choices(program))})", program.file)
    diagnostics = reporter.diagnostics
    if strict:
        diagnostics = [replace(d, severity=Severity.ERROR,
                               message=d.message + " [--strict]")
                       if d.severity is Severity.WARNING else d for d in diagnostics]
    if any(d.severity is Severity.ERROR for d in diagnostics):
        raise CompileError(_sorted(diagnostics))
    return CompileResult(outputs, _sorted(diagnostics))


def build(path, output_dir="build", **options) -> CompileResult:
    """Compile and write every program under output_dir (all or nothing)."""
    result = compile_file(path, **options)
    write_outputs(result, output_dir)
    return result


def write_outputs(result: CompileResult, output_dir="build"):
    """The emit step: write a compile's programs under output_dir (all or nothing)."""
    out = Path(output_dir)
    if out.exists() and not out.is_dir():
        raise CompileError([Diagnostic(Severity.ERROR,
                                       f"output folder '{out}' exists and is not a folder",
                                       str(out))])
    files = {out / o.path: o.text for o in result.outputs}
    executable = {out / o.path for o in result.outputs if o.target.executable}
    write_files(files, executable)
