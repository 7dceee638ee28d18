"""What the language server answers, as plain data: hover text, completion items,
definition locations. language_server.py only turns these into LSP messages.

Hover on a metamethod shows its declared signature, the `<doc>` of each robot kind
the script targets, and which of the script's target pairs implement it (a call is
left out of, or evaluates to a default on, the others:
docs/language.md#missing-metamethods). A metamethod
the script calls but has not declared yet is looked up in the robot libraries
(robot_library.py): hover shows the declaration to add, go-to-definition its robot
files, and completion inside metamethodscollection offers every declaration the
libraries implement.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from commonlang.editor import call_context, robot_library
from commonlang.editor.document_index import DocumentIndex, Variable
from commonlang.editor.vocabulary import vocabulary
from commonlang.frontend import syntax as s
from commonlang.middle.lower import DEFAULT_TEXT

if TYPE_CHECKING:
    from commonlang.editor.analysis import Analysis


@dataclass(frozen=True)
class Location:
    """A place in some file: 1-based line and column, length in characters."""

    file: str
    line: int
    col: int
    length: int = 0


@dataclass(frozen=True)
class CompletionItem:
    label: str
    kind: str                 # 'metamethod', 'method', 'variable', 'keyword', 'type', 'literal'
    detail: str = ""
    documentation: str = ""   # markdown
    snippet: str = ""         # insert text with ${n:...} placeholders, when not the label
    insert: str = ""          # plain text that replaces the line from `replace_from`
    replace_from: int = 0     # 1-based column on the cursor's line (0: the client's word)
    sort_text: str = ""


def _code(text) -> str:
    return f"```commonlang\n{text}\n```"


def declared_signature(decl: s.MetamethodDecl | s.Method) -> str:
    """`meta void MoveForward(int time)` / `int twice(int n)` as written."""
    params = ", ".join(f"{p.type} {p.name}" for p in decl.params)
    if isinstance(decl, s.MetamethodDecl):
        return f"meta {decl.return_type} {decl.name}({params})"
    return f"{decl.return_type} {decl.name}({params})"


def _pairs_for(program, script):
    """The target pairs that matter at a place: its script's, or every script's."""
    scripts = [script] if script is not None else program.scripts
    pairs = []
    for sc in scripts:
        for pair in sc.targets:
            if (pair.kind, pair.config) not in pairs:
                pairs.append((pair.kind, pair.config))
    return pairs


def metamethod_hover(meta: s.MetamethodDecl, script: s.Script | None, analysis: Analysis
                     ) -> str:
    """Markdown for a metamethod: signature, docs per robot kind, who implements it."""
    parts = [_code(declared_signature(meta))]
    pairs = _pairs_for(analysis.program, script)
    docs, implemented, missing, unknown, seen_kinds = [], [], [], [], set()
    for kind, config in pairs:
        robot = analysis.robots.get((kind, config))
        if robot is None:
            unknown.append(f"({kind}, {config})")
            continue
        impl = robot.kind.metamethods.get(meta.name)
        if impl is None:
            missing.append(f"({kind}, {config})")
            continue
        implemented.append(f"({kind}, {config})")
        if kind not in seen_kinds:
            seen_kinds.add(kind)
            docs.append(f"**{kind}**: {impl.doc}" if impl.doc else f"**{kind}**: (no doc)")
    if docs:
        parts.append("\n\n".join(docs))
    who = []
    if implemented:
        who.append(f"Implemented by {', '.join(implemented)}.")
    if missing:
        if meta.return_type == s.VOID:
            effect = "a call is left out there"
        else:
            effect = f"a call evaluates to {DEFAULT_TEXT[meta.return_type]} there"
        who.append(f"Not implemented by {', '.join(missing)}: {effect}.")
    if unknown:
        who.append(f"Robot files not found or invalid for {', '.join(unknown)}.")
    if not pairs:
        who.append("No script of this file targets a robot yet.")
    parts.append("  \n".join(who))
    return "\n\n".join(parts)


def _variable_hover(variable) -> str:
    where = {"global": f"global variable of script {variable.script.name}",
             "parameter": f"parameter of {variable.method.name if variable.method else '?'}",
             "local": f"local variable of {variable.method.name if variable.method else '?'}"}
    return _code(f"{variable.type} {variable.name}") + f"\n\n{where[variable.role]}"


def _pair_hover(occ, analysis) -> str:
    pair = occ.target
    robot = analysis.robots.get((pair.kind, pair.config))
    if robot is None:
        return f"robot {'kind' if occ.kind == 'robot-kind' else 'configuration'} " \
               f"**{occ.name}**: its file was not found or is invalid"
    if occ.kind == "robot-kind":
        kind = robot.kind
        return f"robot kind **{kind.name}** (target `{kind.target}`)\n\n{kind.doc}\n\n" \
               f"`{kind.file}`"
    config = robot.config
    return f"robot configuration **{config.name}** of {config.kind}\n\n{config.doc}\n\n" \
           f"`{config.file}`"


def library_hover(name: str, analysis: Analysis) -> str:
    """Markdown for a metamethod the script has not declared: what the robot
    libraries implement under that name, and the declaration to add."""
    offered = robot_library.offers(analysis).get(name)
    if not offered:
        return f"**{name}** is not declared in metamethodscollection, and no robot " \
               "library implements it."
    parts = []
    for _, group in robot_library.signatures(offered).items():
        parts.append(_code(group[0].impl.declaration))
        parts.append(robot_library.documentation(group))
    parts.append("Not declared in metamethodscollection yet: add the declaration above "
                 "to call it.")
    return "\n\n".join(parts)


def hover(index: DocumentIndex, analysis: Analysis, line: int, col: int) -> str | None:
    """Markdown for the name at (line, col), or None."""
    occ = index.occurrence_at(line, col)
    if occ is not None and occ.kind == "metamethod" and occ.target is None:
        return library_hover(occ.name, analysis)
    if occ is None or occ.target is None:
        return None
    target = occ.target
    if isinstance(target, s.MetamethodDecl):
        return metamethod_hover(target, occ.script, analysis)
    if isinstance(target, s.Method):
        return _code(declared_signature(target)) + \
            f"\n\nmethod of script {occ.script.name if occ.script else '?'}"
    if occ.kind == "variable":
        return _variable_hover(occ.target)
    if occ.kind in ("robot-kind", "robot-configuration"):
        return _pair_hover(occ, analysis)
    if isinstance(target, s.Script):
        targets = ", ".join(f"({p.kind}, {p.config})" for p in target.targets)
        return f"script **{occ.name}**, targets {targets}"
    return None


def definition(index: DocumentIndex, analysis: Analysis, line: int, col: int
               ) -> list[Location]:
    """Where the name at (line, col) is declared. A metamethod is declared in
    metamethodscollection and implemented in robot kind files: all are returned."""
    occ = index.occurrence_at(line, col)
    if occ is not None and occ.kind == "metamethod" and occ.target is None:
        # not declared yet: the robot files that implement it
        return [Location(o.impl.file, o.impl.line, 1)
                for o in robot_library.offers(analysis).get(occ.name, [])]
    if occ is None or occ.target is None:
        return []
    path = analysis.path
    target = occ.target
    if isinstance(target, Variable):
        return [Location(path, target.line, target.col, len(target.name))]
    if isinstance(target, s.Method):
        return [Location(path, target.line, target.name_col, len(target.name))]
    if isinstance(target, s.MetamethodDecl):
        found = [Location(path, target.line, target.name_col, len(target.name))]
        for kind, config in _pairs_for(analysis.program, occ.script):
            robot = analysis.robots.get((kind, config))
            impl = robot.kind.metamethods.get(target.name) if robot else None
            if impl is not None:
                where = Location(impl.file, impl.line, 1)
                if where not in found:
                    found.append(where)
        return found
    if isinstance(target, s.TargetPair):
        robot = analysis.robots.get((target.kind, target.config))
        if robot is None:
            return []
        item = robot.kind if occ.kind == "robot-kind" else robot.config
        return [Location(item.file, getattr(item, "line", 1) or 1, 1)]
    return []


def _call_snippet(decl) -> str:
    args = ", ".join(f"${{{i}:{p.name}}}" for i, p in enumerate(decl.params, 1))
    return f"{decl.name}({args})"


def declaration_completions(analysis: Analysis | None, lines: Sequence[str], line: int,
                            col: int) -> list[CompletionItem]:
    """Inside metamethodscollection: a `meta ...;` declaration for every metamethod
    the robot libraries implement and the text does not declare yet; those of the
    robots the script targets first."""
    declared = robot_library.declared_names(lines)
    start = robot_library.declaration_start(lines, line, col)
    targeted = {robot.kind.name for robot in analysis.robots.values()} if analysis else set()
    items = []
    for name, offered in sorted(robot_library.offers(analysis).items()):
        if name in declared:
            continue
        for _, group in robot_library.signatures(offered).items():
            impl = group[0].impl
            kinds = ", ".join(o.kind for o in group)
            first = "0" if any(o.kind in targeted for o in group) else "1"
            items.append(CompletionItem(
                impl.declaration, "metamethod", f"implemented by {kinds}",
                _code(impl.declaration) + "\n\n" + robot_library.documentation(group),
                insert=impl.declaration, replace_from=start, sort_text=f"{first}{name}"))
    return items


def _callables(index, script):
    """(declaration, kind) of every metamethod and method of `script`."""
    out = [(meta, "metamethod") for meta in index.metamethods.values()]
    out += [(method, "method") for method in index.methods_of(script)]
    return out


def _params_of(index, analysis, script, name):
    """The parameter types of the method or metamethod `name` (the robot
    libraries' when it is not declared yet), or None."""
    for decl, _ in _callables(index, script) if index is not None else ():
        if decl.name == name:
            return [p.type for p in decl.params]
    offered = robot_library.offers(analysis).get(name) if analysis is not None else None
    if offered:
        return [t for t, _ in offered[0].impl.params]
    return None


def completions(index: DocumentIndex | None, analysis: Analysis | None, line: int, col: int,
                lines: Sequence[str] | None = None, where: tuple[int, int] | None = None
                ) -> list[CompletionItem]:
    """What may be typed at (line, col) of the current `lines`; `where` is the same
    place in the analysed text (it differs while the text does not parse).

    Outside any script: the top-level blocks. In a script, between members: the
    types a global or method starts with. Inside metamethodscollection: `meta` and
    the declarations the robot libraries offer. In a method body, at the start of a
    statement: the statement keywords, types, variables in scope, and every method
    and metamethod; inside an expression: variables, literals and the methods and
    metamethods that return a value — of the type the place needs, when it is known
    (an argument, a condition, the right side of an assignment, a return)."""
    where = where or (line, col)
    v = vocabulary()
    if lines is not None and robot_library.in_collection(lines, line, col):
        return declaration_completions(analysis, lines, line, col) + [
            CompletionItem("meta", "keyword")] + [CompletionItem(w, "type") for w in v.types]
    depth = call_context.brace_depth(lines or [], line, col)
    if depth == 0:
        return [CompletionItem(w, "keyword") for w in ("script", "metamethodscollection")]
    script = index.script_at(*where) if index is not None else None
    method = index.method_at(*where) if index is not None else None
    if depth == 1 or method is None or index is None or analysis is None:
        return [CompletionItem(w, "type") for w in v.types]
    before = call_context.text_before(lines or [], line, col)
    visible = index.variables_at(*where)
    types_of = {variable.name: variable.type for variable in visible}
    place = call_context.place_in_body(
        before, types_of.get, lambda name: _params_of(index, analysis, script, name),
        method.return_type)
    if place.kind == "name":
        return []
    statement = place.kind == "statement"
    wanted = place.expected
    items = []
    for decl, kind in _callables(index, script):
        returns = decl.return_type
        if not statement and (returns == s.VOID or (wanted and returns != wanted)):
            continue
        documentation = metamethod_hover(decl, script, analysis) if kind == "metamethod" else ""
        items.append(CompletionItem(decl.name, kind, declared_signature(decl), documentation,
                                    _call_snippet(decl)))
    for variable in visible:
        if wanted and variable.type != wanted:
            continue
        items.append(CompletionItem(variable.name, "variable",
                                    f"{variable.type} {variable.name} ({variable.role})"))
    if statement:
        for word in ("if", "else", "while", "for", "return"):
            items.append(CompletionItem(word, "keyword"))
        for word in v.variable_types:
            items.append(CompletionItem(word, "type"))
    elif wanted in (None, s.BOOLEAN):
        for word in v.booleans:
            items.append(CompletionItem(word, "literal", "boolean"))
    return items


@dataclass(frozen=True)
class Signature:
    label: str              # e.g. `void MoveForward(int time)`
    parameters: tuple[str, ...]     # the label of each parameter, e.g. `int time`
    documentation: str = ""


@dataclass(frozen=True)
class SignatureHelp:
    signatures: tuple[Signature, ...]
    active_parameter: int


def signature_help(index: DocumentIndex | None, analysis: Analysis | None, lines: Sequence[str],
                   line: int, col: int) -> SignatureHelp | None:
    """The signature of the call whose argument list the cursor is in, or None."""
    call = call_context.open_call(call_context.text_before(lines, line, col))
    if call is None:
        return None
    script = index.script_at(line, col) if index is not None else None
    for decl, kind in _callables(index, script) if index is not None else ():
        if decl.name == call.name:
            params = tuple(f"{p.type} {p.name}" for p in decl.params)
            doc = metamethod_hover(decl, script, analysis) \
                if kind == "metamethod" and analysis is not None else ""
            label = f"{decl.return_type} {decl.name}({', '.join(params)})"
            return SignatureHelp((Signature(label, params, doc),), call.argument)
    offered = robot_library.offers(analysis).get(call.name) if analysis is not None else None
    if not offered:
        return None
    signatures = []
    for named, group in robot_library.signatures(offered).items():
        params = tuple(f"{t} {n}" for t, n in group[0].impl.params)
        signatures.append(Signature(named, params, robot_library.documentation(group) +
                                    "\n\nNot declared in metamethodscollection yet."))
    return SignatureHelp(tuple(signatures), call.argument)
