"""Generation: ir.Program -> {relative path: text}. Pure: never touches the disk.

One Jinja Environment factory (StrictUndefined, no autoescape, templates next to
their target); the template lays the file out, the target's back end gives the writer
that spells statements and expressions, and post-processes the text.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, replace

from commonlang import __version__
from commonlang.middle import ir

_environments = {}


def environment(target):
    """The Jinja environment of a target's template folder (one per target).
    Jinja is imported here, when a template is first rendered: a command that
    renders none (check, --version, the language server) never loads it."""
    if target.name not in _environments:
        from jinja2 import Environment, FileSystemLoader, StrictUndefined

        env = Environment(loader=FileSystemLoader(str(target.folder)),
                          bytecode_cache=_bytecode_cache(),
                          undefined=StrictUndefined, autoescape=False,
                          keep_trailing_newline=True, trim_blocks=True, lstrip_blocks=True)
        env.filters["native"] = native
        env.filters["docstring"] = docstring
        env.filters["line_comment"] = line_comment
        env.filters["hash_comment"] = hash_comment
        _environments[target.name] = env
    return _environments[target.name]


def _bytecode_cache():
    """Compiled templates kept in the user cache: compiling a target's template costs
    more than generating a program. Jinja checks each entry against the template's
    source, so an edited template is compiled again; without a writable cache folder
    templates are simply compiled every time."""
    from jinja2 import FileSystemBytecodeCache

    from commonlang.resources import cache_root

    folder = cache_root() / "templates"
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError:
        return None
    return FileSystemBytecodeCache(str(folder)) if os.access(folder, os.W_OK) else None


def native(code, depth=0, indent="    ") -> str:
    """Native code from a robot file, re-indented to `depth` levels (already dedented)."""
    if code is None:
        return ""
    text = code.text if hasattr(code, "text") else str(code)
    pad = indent * depth
    return "\n".join((pad + line) if line.strip() else "" for line in text.split("\n"))


def docstring(text, depth=1, width=88, indent="    ") -> str:
    """A Python docstring of robot-file text, wrapped to `width` columns at `depth`
    levels. The text is escaped for its place: a backslash or quote in it can neither
    end the docstring early (three quotes in a <doc> would otherwise run what
    follows as code) nor swallow its closing quotes, and a control character is written as
    its escape."""
    import textwrap

    pad = indent * depth
    # a long word stays whole: cut, it could split an escape or the closing quotes
    lines = textwrap.wrap(f'"""{_docstring_text(str(text))}"""', width=width - len(pad),
                          break_long_words=False) or ['""""""']
    return "\n".join(pad + line for line in lines)


def _docstring_text(text: str) -> str:
    escaped = text.replace("\\", "\\\\").replace('"', '\\"')
    return "".join(ch if ch.isprintable() or ch == " " else ch.encode("unicode_escape")
                   .decode("ascii") for ch in escaped)


def line_comment(text) -> str:
    """Robot-file text for a `//` line comment (C, C++, JavaScript): a backslash at
    its end would splice the next line of code into the comment, so such a comment
    is closed by a second `//`; a line break or control character becomes a space."""
    flat = "".join(ch if ch.isprintable() else " " for ch in str(text)).rstrip()
    return f"{flat} //" if flat.endswith("\\") else flat


def hash_comment(text) -> str:
    """Robot-file text for a `#` comment (Python, MicroPython, shell): a line break
    would end the comment and run the rest as code, a NUL stops Python reading the
    file, so every character that is not printable becomes a space."""
    return "".join(ch if ch.isprintable() else " " for ch in str(text)).rstrip()


def program_name(program) -> str:
    return f"{program.script}{program.config.name}"


def header(program) -> str:
    return (f"generated from {program.source_file} by colc {__version__} for "
            f"({program.kind.name}, {program.config.name}) -- do not edit")


@dataclass(frozen=True)
class GenerateOptions:
    """How a program is written out.

    line_directives (back ends that have them, C++): 'native' puts `#line` directives
    around the native bodies from the robot files, 'all' also before each translated
    statement, 'none' emits none. trace=True makes every metamethod report its call
    on the simulator's trace channel. source_path is the script as #line names it.
    """

    line_directives: str = "native"
    trace: bool = False
    source_path: str = ""


def generate(program, target, options: GenerateOptions = GenerateOptions()) -> dict:
    """Render one program with its target's back end; {relative output path: text}."""
    backend = target.backend_plugin()
    options = replace(options, source_path=options.source_path or program.source_path)
    path = backend.output_path(target, program_name(program), program.kind.extension)
    template = environment(target).get_template(target.template)
    writer = backend.writer(target, program, options)
    text = template.render(p=program, target=target, header=header(program), writer=writer,
                           literal=writer.literal, trace=options.trace, string_const=_string,
                           **backend.template_names(program, writer, options))
    return {path: backend.finish(text, path, program, options)}


def _string(value: str) -> ir.Const:
    """A string constant, for templates that spell one (the script's file name)."""
    return ir.Const("string", value)
