"""Reading avr-gcc's and the linker's stderr into colc diagnostics.

Generated sketches carry `#line N "file"` directives, so gcc already names the
CommonLang script or robot XML file and line; this module only has to parse its text:

    file:line:col: error: message          (also fatal error, warning, note)
    file:line: error: message              (no column)
    file: In function 'void loop()':       (context, kept as a note on what follows)
    In file included from a.h:3:0,         (include chain, kept as notes)
    obj.o: In function `main':             (linker context)
    file:line: undefined reference to `f'  (linker, position from debug info)
    avr-g++: error: message                (the driver itself)

gcc's columns count characters of the *generated* C++ line; when a `#line` directive
maps it onto a file that is not C/C++, the column says nothing about that file's text,
so it is dropped and only the line is kept.
"""

from __future__ import annotations

import re

from commonlang.platform.diagnostics import Diagnostic, Severity

_C_FAMILY = (".ino", ".pde", ".c", ".cc", ".cpp", ".cxx", ".h", ".hh", ".hpp", ".hxx",
             ".inc", ".ipp", ".tpp", ".s", ".S")

_LOCATED = re.compile(
    r"^(?P<file>[^\s:][^:]*):(?P<line>\d+):(?:(?P<col>\d+):)?\s+"
    r"(?:(?P<severity>fatal error|error|warning|note):\s+)?(?P<message>.*)$")
_CONTEXT = re.compile(r"^(?P<file>[^:]+): (?P<what>(?:In|At) [^:].*?):?$")
_INCLUDED = re.compile(r"^\s*(?:In file included|) from (?P<where>.+?)[,:]$")
_LINKER_SECTION = re.compile(r"^(?P<file>[^:]+):\(.*?\): (?P<message>.*)$")
_TOOL = re.compile(r"^(?P<tool>(?:\S*/)?(?:avr-g\+\+|avr-gcc|avr-gcc-ar|collect2|lto-wrapper"
                   r"|lto1|cc1|cc1plus|ld|as|avr-ld|avr-as)): (?:(?P<severity>fatal error"
                   r"|error|warning|note): )?(?P<message>.*)$")

_NOISE = ("compilation terminated.", "lto-wrapper: fatal error:",
          "collect2: error: ld returned")

_SEVERITY = {"fatal error": Severity.ERROR, "error": Severity.ERROR,
             "warning": Severity.WARNING, "note": Severity.NOTE, None: Severity.NOTE}


def _is_c_family(path: str) -> bool:
    return path.endswith(_C_FAMILY)


def _object_file(path: str) -> bool:
    return path.endswith((".o", ".a", ".elf")) or "<artificial>" in path


def parse_gcc_output(text: str) -> list[Diagnostic]:
    """Diagnostics for every message in gcc/ld output, in order, without repeats."""
    diagnostics: list[Diagnostic] = []
    # gcc prints "file: In function ..." whenever the function or the file changes, so
    # it is the context of the following messages *in that file* only.
    context: list[tuple[str, str]] = []
    includes: list[str] = []       # the include chain of the next message

    def add(severity, message, file="", line=0, col=0) -> None:
        # A note explains the message before it, so it needs no context of its own.
        notes = tuple(includes)
        if severity is not Severity.NOTE:
            notes += tuple(text for where, text in context if where == file)
        includes.clear()
        message = message.replace("`", "'").strip()
        # gcc's own words, with colc's code for "the C++ compiler said so" (notes
        # explain the message before them and have none, as in rustc)
        code = {Severity.ERROR: "E0802", Severity.WARNING: "W0801"}.get(severity, "")
        diagnostic = Diagnostic(severity, message, file, line, col, notes=notes, code=code)
        if diagnostic not in diagnostics:
            diagnostics.append(diagnostic)

    for raw in text.splitlines():
        line = raw.rstrip()
        if not line.strip() or line.startswith(_NOISE):
            continue
        match = _INCLUDED.match(line)
        if match:
            where = match.group("where")
            # `-include Arduino.h` makes gcc claim every .ino line is included from
            # the command line; that chain is noise.
            if where.startswith("<command-line>"):
                includes.clear()
            else:
                # gcc 5 writes a meaningless column 0 here.
                includes.append(f"in file included from {re.sub(r':0$', '', where)}")
            continue
        match = _CONTEXT.match(line)
        if match:
            context.clear()
            what = match.group("what").replace("`", "'")
            if not _object_file(match.group("file")) and not what.startswith("At "):
                context.append((match.group("file"), what[0].lower() + what[1:]))
            continue
        match = _TOOL.match(line)
        if match:
            # A tool's line without a severity word is how ld reports its errors.
            severity = _SEVERITY[match.group("severity") or "error"]
            tool = match.group("tool").rsplit("/", 1)[-1]
            add(severity, f"{tool}: {match.group('message')}")
            continue
        match = _LOCATED.match(line)
        if match:
            file = match.group("file")
            message = match.group("message")
            severity = _SEVERITY[match.group("severity")]
            if match.group("severity") is None and "undefined reference" in message:
                severity = Severity.ERROR
            col = int(match.group("col") or 0) if _is_c_family(file) else 0
            add(severity, message, file, int(match.group("line")), col)
            continue
        match = _LINKER_SECTION.match(line)
        if match:
            message = match.group("message")
            severity = Severity.ERROR if "undefined reference" in message \
                or "multiple definition" in message else Severity.NOTE
            file = "" if _object_file(match.group("file")) else match.group("file")
            add(severity, message, file)
            continue
        # Anything else (a tool's free text) is kept rather than lost.
        add(Severity.NOTE, line.strip())
    return diagnostics


_NO_LIBC = re.compile(r"avr/\S+\.h: No such file|cannot find -l[cm]\b|cannot find crt")


def failure_diagnostics(text: str, what: str) -> list[Diagnostic]:
    """The diagnostics of a failed tool run; never empty, so a failure is never silent."""
    diagnostics = parse_gcc_output(text)
    if not any(d.severity is Severity.ERROR for d in diagnostics):
        diagnostics.insert(0, Diagnostic(Severity.ERROR, f"{what} failed", code="E0802"))
    if _NO_LIBC.search(text):
        diagnostics.append(Diagnostic(
            Severity.NOTE, "the AVR C library is missing: install the Debian package "
                           "avr-libc (apt-get install avr-libc)"))
    return diagnostics
