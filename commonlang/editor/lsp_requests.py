"""The language server's requests: hover, definition, references, rename,
signature help, code actions, semantic tokens, folding, formatting, completion and
the outline, each turned from the plain answers of language_features.py,
editing.py, quick_fixes.py, semantic.py, structure.py and the formatter into LSP.

Every handler asks the server for a View (language_server.py): the analysis to
answer from and how its places map to the text the editor shows now.
"""

from __future__ import annotations

import os

from lsprotocol import types
from pygls.exceptions import JsonRpcInvalidParams
from pygls.uris import from_fs_path

from commonlang.editor import editing, quick_fixes, semantic, structure
from commonlang.editor import language_features as features
from commonlang.editor.lsp_support import client_range, guarded, read_lines
from commonlang.frontend.formatter import FormatError, format_text

_COMPLETION_KIND = {"metamethod": types.CompletionItemKind.Function,
                    "method": types.CompletionItemKind.Method,
                    "variable": types.CompletionItemKind.Variable,
                    "keyword": types.CompletionItemKind.Keyword,
                    "type": types.CompletionItemKind.TypeParameter,
                    "literal": types.CompletionItemKind.Constant}

def _location(file, line, col, length, lines, codec):
    return types.Location(uri=from_fs_path(os.path.abspath(file)),
                          range=client_range(lines, codec, line, col, length))


def _occurrence(server, params, fresh=False):
    """(View, Occurrence) under a request's position, or None."""
    view = server.index_for(params.text_document.uri, params.position, fresh)
    if view is None:
        return None
    occ = view.index.occurrence_at(view.line, view.col)
    if occ is None or not view.still_there(occ):
        return None
    return view, occ


def register(server) -> None:
    """Register every request handler on `server`."""
    @server.feature(types.TEXT_DOCUMENT_HOVER)
    @guarded(None)
    def hover(params: types.HoverParams):
        found = _occurrence(server, params)
        if found is None:
            return None
        view, occ = found
        text = features.hover(view.index, view.analysis, view.line, view.col)
        if text is None:
            return None
        return types.Hover(
            contents=types.MarkupContent(kind=types.MarkupKind.Markdown, value=text),
            range=view.range(occ.line, occ.col, occ.length))

    @server.feature(types.TEXT_DOCUMENT_DEFINITION)
    @guarded(None)
    def definition(params: types.DefinitionParams):
        found = _occurrence(server, params)
        if found is None:
            return None
        view, _ = found
        out = []
        for loc in features.definition(view.index, view.analysis, view.line, view.col):
            if os.path.abspath(loc.file) == os.path.abspath(view.analysis.path):
                where = view.range(loc.line, loc.col, loc.length)
                if where is not None:
                    out.append(types.Location(uri=params.text_document.uri, range=where))
            else:
                out.append(_location(loc.file, loc.line, loc.col, loc.length,
                                     read_lines(loc.file), server.workspace.position_codec))
        return out or None

    @server.feature(types.TEXT_DOCUMENT_REFERENCES)
    @guarded(None)
    def references(params: types.ReferenceParams):
        found = _occurrence(server, params)
        if found is None:
            return None
        view, occ = found
        include = params.context.include_declaration if params.context else True
        out = []
        for other in editing.references(view.index, occ, include):
            where = view.range(other.line, other.col, other.length)
            if where is not None:
                out.append(types.Location(uri=params.text_document.uri, range=where))
        return out or None

    @server.feature(types.TEXT_DOCUMENT_PREPARE_RENAME)
    @guarded(None)
    def prepare_rename(params: types.PrepareRenameParams):
        found = _occurrence(server, params)
        if found is None or not editing.renamable(found[1]):
            return None
        view, occ = found
        return view.range(occ.line, occ.col, occ.length)

    @server.feature(types.TEXT_DOCUMENT_RENAME)
    def rename(params: types.RenameParams):
        # not guarded: a name that cannot be used is an error the editor shows
        found = _occurrence(server, params, fresh=True)
        if found is None or not editing.renamable(found[1]):
            return None
        view, occ = found
        problem = editing.rename_problem(occ, params.new_name, view.index)
        if problem:
            raise JsonRpcInvalidParams(problem)
        edits = []
        for other in editing.references(view.index, occ, True):
            where = view.range(other.line, other.col, other.length)
            if where is not None:
                edits.append(types.TextEdit(range=where, new_text=params.new_name))
        return types.WorkspaceEdit(changes={params.text_document.uri: edits})

    @server.feature(types.TEXT_DOCUMENT_SIGNATURE_HELP, types.SignatureHelpOptions(
        trigger_characters=["(", ","], retrigger_characters=[","]))
    @guarded(None)
    def signature_help(params: types.SignatureHelpParams):
        document = server.workspace.get_text_document(params.text_document.uri)
        lines = document.source.split("\n")
        pos = document.position_codec.position_from_client_units(lines, params.position)
        view = server.completion_index(params.text_document.uri, params.position)
        help_ = features.signature_help(view.index if view else None,
                                        view.analysis if view else None, lines,
                                        pos.line + 1, pos.character + 1)
        if help_ is None:
            return None
        signatures = [types.SignatureInformation(
            label=sig.label,
            documentation=types.MarkupContent(kind=types.MarkupKind.Markdown,
                                              value=sig.documentation)
            if sig.documentation else None,
            parameters=[types.ParameterInformation(label=p) for p in sig.parameters])
            for sig in help_.signatures]
        return types.SignatureHelp(signatures=signatures, active_signature=0,
                                   active_parameter=help_.active_parameter)

    @server.feature(types.TEXT_DOCUMENT_CODE_ACTION, types.CodeActionOptions(
        code_action_kinds=[types.CodeActionKind.QuickFix]))
    @guarded(None)
    def code_action(params: types.CodeActionParams):
        uri = params.text_document.uri
        server.flush(uri)
        state = server.documents.get(uri)
        if state is None or state.analysis is None:
            return None
        document = server.workspace.get_text_document(uri)
        lines = document.source.split("\n")
        codec = document.position_codec
        first = codec.position_from_client_units(lines, params.range.start)
        last = codec.position_from_client_units(lines, params.range.end)
        out = []
        for fix in quick_fixes.fixes(state.analysis, (first.line + 1, first.character + 1),
                                     (last.line + 1, last.character + 1)):
            edits = [types.TextEdit(range=types.Range(
                start=codec.position_to_client_units(lines, types.Position(e.line - 1, e.col - 1)),
                end=codec.position_to_client_units(lines, types.Position(e.end_line - 1,
                                                                          e.end_col - 1))),
                new_text=e.text) for e in fix.edits]
            diagnostic = server._lsp_diagnostic(fix.diagnostic, lines, codec)
            out.append(types.CodeAction(title=fix.title, kind=types.CodeActionKind.QuickFix,
                                        diagnostics=[diagnostic], is_preferred=fix.preferred,
                                        edit=types.WorkspaceEdit(changes={uri: edits})))
        return out or None

    @server.feature(types.TEXT_DOCUMENT_SEMANTIC_TOKENS_FULL, types.SemanticTokensLegend(
        token_types=list(semantic.TOKEN_TYPES), token_modifiers=list(semantic.MODIFIERS)))
    @guarded(None)
    def semantic_tokens(params: types.SemanticTokensParams):
        view = server.index_for(params.text_document.uri, types.Position(line=0, character=0))
        if view is None:
            return types.SemanticTokens(data=[])
        places = []
        for token in semantic.tokens(view.index):
            where = view.range(token.line, token.col, token.length)
            if where is not None and where.start.line == where.end.line:
                places.append((where.start.line, where.start.character,
                               where.end.character - where.start.character,
                               token.type, token.modifiers))
        return types.SemanticTokens(data=semantic.encode(places))

    @server.feature(types.TEXT_DOCUMENT_FOLDING_RANGE)
    @guarded(None)
    def folding(params: types.FoldingRangeParams):
        document = server.workspace.get_text_document(params.text_document.uri)
        return [types.FoldingRange(start_line=r.start - 1, end_line=r.end - 1,
                                   kind=types.FoldingRangeKind.Comment if r.comment else None)
                for r in structure.folding_ranges(document.source)]

    @server.feature(types.TEXT_DOCUMENT_FORMATTING)
    @guarded(None)
    def formatting(params: types.DocumentFormattingParams):
        document = server.workspace.get_text_document(params.text_document.uri)
        indent = " " * params.options.tab_size if params.options.insert_spaces else "\t"
        try:
            formatted = format_text(document.source, indent=indent)
        except FormatError:
            return None          # a text that does not parse is left as it is
        if formatted == document.source:
            return []
        lines = document.source.split("\n")
        end = document.position_codec.position_to_client_units(
            lines, types.Position(len(lines) - 1, len(lines[-1])))
        return [types.TextEdit(range=types.Range(start=types.Position(0, 0), end=end),
                               new_text=formatted)]

    @server.feature(types.TEXT_DOCUMENT_COMPLETION, types.CompletionOptions(
        trigger_characters=["(", ","]))
    @guarded(types.CompletionList(is_incomplete=False, items=[]))
    def completion(params: types.CompletionParams):
        view = server.completion_index(params.text_document.uri, params.position)
        document = server.workspace.get_text_document(params.text_document.uri)
        lines = document.source.split("\n")
        codec = document.position_codec
        server_pos = codec.position_from_client_units(lines, params.position)
        line, col = server_pos.line + 1, server_pos.character + 1
        analysis, index = (None, None) if view is None else (view.analysis, view.index)
        where = (view.line, view.col) if view is not None else (line, col)
        items = []
        for item in features.completions(index, analysis, line, col, lines, where):
            lsp_item = types.CompletionItem(label=item.label, kind=_COMPLETION_KIND[item.kind],
                                            detail=item.detail or None,
                                            sort_text=item.sort_text or None)
            if item.documentation:
                lsp_item.documentation = types.MarkupContent(
                    kind=types.MarkupKind.Markdown, value=item.documentation)
            if item.snippet:
                lsp_item.insert_text = item.snippet
                lsp_item.insert_text_format = types.InsertTextFormat.Snippet
            if item.replace_from:
                # the whole declaration typed so far is replaced (and filtered on)
                start = codec.position_to_client_units(
                    lines, types.Position(line - 1, item.replace_from - 1))
                lsp_item.text_edit = types.TextEdit(
                    range=types.Range(start=start, end=params.position),
                    new_text=item.insert)
                lsp_item.filter_text = item.insert
            items.append(lsp_item)
        return types.CompletionList(is_incomplete=False, items=items)

    @server.feature(types.TEXT_DOCUMENT_DOCUMENT_SYMBOL)
    @guarded([])
    def document_symbols(params: types.DocumentSymbolParams):
        view = server.index_for(params.text_document.uri, types.Position(line=0, character=0))
        if view is None:
            return []
        return _outline(structure.outline(view.analysis.program, view.analysis.source), view)



_SYMBOL_KIND = {"script": types.SymbolKind.Class, "global": types.SymbolKind.Variable,
                "method": types.SymbolKind.Method, "collection": types.SymbolKind.Namespace,
                "metamethod": types.SymbolKind.Function}


def _outline(symbols, view):
    out = []
    for sym in symbols:
        whole = view.range(sym.line, sym.col, 1)
        end = view.range(sym.end_line, sym.end_col, 1)
        selection = view.range(sym.name_line, sym.name_col, len(sym.name))
        if whole is None or end is None or selection is None:
            continue
        out.append(types.DocumentSymbol(
            name=sym.name, kind=_SYMBOL_KIND[sym.kind], detail=sym.detail or None,
            range=types.Range(start=whole.start, end=end.end), selection_range=selection,
            children=_outline(sym.children, view)))
    return out
