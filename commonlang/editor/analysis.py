"""Checking the text of an editor buffer, which may be unsaved, like `colc check` does.

An editor has the text in memory, so this module hands a `SourceFile` built from
that text to the pipeline's front end (`pipeline.check_source`: parse, check,
resolve the target pairs relative to the document's folder, check signatures) and —
when that found no error — lowers every target pair, which is where the "metamethod
not implemented by robot kind ..." warnings come from. The result keeps the syntax tree and the robots
so hovers, completion and go-to-definition can use them.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field

from commonlang.backends import targets
from commonlang.diagnostics import CompileError
from commonlang.middle.lower import lower
from commonlang.driver import check_source
from commonlang.frontend.source import SourceFile


@dataclass
class Analysis:
    """What colc knows about one version of one document."""

    path: str
    source: SourceFile
    diagnostics: list                     # every error and warning, sorted by position
    program: object = None                # syntax.Program; None when the text does not parse
    checked: object = None                # checker.CheckedProgram
    robots: dict = field(default_factory=dict)   # (kind, config) -> robots.Robot
    folders: list = field(default_factory=list)  # where robot files were looked up

    @property
    def parsed(self) -> bool:
        return self.program is not None


def _sorted(diagnostics):
    return sorted(diagnostics, key=lambda d: (d.file, d.line, d.col))


def source_for(path, text) -> SourceFile:
    """The SourceFile of editor text, with the same newline handling as read_source."""
    return SourceFile(str(path), text.removeprefix("\ufeff").replace("\r\n", "\n"))


def analyse(path, text, config_paths=(), environ=None) -> Analysis:
    """Check `text` as if it were the content of the file `path`.

    Returns every diagnostic `compile_file` would report for that content (without
    --strict and --target); raises only on a bug in the compiler itself.
    """
    source = source_for(path, text)
    try:
        front = check_source(source, config_paths, environ=environ)
    except CompileError as exc:
        return Analysis(str(path), source, _sorted(exc.diagnostics))
    reporter = front.reporter
    if not reporter.errors:
        _lower_all(front.checked, front.robots, reporter, str(path))
    return Analysis(str(path), source, _sorted(reporter.diagnostics), front.program,
                    front.checked, front.robots, front.folders)


def _lower_all(checked, robots, reporter, path):
    """Lower each target pair only for its warnings; the programs are not kept."""
    display_name = os.path.basename(path)
    for checked_script in checked.scripts:
        for pair in checked_script.script.targets:
            robot = robots.get((pair.kind, pair.config))
            if robot is None:
                continue
            try:
                target = targets.load(robot.kind.target)
            except targets.TargetError:
                continue            # a build reports it, at the robot kind
            lower(checked, checked_script, robot, target, reporter, display_name)
