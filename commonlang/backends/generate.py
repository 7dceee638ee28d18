"""Generation: ir.Program -> {relative path: text}. Pure: never touches the disk.

One Jinja Environment factory (StrictUndefined, no autoescape, templates next to
their target); the template lays the file out, the language writer
(cpp_code.py / python_code.py) spells statements and expressions.
"""

from __future__ import annotations

from jinja2 import Environment, FileSystemLoader, StrictUndefined

from commonlang import __version__
from commonlang.middle import ir
from commonlang.backends.cpp.writer import CppWriter
from commonlang.backends.cpp.writer import literal as cpp_literal
from commonlang.backends.python.writer import PythonWriter
from commonlang.backends.python.writer import literal as python_literal

_environments = {}


def environment(target) -> Environment:
    """The Jinja environment of a target's template folder (one per target)."""
    if target.name not in _environments:
        env = Environment(loader=FileSystemLoader(str(target.folder)),
                          undefined=StrictUndefined, autoescape=False,
                          keep_trailing_newline=True, trim_blocks=True, lstrip_blocks=True)
        env.filters["native"] = native
        env.filters["docstring"] = docstring
        _environments[target.name] = env
    return _environments[target.name]


def native(code, depth=0, indent="    ") -> str:
    """Native code from a robot file, re-indented to `depth` levels (already dedented)."""
    if code is None:
        return ""
    text = code.text if hasattr(code, "text") else str(code)
    pad = indent * depth
    return "\n".join((pad + line) if line.strip() else "" for line in text.split("\n"))


def docstring(text, depth=1, width=88, indent="    ") -> str:
    """A Python docstring, wrapped to `width` columns at `depth` levels."""
    import textwrap

    pad = indent * depth
    lines = textwrap.wrap(f'"""{text}"""', width=width - len(pad)) or ['""""""']
    return "\n".join(pad + line for line in lines)


def program_name(program) -> str:
    return f"{program.script}{program.config.name}"


def header(program) -> str:
    return (f"generated from {program.source_file} by colc {__version__} for "
            f"({program.kind.name}, {program.config.name}) -- do not edit")


def generate(program, target, line_directives="native", trace=False) -> dict:
    """Render one program; returns {relative output path: file text}.

    line_directives (C++ only): 'native' puts `#line` directives around the native
    bodies from the robot files, 'all' also before each translated statement,
    'none' emits none. trace=True makes every metamethod report its call
    (`@meta Name args` on Serial / stdout) for the simulator's call trace.
    """
    name = program_name(program)
    path = target.output_path(name, program.kind.extension)
    template = environment(target).get_template(target.template)
    if target.language == "cpp":
        text = _render_cpp(template, program, target, path, line_directives, trace)
    elif target.language == "python":
        text = template.render(p=program, target=target, header=header(program),
                               writer=PythonWriter(trace), literal=python_literal, trace=trace,
                               string_const=_string)
    else:
        raise AssertionError(f"no writer for language {target.language}")
    return {path: text}


_RESTORE = "#line __colc_restore__"


def _render_cpp(template, program, target, path, line_directives, trace):
    use_lines = line_directives in ("native", "all")

    def native_block(code, depth=0):
        """Native code re-indented, between #line directives naming its XML file."""
        body = native(code, depth)
        if not use_lines:
            return body
        return f'#line {code.line} "{_c_path(code.file)}"\n{body}\n{_RESTORE}'

    def script_line(line):
        """A #line directive pointing at a statement's line in the script."""
        return f'#line {line} "{_c_path(program.source_path)}"'

    writer = CppWriter(target.types, script_line if line_directives == "all" else None, trace)
    text = template.render(p=program, target=target, header=header(program), writer=writer,
                           literal=cpp_literal, native_block=native_block, trace=trace,
                           string_const=_string)
    if not use_lines:
        return text
    # After a native body, point the compiler back at the generated file itself.
    filename = path.rsplit("/", 1)[-1]
    lines = text.split("\n")
    for index, line in enumerate(lines):
        if line == _RESTORE:
            lines[index] = f'#line {index + 2} "{filename}"'
    return "\n".join(lines)


def _string(value: str) -> ir.Const:
    """A string constant, for templates that spell one (the script's file name)."""
    return ir.Const("string", value)


def _c_path(path: str) -> str:
    return path.replace("\\", "\\\\").replace('"', '\\"')
