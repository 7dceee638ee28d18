"""References and rename: every place a name stands for the same thing.

A variable's occurrences are those the checker resolved to the same declaration
(an inner `int x` hiding an outer one is another variable); a user method's are
its declaration and its calls in its script; a metamethod's are its declaration in
metamethodscollection and every call of it, in every script of the file. Renaming
keeps the naming rule (docs/language.md#naming-rule) and refuses reserved words, names already
declared where the new name would clash, and `loop`/`setup`, which the robot calls
by name. A metamethod's implementations in robot files are not renamed: they are
the robots' (the server's rename says so when they exist).
"""

from __future__ import annotations

import re
from typing import TYPE_CHECKING

from commonlang.editor.vocabulary import vocabulary
from commonlang.frontend import lexicon
from commonlang.frontend.checker import SPECIAL_METHODS

if TYPE_CHECKING:
    from commonlang.editor.document_index import DocumentIndex, Occurrence

_IDENTIFIER = re.compile(lexicon.WORD + r"\Z")
RENAMABLE = ("variable", "method", "metamethod")


def references(index: DocumentIndex, occ: Occurrence, include_declaration: bool = True
               ) -> list[Occurrence]:
    """The occurrences that stand for what `occ` stands for, in text order."""
    if occ.kind == "metamethod":
        same = [o for o in index.occurrences if o.kind == "metamethod" and o.name == occ.name]
    elif occ.kind in ("robot-kind", "robot-configuration"):
        same = [o for o in index.occurrences if o.kind == occ.kind and o.name == occ.name]
    elif occ.target is None:
        same = [occ]
    else:
        same = [o for o in index.occurrences if o.kind == occ.kind and o.target is occ.target]
    if not include_declaration:
        same = [o for o in same if not o.declaration]
    return sorted(same, key=lambda o: (o.line, o.col))


def renamable(occ: Occurrence) -> bool:
    """Whether rename applies to the name: variables, methods and metamethods that
    resolve to a declaration (an unknown name has nothing to keep in step)."""
    if occ.kind not in RENAMABLE:
        return False
    if occ.kind == "method" and occ.name in SPECIAL_METHODS:
        return False
    return occ.target is not None or occ.kind == "metamethod"


def rename_problem(occ: Occurrence, new_name: str, index: DocumentIndex | None = None
                   ) -> str | None:
    """Why `new_name` cannot replace the name of `occ`, or None."""
    if not _IDENTIFIER.match(new_name):
        return f"'{new_name}' is not a name (letters, digits and '_', not first a digit)"
    if new_name in vocabulary().reserved:
        return f"'{new_name}' is a reserved word"
    if occ.kind == "metamethod" and not new_name[0].isupper():
        return "a metamethod's name starts with a capital letter"
    if occ.kind != "metamethod" and not new_name[0].islower():
        return f"a {occ.kind}'s name starts with a lower-case letter"
    if occ.kind == "method" and new_name in SPECIAL_METHODS:
        return f"'{new_name}' is called by the robot ({SPECIAL_METHODS[new_name]})"
    if index is not None:
        clash = _clash(index, occ, new_name)
        if clash:
            return clash
    return None


def _clash(index, occ, new_name):
    if occ.kind == "metamethod":
        if new_name in index.metamethods:
            return f"metamethod '{new_name}' is already declared"
        return None
    script = occ.script
    if occ.kind == "method":
        if any(m.name == new_name for m in index.methods_of(script)):
            return f"method '{new_name}' already exists in script {script.name}"
        return None
    variable = occ.target
    for use in references(index, occ):
        visible = {v.name for v in index.variables_at(use.line, use.col)}
        if new_name in visible - {variable.name}:
            return f"'{new_name}' is already a variable where '{variable.name}' is used"
    same_scope = [v for v in index.variables_at(variable.line, variable.col + len(variable.name))
                  if v.name == new_name]
    if same_scope:
        return f"'{new_name}' is already declared there"
    return None
