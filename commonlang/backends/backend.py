"""The Backend protocol: everything colc needs to know of a target language.

A back end is registered under the entry-point group `colc.backends`; a target's
target.toml names it (`backend = "cpp"`). Lowering asks it the questions whose
answer depends on the language (which names a native helper defines, whether a
build parameter can still come from the environment at run time, which imported
names to keep); generation asks it for a writer, for what the target's template
may use besides, and to post-process the rendered text. The core never asks which
language it is.

`Backend` below is also the base class the shipped back ends extend; an outside
back end may extend it too or provide the same attributes itself.
"""

from __future__ import annotations

from commonlang.backends.native_names import defined_names_in, identifiers_in


class Backend:
    """Defaults for a back end; a subclass sets the class attributes and `writer`."""

    #: the entry-point name, e.g. 'cpp'
    name = ""
    #: words of the language a user identifier must never be spelt as
    keywords: frozenset = frozenset()
    #: what a name among `keywords` or a target's keyword files is, in a message
    keyword_meaning = "a keyword of the target's language"
    #: CommonLang type -> the language's spelling (a target's [types] may override)
    types: dict = {}
    #: comments and string literals of the language, as a regular expression: the
    #: words inside define and use no names (native_names.py)
    not_code = r"(?!)"
    #: True when the program can read a build parameter from its environment when it
    #: starts (so a required parameter without a -D value is not an error)
    parameters_at_run_time = False

    # ----- what lowering asks ------------------------------------------------------

    def identifiers(self, native_text: str) -> set:
        """Every identifier native code may use or define (a safe over-estimate)."""
        return identifiers_in(native_text, self.not_code)

    def defined_names(self, native_text: str) -> set:
        """The top-level names a helper's native code defines."""
        return defined_names_in(native_text, self.not_code)

    def used_import(self, imp, mentioned: set):
        """The import as the program needs it given the names its native code
        mentions, or None when it is not needed. Default: kept whole."""
        return imp

    def runtime_helpers(self) -> list:
        """Helpers (robots.model.Helper) the language gives every robot of it, such
        as a service layer (docs/runtime.md): emitted, like a robot's own, when
        native code mentions them; a robot's helper of the same name wins."""
        return []

    # ----- what generation asks ----------------------------------------------------

    def writer(self, target, program, options):
        """The language writer for one program (an ir.Program; options:
        generate.GenerateOptions)."""
        raise NotImplementedError

    def template_names(self, program, writer, options) -> dict:
        """Names the target's template may use besides p, target, header, writer,
        literal, trace and string_const."""
        return {}

    def native_problem(self, code, target) -> tuple[int, int, str] | None:
        """(line, column, message) in the robot file of the first place where native
        code (a robots.NativeCode) would not compile for `target`, or None. The
        default checks nothing: a C++ body is checked by avr-gcc (--compile), whose
        errors #line maps back to the robot file."""
        return None

    def program_problem(self, text: str, target) -> tuple[int, str] | None:
        """(line, message) where a generated program would not compile for `target`,
        or None; the default checks nothing."""
        return None

    def finish(self, text: str, path: str, program, options) -> str:
        """The rendered text, post-processed (C++: #line directives resolved)."""
        return text

    def output_path(self, target, program_name: str, extension: str) -> str:
        """Where the program goes, relative to its kind's output folder."""
        return target.output_path(program_name, extension)
