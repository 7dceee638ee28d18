"""The CommonLang language server (pygls 2): `colc lsp`, on stdio.

On every open and change it checks the editor's text — saved or not — like
`colc check` (analysis.py) and publishes every error and warning with its range;
errors inside robot files go to those files and are summed up at the target pair
that names them. Hover, completion, go-to-definition and the outline come from the
document index of the latest version that parsed (document_index.py,
language_features.py).

A broken document must never stop the server: every handler catches everything at
its boundary; a failure while checking becomes a diagnostic, a failing request gets
an empty answer.
"""

from __future__ import annotations

import functools
import logging
import os
import traceback
from dataclasses import dataclass, field
from pathlib import Path

from lsprotocol import types
from pygls.lsp.server import LanguageServer
from pygls.uris import from_fs_path, to_fs_path

from commonlang import __version__
from commonlang.diagnostics import Severity
from commonlang.editor import language_features as features
from commonlang.editor.analysis import analyse
from commonlang.editor.document_index import index_document

log = logging.getLogger(__name__)

_SEVERITY = {Severity.ERROR: types.DiagnosticSeverity.Error,
             Severity.WARNING: types.DiagnosticSeverity.Warning,
             Severity.NOTE: types.DiagnosticSeverity.Information}
_COMPLETION_KIND = {"metamethod": types.CompletionItemKind.Function,
                    "method": types.CompletionItemKind.Method,
                    "variable": types.CompletionItemKind.Variable,
                    "keyword": types.CompletionItemKind.Keyword,
                    "type": types.CompletionItemKind.TypeParameter,
                    "literal": types.CompletionItemKind.Constant}
SOURCE = "colc"


@dataclass
class DocumentState:
    """What the server knows about one open document."""

    analysis: object = None       # the latest Analysis
    good: object = None           # (Analysis, DocumentIndex) of the latest version that parsed
    foreign: set = field(default_factory=set)   # other files' URIs it published to


def _guarded(default):
    """Catch everything a request handler raises: log it, answer `default`."""
    def wrap(handler):
        @functools.wraps(handler)
        def guarded(*args):
            try:
                return handler(*args)
            except Exception as exc:  # noqa: BLE001 -- the boundary: nothing may reach pygls' loop
                log.error("%s failed: %s", handler.__name__, _short_traceback(exc))
                return default
        return guarded
    return wrap


def _short_traceback(exc, frames=8) -> str:
    """The last few frames only: a RecursionError's full traceback is thousands of
    lines, and stderr is a pipe the client may read slowly."""
    return "".join(traceback.format_exception(exc, limit=-frames)).rstrip()


def document_path(document) -> str:
    """The file a document stands for; unsaved 'untitled:' ones live in the cwd."""
    path = to_fs_path(document.uri) if document.uri.startswith("file:") else None
    return path or os.path.join(os.getcwd(), "untitled.commonlang")


class CommonLangServer(LanguageServer):
    """The server object; `create_server` registers its features."""

    def __init__(self, config_paths=()):
        super().__init__("colc", __version__)
        self.config_paths = list(config_paths)
        self.documents: dict = {}                 # uri -> DocumentState
        # robot file uri -> {document uri: (file, [Diagnostic])}
        self.foreign: dict = {}

    # ----- positions -------------------------------------------------------------

    @staticmethod
    def client_range(lines, codec, line, col, length):
        """LSP range of a 1-based (line, col, length) in characters of `lines`."""
        if line <= 0 or line > max(len(lines), 1):
            first = lines[0] if lines else ""
            start, end = (0, 0), (0, len(first))
        elif col <= 0:
            text = lines[line - 1] if line <= len(lines) else ""
            start, end = (line - 1, 0), (line - 1, len(text.rstrip("\r\n")))
        else:
            start, end = (line - 1, col - 1), (line - 1, col - 1 + max(length, 1))
        return types.Range(
            start=codec.position_to_client_units(lines, types.Position(*start)),
            end=codec.position_to_client_units(lines, types.Position(*end)))

    # ----- diagnostics -------------------------------------------------------------

    def check_document(self, uri):
        """Analyse the document's current text and publish its diagnostics."""
        document = self.workspace.get_text_document(uri)
        state = self.documents.setdefault(uri, DocumentState())
        path = document_path(document)
        lines = document.source.split("\n")
        try:
            analysis = analyse(path, document.source, self.config_paths)
        except RecursionError:
            state.analysis = None
            self._publish(uri, document, [self._internal(
                lines, document, "this file nests too deeply for colc to check it "
                                 "(expression or block nesting)")])
            return
        except Exception as exc:  # noqa: BLE001 -- a compiler bug must not stop the editor
            log.error("checking %s failed: %s", uri, _short_traceback(exc))
            state.analysis = None
            self._publish(uri, document, [self._internal(
                lines, document, f"colc could not check this file (internal error: "
                                 f"{type(exc).__name__}: {exc})")])
            return
        state.analysis = analysis
        if analysis.parsed:
            state.good = (analysis, index_document(analysis.program, analysis.source))
        own, others = [], {}
        for diag in analysis.diagnostics:
            if not diag.file or os.path.abspath(diag.file) == os.path.abspath(path):
                own.append(diag)
            else:
                others.setdefault(diag.file, []).append(diag)
        lsp = [self._lsp_diagnostic(d, lines, document.position_codec) for d in own]
        lsp += self._summaries(others, state, lines, document.position_codec)
        # robot files first: a client that waits for this document's diagnostics
        # has then seen theirs too
        self._publish_foreign(uri, state, others)
        self._publish(uri, document, lsp)

    def _internal(self, lines, document, message):
        return types.Diagnostic(
            range=self.client_range(lines, document.position_codec, 0, 0, 0),
            message=message, severity=types.DiagnosticSeverity.Error, source=SOURCE)

    def _lsp_diagnostic(self, diag, lines, codec):
        message = diag.message + "".join(f"\nnote: {note}" for note in diag.notes)
        return types.Diagnostic(range=self.client_range(lines, codec, diag.line, diag.col,
                                                        diag.length),
                                message=message, severity=_SEVERITY[diag.severity],
                                source=SOURCE)

    def _summaries(self, others, state, lines, codec):
        """One diagnostic in the script per broken robot file, at the pair naming it."""
        out = []
        index = state.good[1] if state.good and state.good[0] is state.analysis else None
        for file, diags in others.items():
            stem = Path(file).stem
            where = (0, 0, 0)
            if index is not None:
                for occ in index.occurrences:
                    if occ.kind in ("robot-kind", "robot-configuration") and occ.name == stem:
                        where = (occ.line, occ.col, occ.length)
                        break
            first = diags[0]
            more = f" (and {len(diags) - 1} more)" if len(diags) > 1 else ""
            out.append(types.Diagnostic(
                range=self.client_range(lines, codec, *where),
                message=f"robot file {file} has {len(diags)} problem"
                        f"{'s' if len(diags) != 1 else ''}: line {first.line}: "
                        f"{first.message}{more}",
                severity=(types.DiagnosticSeverity.Error
                          if any(d.severity is Severity.ERROR for d in diags)
                          else types.DiagnosticSeverity.Warning),
                source=SOURCE))
        return out

    def _publish(self, uri, document, diagnostics):
        self.text_document_publish_diagnostics(types.PublishDiagnosticsParams(
            uri=uri, diagnostics=diagnostics, version=document.version))

    def _publish_foreign(self, uri, state, others):
        """Robot files' own diagnostics, merged over the documents that use them."""
        now = set()
        for file, diags in others.items():
            foreign_uri = from_fs_path(os.path.abspath(file))
            now.add(foreign_uri)
            self.foreign.setdefault(foreign_uri, {})[uri] = (file, diags)
        for gone in state.foreign - now:
            self.foreign.get(gone, {}).pop(uri, None)
        for foreign_uri in now | state.foreign:
            entries = self.foreign.get(foreign_uri, {})
            merged, lines = [], []
            for file, diags in entries.values():
                lines = _read_lines(file)
                merged += [self._lsp_diagnostic(d, lines, self.workspace.position_codec)
                           for d in diags]
            self.text_document_publish_diagnostics(types.PublishDiagnosticsParams(
                uri=foreign_uri, diagnostics=_unique_diagnostics(merged)))
        state.foreign = now

    def forget(self, uri):
        state = self.documents.pop(uri, None)
        self.text_document_publish_diagnostics(types.PublishDiagnosticsParams(
            uri=uri, diagnostics=[]))
        if state is not None:
            state.good = None
            self._publish_foreign(uri, state, {})

    # ----- requests ----------------------------------------------------------------

    def index_for(self, uri, position):
        """(analysis, index, line, col, lines, codec) for a request, 1-based columns.

        The index is the current version's when it parsed, else the last version that
        did (positions may be a little stale then; callers check the name)."""
        document = self.workspace.get_text_document(uri)
        lines = document.source.split("\n")
        server_pos = document.position_codec.position_from_client_units(lines, position)
        state = self.documents.get(uri)
        if state is None or state.good is None:
            return None
        analysis, index = state.good
        return analysis, index, server_pos.line + 1, server_pos.character + 1, lines, \
            document.position_codec

    def completion_index(self, uri, position):
        """Like index_for, but a text that does not parse is tried once more without
        the line being typed, so completion sees the scopes of what is there now."""
        found = self.index_for(uri, position)
        state = self.documents.get(uri)
        if state is None or state.analysis is None or state.analysis.parsed:
            return found
        document = self.workspace.get_text_document(uri)
        lines = document.source.split("\n")
        server_pos = document.position_codec.position_from_client_units(lines, position)
        if not 0 <= server_pos.line < len(lines):
            return found
        without = list(lines)
        without[server_pos.line] = ""
        retry = analyse(document_path(document), "\n".join(without), self.config_paths)
        if not retry.parsed:
            return found
        return (retry, index_document(retry.program, retry.source), server_pos.line + 1,
                server_pos.character + 1, lines, document.position_codec)


def _read_lines(path):
    try:
        with open(path, encoding="utf-8", errors="replace") as handle:
            return handle.read().split("\n")
    except OSError:
        return []


def _unique_diagnostics(diagnostics):
    seen, out = set(), []
    for d in diagnostics:
        key = (d.range.start.line, d.range.start.character, d.message)
        if key not in seen:
            seen.add(key)
            out.append(d)
    return out


def _name_matches(lines, occ):
    """True when the current text still has occ's name at occ's place."""
    if not 0 < occ.line <= len(lines):
        return False
    return lines[occ.line - 1][occ.col - 1: occ.col - 1 + occ.length] == occ.name


def _location(file, line, col, length, lines, codec):
    return types.Location(uri=from_fs_path(os.path.abspath(file)),
                          range=CommonLangServer.client_range(lines, codec, line, col, length))


def create_server(config_paths=()) -> CommonLangServer:
    """A server with every feature registered (started by `serve`, or by tests)."""
    server = CommonLangServer(config_paths)

    @server.feature(types.TEXT_DOCUMENT_DID_OPEN)
    @_guarded(None)
    def did_open(params: types.DidOpenTextDocumentParams):
        server.check_document(params.text_document.uri)

    @server.feature(types.TEXT_DOCUMENT_DID_CHANGE)
    @_guarded(None)
    def did_change(params: types.DidChangeTextDocumentParams):
        server.check_document(params.text_document.uri)

    @server.feature(types.TEXT_DOCUMENT_DID_SAVE)
    @_guarded(None)
    def did_save(params: types.DidSaveTextDocumentParams):
        server.check_document(params.text_document.uri)

    @server.feature(types.TEXT_DOCUMENT_DID_CLOSE)
    @_guarded(None)
    def did_close(params: types.DidCloseTextDocumentParams):
        server.forget(params.text_document.uri)

    @server.feature(types.WORKSPACE_DID_CHANGE_WATCHED_FILES)
    @_guarded(None)
    def watched_files_changed(params: types.DidChangeWatchedFilesParams):
        # a robot file changed: every open script may now check differently
        for uri in list(server.documents):
            server.check_document(uri)

    @server.feature(types.TEXT_DOCUMENT_HOVER)
    @_guarded(None)
    def hover(params: types.HoverParams):
        found = server.index_for(params.text_document.uri, params.position)
        if found is None:
            return None
        analysis, index, line, col, lines, codec = found
        occ = index.occurrence_at(line, col)
        if occ is None or not _name_matches(lines, occ):
            return None
        text = features.hover(index, analysis, line, col)
        if text is None:
            return None
        return types.Hover(
            contents=types.MarkupContent(kind=types.MarkupKind.Markdown, value=text),
            range=server.client_range(lines, codec, occ.line, occ.col, occ.length))

    @server.feature(types.TEXT_DOCUMENT_DEFINITION)
    @_guarded(None)
    def definition(params: types.DefinitionParams):
        found = server.index_for(params.text_document.uri, params.position)
        if found is None:
            return None
        analysis, index, line, col, lines, codec = found
        occ = index.occurrence_at(line, col)
        if occ is None or not _name_matches(lines, occ):
            return None
        out = []
        for loc in features.definition(index, analysis, line, col):
            same = os.path.abspath(loc.file) == os.path.abspath(analysis.path)
            file_lines = lines if same else _read_lines(loc.file)
            out.append(_location(loc.file, loc.line, loc.col, loc.length, file_lines,
                                 codec if same else server.workspace.position_codec))
        return out or None

    @server.feature(types.TEXT_DOCUMENT_COMPLETION)
    @_guarded(types.CompletionList(is_incomplete=False, items=[]))
    def completion(params: types.CompletionParams):
        found = server.completion_index(params.text_document.uri, params.position)
        document = server.workspace.get_text_document(params.text_document.uri)
        lines = document.source.split("\n")
        codec = document.position_codec
        server_pos = codec.position_from_client_units(lines, params.position)
        line, col = server_pos.line + 1, server_pos.character + 1
        analysis, index = (None, None) if found is None else found[:2]
        items = []
        for item in features.completions(index, analysis, line, col, lines):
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
    @_guarded([])
    def document_symbols(params: types.DocumentSymbolParams):
        found = server.index_for(params.text_document.uri, types.Position(line=0, character=0))
        if found is None:
            return []
        analysis, _, _, _, lines, codec = found
        return _outline(analysis.program, lines, codec)

    return server


def _outline(program, lines, codec):
    def symbol(name, kind, line, col, end=None, children=None):
        selection = CommonLangServer.client_range(lines, codec, line, col, len(name))
        whole = selection
        if end is not None:
            whole = types.Range(start=selection.start, end=CommonLangServer.client_range(
                lines, codec, end[0], end[1], 1).end)
        return types.DocumentSymbol(name=name, kind=kind, range=whole,
                                    selection_range=selection, children=children or [])

    out = []
    for script in program.scripts:
        children = [symbol(g.name, types.SymbolKind.Variable, g.line, g.name_col or g.col)
                    for g in script.globals]
        children += [symbol(m.name, types.SymbolKind.Method, m.line, m.name_col or m.col,
                            (m.body.end_line, m.body.end_col)) for m in script.methods]
        out.append(symbol(script.name, types.SymbolKind.Class, script.line,
                          script.name_col or script.col, children=children))
    for meta in program.metamethods:
        out.append(symbol(meta.name, types.SymbolKind.Function, meta.line,
                          meta.name_col or meta.col))
    return out


def serve(config_paths=()):
    """Run the server on stdin/stdout until the client says exit."""
    import sys

    stdin, stdout = sys.stdin.buffer, sys.stdout.buffer
    # stdout is the protocol channel: anything printed by mistake goes to stderr
    sys.stdout = sys.stderr
    logging.basicConfig(level=logging.WARNING, stream=sys.stderr,
                        format="colc lsp: %(levelname)s: %(message)s")
    create_server(config_paths).start_io(stdin, stdout)
