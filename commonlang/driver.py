"""The one flow from a .commonlang file to programs (STYLE.md):

    read -> parse -> check -> resolve robots -> lower (per target pair) -> generate
    -> emit

`compile_file` runs everything but the emit step and returns the programs in
memory; `build` also writes them. Library code raises CompileError; only the CLI
prints.
"""

from __future__ import annotations

import difflib
import gc
import os
import re
import sys
from collections.abc import Callable, Iterable, Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass, field, replace
from pathlib import Path
from types import MappingProxyType
from typing import TYPE_CHECKING

from commonlang import targets
from commonlang.backends.generate import GenerateOptions, generate
from commonlang.backends.toolchain_check import check_natives, check_program
from commonlang.diagnostics import CompileError, Diagnostic, Reporter, Severity
from commonlang.emit import write_files
from commonlang.frontend import syntax
from commonlang.frontend.check_memo import CheckMemo
from commonlang.frontend.checker import CheckedProgram, check
from commonlang.frontend.parser import parse
from commonlang.frontend.source import SourceFile, read_source
from commonlang.middle import ir
from commonlang.middle.lower import lower
from commonlang.middle.lowering_warnings import warnings_despite_errors
from commonlang.robots.files import SearchPath, search_path
from commonlang.robots.lookup import (
    RobotFileUse,
    check_parameter_roles,
    check_signatures,
    resolve,
)
from commonlang.robots.model import Robot
from commonlang.robots.names import check_robot_names
from commonlang.robots.parameters import check_defines
from commonlang.robots.settings import check_settings

if TYPE_CHECKING:       # (the planner is loaded only for a text that may plan)
    from types import TracebackType

    from commonlang.planning.expand import ScriptPlans
    from commonlang.planning.teamscript import TeamPlans


@dataclass(frozen=True)
class CompileOptions:
    """Everything that changes what a compile produces; immutable, so one object can
    be shared by a command, the simulator and the language server.

    config_paths: more folders to look for robot files in (after the script's);
    strict: warnings are errors; only: keep the target pairs it names (a
    configuration, a kind, a script, or Script/Configuration); leave_out: the
    Script/Configuration names of pairs to leave out (the studio's simulation of
    the robots a simulator can run); target_name: keep
    the pairs whose kind uses that target (e.g. 'arduino'); trace: instrument every
    metamethod to report its calls (for the simulator); defines: build parameter
    name -> -D value; line_directives: see backends/generate.GenerateOptions;
    plan_timeout_s: how long each goal may take to plan (None: planning's default,
    commonlang/planning/solve.py).
    """

    config_paths: tuple[str | Path, ...] = ()
    strict: bool = False
    only: str | None = None
    leave_out: frozenset[str] = frozenset()
    target_name: str | None = None
    trace: bool = False
    # a read-only view once made (__post_init__); a caller may pass any mapping
    defines: Mapping[str, str] = field(default_factory=lambda: MappingProxyType({}))
    line_directives: str = "native"
    plan_timeout_s: float | None = None

    def __post_init__(self) -> None:
        # callers may pass a list and a dict; keep them unchangeable
        object.__setattr__(self, "config_paths", tuple(self.config_paths))
        object.__setattr__(self, "defines", MappingProxyType(dict(self.defines)))


@dataclass
class Output:
    """One generated program."""

    script: str
    kind: str
    config: str
    target: targets.Target
    path: str               # relative to the output folder, e.g. 'ArduinoShieldBot/X/X.ino'
    text: str
    program: ir.Program     # what it was generated from


@dataclass
class CompileResult:
    outputs: list[Output]
    diagnostics: list[Diagnostic]       # warnings (errors raise)
    robot_files: list[RobotFileUse] = field(default_factory=list)


@contextmanager
def collector_paused() -> Iterator[None]:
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
def deep_recursion(limit: int = 20000) -> Iterator[None]:
    """Let the recursive stages handle deeply nested expressions (e.g. a sum of a
    few thousand terms); a RecursionError beyond this is reported as an error."""
    previous = sys.getrecursionlimit()
    sys.setrecursionlimit(max(previous, limit))
    try:
        yield
    finally:
        sys.setrecursionlimit(previous)


def target_choices(program: syntax.Program) -> list[str]:
    """How to name each target pair with --target: its configuration, or
    Script/Configuration when several scripts target that configuration."""
    pairs = [(s.name, p.config) for s in program.scripts for p in s.targets]
    configs = [config for _, config in pairs]
    return sorted({config if configs.count(config) == 1 else f"{script}/{config}"
                   for script, config in pairs})


def _target_names(script: syntax.Script, pair: syntax.TargetPair) -> tuple[str, str, str, str]:
    """The names that select a target pair with --target."""
    return (pair.kind, pair.config, script.name, f"{script.name}/{pair.config}")


def _sorted(diagnostics: Iterable[Diagnostic]) -> list[Diagnostic]:
    return sorted(diagnostics, key=lambda d: (d.file, d.line, d.col))


def compile_file(path: str | Path,
                 options: CompileOptions = CompileOptions()) -> CompileResult:
    """Compile one file in memory; raises CompileError with every diagnostic."""
    with collector_paused(), deep_recursion():
        try:
            return _compile_file(path, options)
        except RecursionError as exc:
            line, col = _deepest_position(exc.__traceback__)
            raise CompileError([Diagnostic(
                Severity.ERROR, "expressions or statements are nested too deeply to compile",
                str(path), line, col,
                notes=("split the expression with local variables, or long else-if chains "
                       "into methods",), code="E0112")]) from None


def _deepest_position(traceback: TracebackType | None) -> tuple[int, int]:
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
            if isinstance(value, Node) and value.line:
                return value.line, value.col
            position = getattr(value, "_tx_position", None)
            parser = getattr(getattr(value, "_tx_parser", None), "pos_to_linecol", None)
            if isinstance(position, int) and parser is not None:
                return parser(position)
            # the hand-written parser's next token
            toks, index = getattr(value, "toks", None), getattr(value, "i", None)
            if isinstance(toks, list) and isinstance(index, int) and toks and \
                    hasattr(value, "source"):
                return value.source.position(toks[min(index, len(toks) - 1)]._tx_position)
            # the parser of this file (robot files are read by lxml, not recursively)
            if hasattr(value, "pos_to_linecol") and isinstance(getattr(value, "position",
                                                                        None), int):
                return value.pos_to_linecol(value.position)
    return 0, 0


@dataclass
class FrontEnd:
    """A parsed and checked file with its robots: what every later stage starts from."""

    program: syntax.Program     # annotated by the checker
    checked: CheckedProgram
    robots: dict[tuple[str, str], Robot]    # (kind, config), for pairs that resolved
    folders: SearchPath         # where robot files were looked up
    reporter: Reporter          # every diagnostic so far
    robot_files: list[RobotFileUse] = field(default_factory=list)
    plans: dict[str, ScriptPlans | TeamPlans] = field(default_factory=dict)  # by script


# the words a goal (`achieve`, `observe`) or a world block starts with: a text
# without any has nothing to plan
_MAY_PLAN = re.compile(r"\b(?:achieve|observe|world)\b")


def check_source(source: SourceFile, config_paths: Iterable[str | Path] = (),
                 environ: Mapping[str, str] | None = None,
                 parser: Callable[[SourceFile, Reporter], syntax.Program] = parse,
                 check_memo: CheckMemo | None = None,
                 plan_timeout_s: float | None = None) -> FrontEnd:
    """Parse, check and resolve the robots of a file's text (which may be unsaved
    editor text: robot files are looked up next to `source.path`).

    A syntax error raises CompileError; every other problem is in `.reporter`.
    `parser` is `parse` or one that gives the same tree faster for a text that
    changed a little (the language server's), and `check_memo` what checking its
    unchanged methods gave last time (frontend/check_memo.py); each goal may take
    `plan_timeout_s` seconds to plan (None: planning's default).
    """
    reporter = Reporter()
    program = parser(source, reporter)
    folders = search_path(source.path, config_paths, environ)
    # goals and tasks: planned now, so that the checks see what they become (the
    # planner is loaded only for a text that may hold some)
    plans: dict[str, ScriptPlans | TeamPlans] = {}
    if _MAY_PLAN.search(source.text):
        from commonlang.planning.expand import planned

        timeout = {} if plan_timeout_s is None else {"plan_timeout_s": plan_timeout_s}
        program, plans = planned(program, folders, reporter, **timeout)
    checked = check(program, reporter, check_memo)
    used: list[RobotFileUse] = []
    robots = resolve(program, folders, reporter, targets.available(), used)
    check_robot_names(robots, reporter)
    check_settings(robots, reporter)
    check_signatures(program, robots, reporter)
    check_parameter_roles(program, robots, reporter)
    if reporter.diagnostics:
        from commonlang.robots.hints import with_declaration_hints

        reporter.diagnostics[:] = with_declaration_hints(reporter.diagnostics, robots,
                                                         folders)
    return FrontEnd(program, checked, robots, folders, reporter, used, plans)


def _compile_file(path: str | Path, options: CompileOptions) -> CompileResult:
    source = read_source(str(path), "CommonLang file")
    front = check_source(source, options.config_paths, plan_timeout_s=options.plan_timeout_s)
    program, checked, robots, reporter = front.program, front.checked, front.robots, \
        front.reporter
    only, target_name, defines = options.only, options.target_name, dict(options.defines)
    generating = GenerateOptions(options.line_directives, options.trace)
    check_defines(defines, robots, reporter, program.file)
    if reporter.errors:
        # the methods without errors still say what their robots lack
        reporter.extend(warnings_despite_errors(checked, robots, reporter.diagnostics,
                                                program.file, os.path.basename(str(path))))
        raise CompileError(_sorted(reporter.diagnostics))
    outputs: list[Output] = []
    seen: dict[str, str] = {}          # path -> what it was generated for
    natives_seen: set[tuple[str, int]] = set()  # (file, line) of native code checked
    display_name = os.path.basename(str(path))
    for checked_script in checked.scripts:
        script = checked_script.script
        for pair in script.targets:
            if only is not None and only not in _target_names(script, pair):
                continue
            if f"{script.name}/{pair.config}" in options.leave_out:
                continue
            robot = robots[(pair.kind, pair.config)]
            if target_name is not None and robot.kind.target != target_name:
                continue
            try:
                target = targets.load(robot.kind.target)
            except targets.TargetError as exc:
                reporter.error(f"robot kind '{robot.kind.name}' cannot be built: {exc}",
                               robot.kind.file, code="E0501")
                continue
            ir_program = lower(checked, checked_script, robot, target, reporter, display_name,
                               defines)
            if not check_natives(ir_program, target, reporter, natives_seen):
                continue        # (said at the robot file; its back end would say it again)
            for rel, text in generate(ir_program, target, generating).items():
                rel = f"{robot.kind.name}/{rel}"
                check_program(text, rel, ir_program, target, reporter)
                too_long = _too_long_name(rel)
                if too_long:
                    reporter.error(f"the program of target pair ({pair.kind}, {pair.config}) "
                                   f"would be written to a file or folder name of "
                                   f"{len(too_long.encode())} bytes; at most {_NAME_BYTES} "
                                   f"can be written", program.file, script.line,
                                   script.name_col or script.col, len(script.name),
                                   notes=["the name is made of the script's and the robot "
                                          "configuration's names: shorten one of them",
                                          "file systems take 255 bytes, and colc first writes "
                                          "each file under a longer temporary name beside it"],
                                   code="E0503")
                    continue
                if rel in seen:
                    reporter.error(f"target pair ({pair.kind}, {pair.config}) of script "
                                   f"'{script.name}' would overwrite '{rel}', already "
                                   f"generated for {seen[rel]}", program.file, pair.line,
                                   pair.col, code="E0504")
                    continue
                seen[rel] = f"script '{script.name}'"
                outputs.append(Output(script.name, pair.kind, pair.config, target, rel, text,
                                      ir_program))
    if only is not None and not outputs and not reporter.errors:
        choices = target_choices(program)
        names = {n for sc in program.scripts for p in sc.targets for n in _target_names(sc, p)}
        close = difflib.get_close_matches(only, sorted(names), n=1, cutoff=0.6)
        reporter.error(f"no target pair names '{only}' (targets: {', '.join(choices)})",
                       program.file, notes=[f"did you mean '{close[0]}'?"] if close else (),
                       code="E0502", fields={"name": only, "suggestions": close})
    diagnostics = reporter.diagnostics
    if options.strict:
        diagnostics = [replace(d, severity=Severity.ERROR,
                               message=d.message + " [--strict]")
                       if d.severity is Severity.WARNING else d for d in diagnostics]
    if any(d.severity is Severity.ERROR for d in diagnostics):
        raise CompileError(_sorted(diagnostics))
    return CompileResult(outputs, _sorted(diagnostics), front.robot_files)


# A file or folder name takes at most 255 bytes on the usual file systems; the emit
# step writes each file beside its place under a temporary name 15 bytes longer.
_NAME_BYTES = 240


def _too_long_name(rel: str) -> str | None:
    """The first part of an output path too long to be written, or None."""
    return next((part for part in rel.split("/") if len(part.encode()) > _NAME_BYTES), None)


def build(path: str | Path, output_dir: str | Path = "build",
          options: CompileOptions = CompileOptions()) -> CompileResult:
    """Compile and write every program under output_dir (all or nothing)."""
    result = compile_file(path, options)
    write_outputs(result, output_dir)
    return result


def write_outputs(result: CompileResult, output_dir: str | Path = "build") -> None:
    """The emit step: write a compile's programs under output_dir (all or nothing)."""
    out = Path(output_dir)
    if out.exists() and not out.is_dir():
        raise CompileError([Diagnostic(Severity.ERROR,
                                       f"output folder '{out}' exists and is not a folder",
                                       str(out), code="E0007")])
    files = {out / o.path: o.text for o in result.outputs}
    executable = {out / o.path for o in result.outputs if o.target.executable}
    write_files(files, executable)
