"""The C++ back end: Arduino sketches today, any C++ target tomorrow.

Besides the writer it owns what only C++ has: `#line` directives that point the
compiler's messages at the robot files' native code (and, for builds colc compiles
itself, at the script's statements), and includes that stay whole.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from commonlang.backends.backend import Backend
from commonlang.backends.cpp import goal_requests
from commonlang.backends.cpp.flash_pool import place_in_tables, shared_literals
from commonlang.backends.cpp.narrow import byte_globals
from commonlang.backends.cpp.printable import printable_parameters
from commonlang.backends.cpp.texts import (
    asked_sizes,
    form_parameters,
    form_tables,
    made_parameters,
    made_texts,
    text_parameters,
)
from commonlang.backends.cpp.writer import CppWriter

if TYPE_CHECKING:
    from commonlang.backends.generate import GenerateOptions
    from commonlang.middle import ir
    from commonlang.robots.model import Import
    from commonlang.targets import Target

# a marker the template's native blocks end with; finish() turns each into a #line
# naming the generated file again, once the final line numbers are known
_RESTORE = "#line __colc_restore__"


def _c_path(path: str) -> str:
    return path.replace("\\", "\\\\").replace('"', '\\"')


class CppBackend(Backend):
    name = "cpp"
    keyword_meaning = "a C++ keyword or a macro without parameters"
    keywords = frozenset([
        "alignas", "alignof", "and", "and_eq", "asm", "auto", "bitand", "bitor", "bool",
        "break", "case", "catch", "char", "char16_t", "char32_t", "class", "compl",
        "const", "constexpr", "const_cast", "continue", "decltype", "default", "delete",
        "do", "double", "dynamic_cast", "else", "enum", "explicit", "export", "extern",
        "false", "float", "for", "friend", "goto", "if", "inline", "int", "long",
        "mutable", "namespace", "new", "noexcept", "not", "not_eq", "nullptr",
        "operator", "or", "or_eq", "private", "protected", "public", "register",
        "reinterpret_cast", "return", "short", "signed", "sizeof", "static",
        "static_assert", "static_cast", "struct", "switch", "template", "this",
        "thread_local", "throw", "true", "try", "typedef", "typeid", "typename",
        "union", "unsigned", "using", "virtual", "void", "volatile", "wchar_t", "while",
        "xor", "xor_eq", "main", "std"
    ])
    # CommonLang ints are 32-bit on every robot (int is 16 bits on an AVR)
    types = {"int": "int32_t", "boolean": "bool", "string": "String", "void": "void"}
    # comments, preprocessor lines (their names come from <import>/<assign>) and
    # string and character literals
    not_code = r'//[^\n]*|/\*.*?\*/|#[^\n]*|"(?:\\.|[^"\\\n])*"|\'(?:\\.|[^\'\\\n])*\''

    def used_import(self, imp: Import, mentioned: set[str]) -> Import | None:
        # an #include cannot be trimmed to some names: kept whole when one of the
        # names it declares for the kind is used, always when it lists none
        if imp.names and not set(imp.names) & mentioned:
            return None
        return imp

    def writer(self, target: Target, program: ir.Program, options: GenerateOptions
               ) -> CppWriter:
        script_line = None
        if options.line_directives == "all":
            source = _c_path(options.source_path)

            def script_line(line) -> str:
                """A #line directive pointing at a statement's line in the script."""
                return f'#line {line} "{source}"'

        # a traced build (colc sim) keeps Strings: the trace records a string's bytes
        # once, where pieces would be formatted again for the trace, and that time
        # would count against the robot in `colc sim --compare`; a parameter that is
        # only printed is then taken by reference (no copy of the String per call)
        printable = printable_parameters(program.metamethods, self.not_code)
        writer = CppWriter(target.types, script_line, options.trace,
                           {} if options.trace else printable, self.not_code,
                           text_parameters(program.metamethods))
        if options.trace:
            writer.by_reference = printable
        writer.narrow = byte_globals(program)
        # (a traced build passes Strings, but its helper reads the forms' tables all the same)
        writer.form_tables = form_tables(program)
        if not options.trace:           # (a traced build passes Strings)
            writer.forms = form_parameters(program)
            writer.as_pieces = made_parameters(program)
            shared = shared_literals(program, writer.texts, writer.printable, set(writer.forms),
                                     [table for _, _, table in writer.form_tables])
            writer.flash_names = {text: f"colcLiteral{number}"
                                  for number, text in enumerate(shared, 1)}
        return writer

    def template_names(self, program, writer, options):
        use_lines = options.line_directives in ("native", "all")

        def native_block(code, depth=0):
            """Native code re-indented, between #line directives naming its XML file."""
            from commonlang.backends.generate import native

            body = native(code, depth)
            if not use_lines:
                return body
            return f'#line {code.line} "{_c_path(code.file)}"\n{body}\n{_RESTORE}'

        # the C text helpers, for metamethods that take C text and helpers that read it
        c_texts = bool(writer.texts) or any("colcText" in (h.code.text or "")
                                            for h in program.helpers)
        sizes = sorted(asked_sizes(program, writer.string_literal) +
                       goal_requests.defines(program, writer.string_literal))
        # (a table's array and its COLC_FORMS_ macro; a text a table holds is named in it)
        tables = writer.form_tables
        flash_texts = [(name, writer.string_literal(text), place_in_tables(text, tables))
                       for text, name in writer.flash_names.items()]
        return {"native_block": native_block, "asked_sizes": sizes, "c_texts": c_texts,
                "flash_texts": flash_texts, "c_forms": bool(tables),
                "form_tables": [(array, macro) for array, macro, _ in tables],
                "made_texts": not options.trace and made_texts(program, writer.texts,
                                                               writer.as_pieces, writer.forms),
                # (a ColcMade only where a call passes one: its COLC_MADE_ is defined)
                "made_pieces": any(name.startswith("COLC_MADE_") for name, _ in sizes)}

    def finish(self, text: str, path: str, program: ir.Program,
               options: GenerateOptions) -> str:
        if options.line_directives not in ("native", "all"):
            return text
        # after a native body, point the compiler back at the generated file itself
        filename = path.rsplit("/", 1)[-1]
        lines = text.split("\n")
        for index, line in enumerate(lines):
            if line == _RESTORE:
                lines[index] = f'#line {index + 2} "{filename}"'
        return "\n".join(lines)
