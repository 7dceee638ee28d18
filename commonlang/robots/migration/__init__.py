"""`colc migrate`: robot files of the original CommonLang, converted to today's format.

migrate() reads every input (original.py), converts the batch together (convert.py:
a configuration's secrets become parameters of its kind, so a kind and its
configurations migrate in one run), renders today's files (document.py), and checks
them before anyone writes them: each must pass schema/robot.xsd and load as colc
loads robot files, and no secret value may be left in any of them. It returns the
files and a report; only the CLI writes, through emit.write_files (all or nothing).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path

from commonlang.diagnostics import CompileError, Diagnostic, Reporter
from commonlang.robots.migration.convert import Converter, Report
from commonlang.robots.migration.document import configuration_text, kind_text
from commonlang.robots.migration.original import SourceLines, looks_original, migrate_command, read

__all__ = ["Migration", "looks_original", "migrate", "migrate_command"]


@dataclass
class Migration:
    files: dict[Path, str]  # everything to write
    reports: list[Report]   # one per input
    diagnostics: list[Diagnostic]   # warnings (errors raise)
    kept: list[Path]        # originals that are kept as NAME.xml.orig


def migrate(paths: Iterable[str | Path], output_dir: str | Path, kind_name: str | None = None,
            target: str | None = None, pairs: Mapping[str, str] | None = None) -> Migration:
    """Convert original robot files; raises CompileError with every problem found.
    `pairs` maps a configuration to its kind (the target pairs of scripts)."""
    from commonlang.targets import available

    reporter = Reporter()
    olds, sources, data = [], {}, {}
    stems: dict[str, Path] = {}     # robot name -> the input that is it
    for path in map(Path, paths):
        try:
            raw = path.read_bytes()
        except OSError as exc:
            reporter.error(f"cannot read robot file: {exc.strerror}", str(path), code="E0003")
            continue
        name = path.name.split(".", 1)[0]
        if name in stems:
            reporter.error(f"two inputs are both robot '{name}' ({stems[name]} and {path}): "
                           "their migrated files would be the same", str(path), code="E1001")
            continue
        stems[name] = path
        data[path] = raw
        sources[path] = SourceLines(raw.decode("utf-8", errors="replace"))
        old = read(path, raw, reporter)
        if old is not None:
            olds.append(old)
    if reporter.errors:
        raise CompileError(reporter.diagnostics)
    converter = Converter(olds, sources, reporter, kind_name, target, pairs)
    kinds, configurations = converter.run()
    reporter.raise_if_errors()
    out = Path(output_dir)
    files, rendered = {}, []
    for work in kinds.values():
        path = out / f"{work.new.name}.xml"
        work.report.output = path
        files[path] = kind_text(work.new)
        rendered.append((path, work.old.path, work.old.line))
        if work.new.target not in available():
            reporter.warning(
                f"robot kind '{work.new.name}' is for target '{work.new.target}', which is "
                "not installed: the migrated files are written, but colc build cannot use "
                "them until it is", str(work.old.path), work.old.line,
                notes=["the Raspberry Pi target comes with the Raspberry Pi plug-in"
                       if work.new.target == "python_pi" else
                       f"known targets: {', '.join(available())}"], code="W1001")
    for new, old, report in configurations:
        path = out / f"{new.name}.xml"
        report.output = path
        files[path] = configuration_text(new)
        rendered.append((path, old.path, old.line))
    _check(rendered, files, converter.secrets, reporter)
    reporter.raise_if_errors()
    kept = []
    inputs = {path.resolve(): path for path in data}
    for path in list(files):
        original = inputs.get(path.resolve())
        if original is not None:
            backup = path.with_name(path.name + ".orig")
            if backup.exists():
                reporter.error(f"migrating {original} in place would replace it, and "
                               f"{backup} (where the original is kept) exists already",
                               str(original), notes=["move it away, or write to another "
                                                     "folder with -o"], code="E1002")
                continue
            try:
                # kept byte for byte: write_files writes the text as given, in UTF-8
                files[backup] = data[original].decode("utf-8")
            except UnicodeDecodeError:
                reporter.error(f"migrating {original} in place would replace it, and it is "
                               "not UTF-8, so it cannot be kept beside", str(original),
                               notes=["write to another folder with -o"], code="E1002")
                continue
            kept.append(backup)
    reporter.raise_if_errors()
    return Migration(files, converter.reports, reporter.diagnostics, kept)


def _check(rendered, files, secrets, reporter) -> None:
    """Every migrated file passes the schema and loads; no secret is left in any."""
    from lxml import etree

    from commonlang.robots.files import RobotFileError, _configuration, _kind, _validator

    for path, source, line in rendered:
        text = files[path]
        try:
            root = etree.fromstring(text.encode("utf-8"))
        except etree.XMLSyntaxError as exc:
            reporter.error(f"colc migrate made a malformed {path.name} ({exc.msg}): please "
                           "report this", str(source), line, code="E1003")
            continue
        problems = list(_validator().iter_errors(root.getroottree()))
        for problem in problems:
            reporter.error(f"the migrated {path.name} would not match the schema: "
                           f"{problem.reason}", str(source), line,
                           notes=["please report this with the original file"], code="E1003")
        if problems:
            continue
        try:
            (_kind if root.tag == "robot-kind" else _configuration)(root, path, path.stem)
        except RobotFileError as exc:
            for diagnostic in exc.diagnostics:
                reporter.error(f"the migrated {path.name} would not load: {diagnostic.message}",
                               str(source), line, code="E1003")
    for found, source in secrets:
        if len(found.value) < 3:
            continue            # too short to tell from other text; it was replaced anyway
        for path, text in files.items():
            if found.value in text:
                number = text[:text.index(found.value)].count("\n") + 1
                # no line in the location: the console would print it, secret and all
                reporter.error(f"the secret on line {found.line} ({found.setting}) would "
                               f"still be in {path.name} (line {number}): nothing is written",
                               str(source),
                               notes=["remove the value from the original by hand, then "
                                      "migrate again"], code="E1004")





def report_lines(migration: Migration, check: bool) -> list:
    """The report of a migration as console lines."""
    lines = []
    for report in migration.reports:
        arrow = "would write" if check else "wrote"
        target = f" -> {arrow} {report.output}" if report.output else ""
        lines.append(f"{report.source}{target}")
        if report.title:
            lines.append(f"  {report.title}")
        for item in report.items:
            lines.append(f"  - {item}")
    for backup in migration.kept:
        verb = "would be kept" if check else "kept"
        lines.append(f"original {backup.name[:-5]} {verb} as {backup}")
    return lines

