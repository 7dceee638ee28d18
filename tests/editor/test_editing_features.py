"""References, rename, signature help, quick fixes, semantic tokens, folding,
formatting and context-aware completion, through the real `colc lsp` over stdio
(pygls' LanguageClient), and the server keeping up with fast typing."""

from __future__ import annotations

import time
from pathlib import Path
from urllib.parse import unquote, urlparse

import pytest
from lsprotocol import types
from pygls.exceptions import JsonRpcException
from test_language_server import at

SCRIPT = """\
script Demo targets (LegoMindstormsEV3, EV3_1), (ArduinoShieldBot, ShieldBot1) {
    int count = 0;
    int twice(int step) {
        int other = step * 2;
        return other;
    }
    void loop() {
        int count2 = twice(count);
        count = twice(count2);
        MoveForward(count);
        /* a comment
           over lines */
        if (Touching()) {
            MoveForward(twice(1));
        }
    }
}

metamethodscollection {
    meta void MoveForward(int time);
    meta boolean Touching();
}
"""


def where(uri, text, needle, nth=0, offset=0):
    line, character = at(text, needle, nth, offset)
    return {"text_document": types.TextDocumentIdentifier(uri=uri),
            "position": types.Position(line=line, character=character)}


def span(r):
    return (r.start.line, r.start.character, r.end.line, r.end.character)


@pytest.fixture
def doc(lsp, tmp_path):
    uri = (tmp_path / "Demo.commonlang").as_uri()
    lsp.open(uri, SCRIPT)
    yield uri
    lsp.close(uri)


def test_references_of_a_global_method_and_metamethod(lsp, doc):
    refs = lsp.run(lsp.client.text_document_references_async(types.ReferenceParams(
        context=types.ReferenceContext(include_declaration=True),
        **where(doc, SCRIPT, "count = twice"))))
    places = sorted((r.range.start.line, r.range.start.character) for r in refs)
    expected = sorted([at(SCRIPT, "count = 0"), at(SCRIPT, "count);"),
                       at(SCRIPT, "count = twice"), at(SCRIPT, "count);", 1)])
    assert places == expected
    # count2 is another variable: not among them
    refs = lsp.run(lsp.client.text_document_references_async(types.ReferenceParams(
        context=types.ReferenceContext(include_declaration=False),
        **where(doc, SCRIPT, "twice(count)"))))
    assert len(refs) == 3 and all(span(r.range)[3] - span(r.range)[1] == 5 for r in refs)
    refs = lsp.run(lsp.client.text_document_references_async(types.ReferenceParams(
        context=types.ReferenceContext(include_declaration=True),
        **where(doc, SCRIPT, "MoveForward(count)"))))
    assert len(refs) == 3          # two calls and the declaration


def test_rename_a_local_and_refuse_bad_names(lsp, doc):
    edit = lsp.run(lsp.client.text_document_rename_async(types.RenameParams(
        new_name="doubled", **where(doc, SCRIPT, "other = step"))))
    changes = edit.changes[doc]
    assert sorted(span(e.range) for e in changes) == sorted([
        (*at(SCRIPT, "other = step"), at(SCRIPT, "other = step")[0],
         at(SCRIPT, "other = step")[1] + 5),
        (*at(SCRIPT, "other;"), at(SCRIPT, "other;")[0], at(SCRIPT, "other;")[1] + 5)])
    assert all(e.new_text == "doubled" for e in changes)
    for bad in ("Doubled", "int", "2x", "step"):
        with pytest.raises(JsonRpcException):
            lsp.run(lsp.client.text_document_rename_async(types.RenameParams(
                new_name=bad, **where(doc, SCRIPT, "other = step"))))
    # a metamethod keeps its capital letter; loop cannot be renamed
    edit = lsp.run(lsp.client.text_document_rename_async(types.RenameParams(
        new_name="Drive", **where(doc, SCRIPT, "MoveForward(count)"))))
    assert len(edit.changes[doc]) == 3
    assert lsp.run(lsp.client.text_document_prepare_rename_async(types.PrepareRenameParams(
        **where(doc, SCRIPT, "loop")))) is None


def test_signature_help_while_typing_arguments(lsp, tmp_path):
    uri = (tmp_path / "Typing.commonlang").as_uri()
    typing = SCRIPT.replace("MoveForward(count);", "MoveForward(twice(count), ")
    lsp.open(uri, typing)
    got = lsp.run(lsp.client.text_document_signature_help_async(types.SignatureHelpParams(
        **where(uri, typing, "twice(count), ", offset=len("twice(count), ")))))
    assert got.signatures[0].label == "void MoveForward(int time)"
    assert got.active_parameter == 1
    got = lsp.run(lsp.client.text_document_signature_help_async(types.SignatureHelpParams(
        **where(uri, typing, "twice(count), ", offset=len("twice(")))))
    assert got.signatures[0].label == "int twice(int step)" and got.active_parameter == 0
    lsp.close(uri)


def test_signature_help_of_a_metamethod_not_declared_yet(lsp, tmp_path):
    uri = (tmp_path / "Undeclared.commonlang").as_uri()
    text = SCRIPT.replace("MoveForward(count);", "TurnRight(")
    lsp.open(uri, text)
    got = lsp.run(lsp.client.text_document_signature_help_async(types.SignatureHelpParams(
        **where(uri, text, "TurnRight(", offset=len("TurnRight(")))))
    assert "void TurnRight(int degrees)" in [s.label for s in got.signatures]
    lsp.close(uri)


def fixes_at(lsp, uri, text, needle):
    line, character = at(text, needle)
    return lsp.run(lsp.client.text_document_code_action_async(types.CodeActionParams(
        text_document=types.TextDocumentIdentifier(uri=uri),
        range=types.Range(start=types.Position(line=line, character=character),
                          end=types.Position(line=line, character=character)),
        context=types.CodeActionContext(diagnostics=[])))) or []


def apply(text, edits):
    lines = text.split("\n")
    offsets = [0]
    for line in lines:
        offsets.append(offsets[-1] + len(line) + 1)
    for e in sorted(edits, key=lambda e: (e.range.start.line, e.range.start.character),
                    reverse=True):
        start = offsets[e.range.start.line] + e.range.start.character
        end = offsets[e.range.end.line] + e.range.end.character
        text = text[:start] + e.new_text + text[end:]
    return text


def test_quick_fixes_did_you_mean_declare_and_return(lsp, tmp_path):
    uri = (tmp_path / "Fixes.commonlang").as_uri()
    text = SCRIPT.replace("MoveForward(count);", "moveForward(count);\n        TurnRight(90);")
    text = text.replace("        return other;\n", "")
    diagnostics = lsp.open(uri, text)
    assert len([d for d in diagnostics if d.severity.name == "Error"]) == 3
    # each carries its code, and a link to the explanation `colc explain` prints
    errors = sorted((d for d in diagnostics if d.severity.name == "Error"),
                    key=lambda d: d.code)
    assert [d.code for d in errors] == ["E0202", "E0203", "E0314"]
    assert [Path(unquote(urlparse(d.code_description.href).path)).name
            for d in errors] == ["E0202.md", "E0203.md", "E0314.md"]
    assert Path(unquote(urlparse(errors[0].code_description.href).path)).is_file()
    (fix,) = fixes_at(lsp, uri, text, "moveForward")
    assert fix.title == "Change to 'MoveForward'" and fix.is_preferred
    text = apply(text, fix.edit.changes[uri])
    declare = fixes_at(lsp, uri, text, "TurnRight")
    assert declare[0].title.startswith("Declare 'meta void TurnRight(int degrees);'")
    text = apply(text, declare[0].edit.changes[uri])
    assert "    meta void TurnRight(int degrees);\n}" in text
    (ret,) = fixes_at(lsp, uri, text, "}\n    void loop")
    assert ret.title == "Add 'return 0;'"
    text = apply(text, ret.edit.changes[uri])
    assert [d.message for d in lsp.change(uri, text) if d.severity.name == "Error"] == [], text
    lsp.close(uri)


def test_a_special_method_in_another_case_is_fixed_to_its_name(lsp, tmp_path):
    uri = (tmp_path / "Cased.commonlang").as_uri()
    text = SCRIPT.replace("void loop()", "void Loop()")
    assert "void Loop()" in text
    diagnostics = lsp.open(uri, text)
    assert any(d.message.startswith("'Loop' is not 'loop': the robot never calls it")
               for d in diagnostics)
    (fix,) = fixes_at(lsp, uri, text, "Loop()")
    assert fix.title == "Change to 'loop'"
    text = apply(text, fix.edit.changes[uri])
    assert "void loop()" in text
    assert [d.message for d in lsp.change(uri, text) if d.severity.name == "Error"] == []
    lsp.close(uri)


def test_semantic_tokens_tell_variables_parameters_methods_metamethods(lsp, doc):
    got = lsp.run(lsp.client.text_document_semantic_tokens_full_async(
        types.SemanticTokensParams(text_document=types.TextDocumentIdentifier(uri=doc))))
    legend = lsp.initialized.capabilities.semantic_tokens_provider.legend.token_types
    line = character = 0
    found = {}
    data = got.data
    for i in range(0, len(data), 5):
        line += data[i]
        character = data[i + 1] if data[i] else character + data[i + 1]
        found[(line, character)] = legend[data[i + 3]]
    assert found[at(SCRIPT, "step)")] == "parameter"
    assert found[at(SCRIPT, "count = 0")] == "variable"
    assert found[at(SCRIPT, "twice(count)")] == "method"
    assert found[at(SCRIPT, "MoveForward(count)")] == "function"
    assert found[at(SCRIPT, "ArduinoShieldBot")] == "type"


def test_folding_ranges_of_blocks_and_comments(lsp, doc):
    got = lsp.run(lsp.client.text_document_folding_range_async(types.FoldingRangeParams(
        text_document=types.TextDocumentIdentifier(uri=doc))))
    folds = {(f.start_line, f.end_line, f.kind) for f in got}
    loop = at(SCRIPT, "void loop")[0]
    assert (loop, at(SCRIPT, "    }\n}")[0] - 1, None) in folds
    comment = at(SCRIPT, "/* a comment")[0]
    assert (comment, comment + 1, types.FoldingRangeKind.Comment) in folds
    assert (0, at(SCRIPT, "}\n\nmeta")[0] - 1, None) in folds


def test_formatting_keeps_comments_and_is_stable(lsp, tmp_path):
    uri = (tmp_path / "Messy.commonlang").as_uri()
    messy = SCRIPT.replace("    int count = 0;", "  int count=0; // kept").replace(
        "if (Touching()) {", "if(Touching()){")
    lsp.open(uri, messy)
    options = types.FormattingOptions(tab_size=4, insert_spaces=True)
    edits = lsp.run(lsp.client.text_document_formatting_async(
        types.DocumentFormattingParams(text_document=types.TextDocumentIdentifier(uri=uri),
                                       options=options)))
    formatted = apply(messy, edits)
    assert formatted == SCRIPT.replace("    int count = 0;", "    int count = 0; // kept")
    lsp.change(uri, formatted)
    assert not lsp.run(lsp.client.text_document_formatting_async(
        types.DocumentFormattingParams(text_document=types.TextDocumentIdentifier(uri=uri),
                                       options=options)))
    lsp.close(uri)


def completion_labels(lsp, uri, text, needle, offset):
    return {i.label for i in lsp.completion(uri, *at(text, needle, offset=offset))}


def test_completion_knows_where_it_is(lsp, tmp_path):
    uri = (tmp_path / "Context.commonlang").as_uri()
    text = SCRIPT.replace("MoveForward(count);", "MoveForward(c);\n        boolean b = T;")
    lsp.open(uri, text)
    # an int argument: int variables and int methods, no void metamethod, no keyword
    names = completion_labels(lsp, uri, text, "MoveForward(c)", len("MoveForward(c"))
    assert {"count", "count2", "twice"} <= names
    assert not {"MoveForward", "Touching", "if", "loop", "script", "true"} & names
    # a boolean initial value: Touching and true/false, not the ints
    names = completion_labels(lsp, uri, text, "= T;", len("= T"))
    assert {"Touching", "true", "false"} <= names
    assert not {"count", "twice", "MoveForward"} & names
    # between members of the script: what a member starts with
    names = completion_labels(lsp, uri, text, "    void loop", 0)
    assert {"int", "void"} <= names and not {"count", "if", "MoveForward"} & names
    # at the top level
    names = completion_labels(lsp, uri, text, "\n\nmetamethodscollection", 1)
    assert names == {"script", "metamethodscollection"}
    lsp.close(uri)


def test_a_burst_of_typing_is_checked_once_and_requests_stay_quick(lsp, tmp_path):
    """20 keystrokes sent without waiting, then a hover: the server checks the
    last version (the ones in between are dropped) and answers at once."""
    uri = (tmp_path / "Burst.commonlang").as_uri()
    lsp.open(uri, SCRIPT)
    line, character = at(SCRIPT, "        MoveForward(count);")
    typed = "count = count + 1;  "
    version = lsp.versions[uri]
    published = []
    for k, ch in enumerate(typed):
        version += 1
        lsp.client.text_document_did_change(types.DidChangeTextDocumentParams(
            text_document=types.VersionedTextDocumentIdentifier(uri=uri, version=version),
            content_changes=[types.TextDocumentContentChangePartial(
                range=types.Range(start=types.Position(line=line, character=character + k),
                                  end=types.Position(line=line, character=character + k)),
                text=ch)]))
    lsp.versions[uri] = version
    started = time.perf_counter()
    hover = lsp.hover(uri, *at(SCRIPT, "Touching()"))
    assert hover is not None and "Touching" in hover.contents.value
    assert time.perf_counter() - started < 5       # generous: CI machines are slow
    final = lsp._wait_diagnostics(uri, version)
    assert [d.severity.name for d in final if d.severity.name == "Error"] == []
    published.append(lsp.diagnostics[uri].version)
    assert published == [version]
    lsp.close(uri)


def test_warnings_stay_while_other_methods_have_errors(lsp, tmp_path):
    uri = (tmp_path / "Mixed.commonlang").as_uri()
    text = SCRIPT.replace("meta boolean Touching();", "meta boolean Touching();\n"
                          "    meta void LightOn();").replace(
        "        int count2 = twice(count);", "        LightOn();\n        int count2 = twice(count);"
    ).replace("        int other = step * 2;", '        int other = "two";')
    got = lsp.open(uri, text)
    severities = sorted(d.severity.name for d in got)
    assert severities == ["Error", "Warning"], [d.message for d in got]
    warning = next(d for d in got if d.severity.name == "Warning")
    assert warning.range.start.line == at(text, "LightOn();")[0]
    assert "robot kind 'LegoMindstormsEV3'" in warning.message
    lsp.close(uri)
