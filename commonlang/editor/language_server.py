"""The CommonLang language server (pygls 2): `colc lsp`, on stdio.

On every open and change it checks the editor's text — saved or not — like
`colc check` (analysis.py) and publishes every error and warning with its range;
errors inside robot files go to those files and are summed up at the target pair
that names them.

Keeping up with typing: the first change after a pause is checked at once, the
ones that follow it quickly only when the typing pauses (`debounce`), so a burst
of keystrokes costs one more check, of its last version; a check parses and
lowers again only what the edit touched (DocumentAnalyser). Requests are answered
at once from the index of the last version that parsed (document_index.py), its
places moved by the edits made since (edit_log.py); completion, signature help,
rename and code actions run a pending check first, as they must see the text as
it is now. The features themselves are plain functions over the index
(language_features.py, editing.py, quick_fixes.py, semantic.py, structure.py)
and the formatter (frontend/formatter.py); lsp_requests.py turns them into LSP.

A broken document must never stop the server: every handler catches everything at
its boundary; a failure while checking becomes a diagnostic, a failing request gets
an empty answer.
"""

from __future__ import annotations

import asyncio
import logging
import os
from dataclasses import dataclass, field
from pathlib import Path

from lsprotocol import types
from pygls.lsp.server import LanguageServer
from pygls.uris import from_fs_path, to_fs_path

from commonlang import __version__, diagnostic_codes
from commonlang.diagnostics import Severity
from commonlang.editor.analysis import DocumentAnalyser
from commonlang.editor.lsp_support import short_traceback, client_range, guarded, read_lines
from commonlang.editor.document_index import index_document
from commonlang.editor.edit_log import EditLog

log = logging.getLogger(__name__)

_SEVERITY = {Severity.ERROR: types.DiagnosticSeverity.Error,
             Severity.WARNING: types.DiagnosticSeverity.Warning,
             Severity.NOTE: types.DiagnosticSeverity.Information}
SOURCE = "colc"


def _code_description(code):
    """A link to the explanation of `code` (the file `colc explain` prints, which
    the client opens beside the script), or None for a diagnostic without one."""
    try:
        path = diagnostic_codes.explanation(code).path if code else None
    except diagnostic_codes.UnknownCode:
        return None
    return types.CodeDescription(href=from_fs_path(str(path))) if path else None


@dataclass
class DocumentState:
    """What the server knows about one open document."""

    analysis: object = None       # the latest Analysis
    good: object = None           # (Analysis, DocumentIndex or None) of the last version parsed
    foreign: set = field(default_factory=set)   # other files' URIs it published to
    analyser: object = None       # the DocumentAnalyser that keeps its pieces
    pending: object = None        # the timer of a check not run yet (asyncio.TimerHandle)
    checked_version: object = None  # the document version `analysis` is of
    edit_log: EditLog = field(default_factory=EditLog)   # edits since `good`'s text
    retried: object = None        # (version, line) last re-checked without that line
    last_change: float = float("-inf")   # event-loop time of the last didChange


def document_path(document) -> str:
    """The file a document stands for; unsaved 'untitled:' ones live in the cwd."""
    path = to_fs_path(document.uri) if document.uri.startswith("file:") else None
    return path or os.path.join(os.getcwd(), "untitled.commonlang")


class CommonLangServer(LanguageServer):
    """The server object; `create_server` registers its features."""

    def __init__(self, config_paths=(), debounce=None):
        super().__init__("colc", __version__)
        self.config_paths = list(config_paths)
        # seconds of quiet typing before a change is checked: long enough to take a
        # burst of keystrokes as one change, short enough not to be noticed
        if debounce is None:
            debounce = float(os.environ.get("COLC_LSP_DEBOUNCE_MS", "30")) / 1000
        self.debounce = debounce
        self.documents: dict = {}                 # uri -> DocumentState
        # robot file uri -> {document uri: (file, [Diagnostic])}
        self.foreign: dict = {}

    # ----- positions -------------------------------------------------------------

    client_range = staticmethod(client_range)

    # ----- diagnostics -------------------------------------------------------------

    def schedule_check(self, uri):
        """Check the document once the typing pauses; an earlier pending check of
        it is dropped (its version is already stale)."""
        state = self.documents.setdefault(uri, DocumentState())
        if state.pending is not None:
            state.pending.cancel()
        try:
            loop = asyncio.get_running_loop()
        except RuntimeError:       # not under an event loop (direct calls): check now
            self.check_document(uri)
            return
        # the first change after a pause is checked at once; the ones that follow
        # it quickly wait for the typing to pause, and only the last is checked
        now = loop.time()
        quiet = now - state.last_change > 4 * self.debounce
        state.last_change = now
        state.pending = loop.call_later(0 if quiet else self.debounce, self._run_pending, uri)

    def _run_pending(self, uri):
        state = self.documents.get(uri)
        if state is None:
            return
        state.pending = None
        try:
            self.check_document(uri)
        except Exception as exc:  # noqa: BLE001 -- a timer callback: nothing may escape
            log.error("checking %s failed: %s", uri, short_traceback(exc))

    def flush(self, uri):
        """Run the document's pending check now (a request wants the current text)."""
        state = self.documents.get(uri)
        if state is not None and state.pending is not None:
            state.pending.cancel()
            self._run_pending(uri)

    def check_document(self, uri):
        """Analyse the document's current text and publish its diagnostics."""
        document = self.workspace.get_text_document(uri)
        state = self.documents.setdefault(uri, DocumentState())
        if state.pending is not None:
            state.pending.cancel()
            state.pending = None
        path = document_path(document)
        lines = document.source.split("\n")
        if state.analyser is None or state.analyser.path != str(path):
            state.analyser = DocumentAnalyser(path, self.config_paths)
        state.checked_version = document.version
        try:
            analysis = state.analyser.analyse(document.source)
        except RecursionError:
            state.analysis = None
            state.analyser = None       # its pieces may be half moved
            self._publish(uri, document, [self._internal(
                lines, document, "this file nests too deeply for colc to check it "
                                 "(expression or block nesting)")])
            return
        except Exception as exc:  # noqa: BLE001 -- a compiler bug must not stop the editor
            log.error("checking %s failed: %s", uri, short_traceback(exc))
            state.analysis = None
            state.analyser = None
            self._publish(uri, document, [self._internal(
                lines, document, f"colc could not check this file (internal error: "
                                 f"{type(exc).__name__}: {exc})")])
            return
        state.analysis = analysis
        if analysis.parsed:
            state.good = (analysis, None)     # indexed when a request needs it
            state.edit_log.mark()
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
                                source=SOURCE, code=diag.code or None,
                                code_description=_code_description(diag.code))

    def _summaries(self, others, state, lines, codec):
        """One diagnostic in the script per broken robot file, at the pair naming it."""
        out = []
        index = self.good_index(state) if state.good and state.good[0] is state.analysis \
            else None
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
                lines = read_lines(file)
                merged += [self._lsp_diagnostic(d, lines, self.workspace.position_codec)
                           for d in diags]
            self.text_document_publish_diagnostics(types.PublishDiagnosticsParams(
                uri=foreign_uri, diagnostics=_unique_diagnostics(merged)))
        state.foreign = now

    def forget(self, uri):
        state = self.documents.pop(uri, None)
        if state is not None and state.pending is not None:
            state.pending.cancel()
        self.text_document_publish_diagnostics(types.PublishDiagnosticsParams(
            uri=uri, diagnostics=[]))
        if state is not None:
            state.good = None
            self._publish_foreign(uri, state, {})

    # ----- requests ----------------------------------------------------------------

    @staticmethod
    def good_index(state):
        """The DocumentIndex of `state.good`, built on first use."""
        analysis, index = state.good
        if index is None:
            index = index_document(analysis.program, analysis.source)
            state.good = (analysis, index)
        return index

    def index_for(self, uri, position, fresh=False):
        """A View for a request at `position` (client units of the current text).

        The answer comes from the last version that parsed, its places moved by the
        edits since (edit_log.py), so a request during a burst of typing is answered
        at once. With `fresh` (completion, rename: they must see the current text) a
        pending check runs first, and a text that does not parse is tried once more
        without the line of its syntax error. None when no version parsed yet, or
        the place is inside what was edited since."""
        state = self.documents.get(uri)
        if state is None:
            return None
        if fresh:
            self.flush(uri)
        document = self.workspace.get_text_document(uri)
        lines = document.source.split("\n")
        if fresh and state.analysis is not None and not state.analysis.parsed:
            first = state.analysis.diagnostics[0] if state.analysis.diagnostics else None
            if first is not None and first.line:
                self._retry_without(uri, state, document, lines, first.line - 1)
        if state.good is None:
            return None
        analysis, index = state.good[0], self.good_index(state)
        log = state.edit_log if state.edit_log.edits or not state.edit_log.known else None
        at = (position.line, position.character)
        if log is not None:
            at = log.back(at)
            if at is None:
                return None
        codec = document.position_codec
        old_lines = analysis.source.text.split("\n")
        server_pos = codec.position_from_client_units(old_lines, types.Position(*at))
        return View(analysis, index, server_pos.line + 1, server_pos.character + 1, lines,
                    codec, old_lines, log)

    def _retry_without(self, uri, state, document, lines, row):
        """Analyse the text with line `row` blanked; when that parses it becomes the
        version requests are answered from (once per document version)."""
        if state.retried == (document.version, row) or not 0 <= row < len(lines):
            return False
        state.retried = (document.version, row)
        without = list(lines)
        without[row] = ""
        if state.analyser is None:
            state.analyser = DocumentAnalyser(document_path(document), self.config_paths)
        try:
            retry = state.analyser.analyse("\n".join(without))
        except Exception as exc:  # noqa: BLE001 -- only a help for requests
            log.error("re-checking %s failed: %s", uri, short_traceback(exc))
            state.analyser = None
            return False
        if not retry.parsed:
            return False
        state.good = (retry, None)
        state.edit_log.mark()
        return True

    def completion_index(self, uri, position):
        """Like index_for, but a text that does not parse is tried without the line
        being typed, so completion sees the scopes of what is there now."""
        self.flush(uri)
        state = self.documents.get(uri)
        if state is not None and state.analysis is not None and not state.analysis.parsed:
            document = self.workspace.get_text_document(uri)
            self._retry_without(uri, state, document, document.source.split("\n"),
                                position.line)
        return self.index_for(uri, position, fresh=True)


@dataclass
class View:
    """What a request is answered from: an analysis, its index, the request's place
    in it (1-based line and column in characters), and how to show its places in
    the current text (`log` is None when the analysis is of the current text)."""

    analysis: object
    index: object
    line: int
    col: int
    lines: list             # the current text
    codec: object
    old_lines: list         # the analysed text
    log: object = None

    def range(self, line, col, length):
        """The current client range of a 1-based place of the analysed text, or None."""
        found = CommonLangServer.client_range(self.old_lines, self.codec, line, col, length)
        if self.log is None:
            return found
        start = self.log.forward((found.start.line, found.start.character))
        end = self.log.forward((found.end.line, found.end.character))
        if start is None or end is None:
            return None
        return types.Range(start=types.Position(*start), end=types.Position(*end))

    def still_there(self, occ) -> bool:
        """Whether the current text still has the occurrence's name at its place."""
        where = self.range(occ.line, occ.col, occ.length)
        if where is None or where.start.line != where.end.line \
                or not 0 <= where.start.line < len(self.lines):
            return False
        text = self.lines[where.start.line]
        start = self.codec.position_from_client_units(self.lines, where.start).character
        return text[start:start + occ.length] == occ.name


def _unique_diagnostics(diagnostics):
    seen, out = set(), []
    for d in diagnostics:
        key = (d.range.start.line, d.range.start.character, d.message)
        if key not in seen:
            seen.add(key)
            out.append(d)
    return out


def create_server(config_paths=(), debounce=None) -> CommonLangServer:
    """A server with every feature registered (started by `serve`, or by tests):
    the document's life cycle here, the requests in lsp_requests.py."""
    from commonlang.editor import lsp_requests   # it builds on this module's classes

    server = CommonLangServer(config_paths, debounce)

    @server.feature(types.TEXT_DOCUMENT_DID_OPEN)
    @guarded(None)
    def did_open(params: types.DidOpenTextDocumentParams):
        server.check_document(params.text_document.uri)

    @server.feature(types.TEXT_DOCUMENT_DID_CHANGE)
    @guarded(None)
    def did_change(params: types.DidChangeTextDocumentParams):
        uri = params.text_document.uri
        server.documents.setdefault(uri, DocumentState()).edit_log.record(
            params.content_changes)
        server.schedule_check(uri)

    @server.feature(types.TEXT_DOCUMENT_DID_SAVE)
    @guarded(None)
    def did_save(params: types.DidSaveTextDocumentParams):
        server.check_document(params.text_document.uri)

    @server.feature(types.TEXT_DOCUMENT_DID_CLOSE)
    @guarded(None)
    def did_close(params: types.DidCloseTextDocumentParams):
        server.forget(params.text_document.uri)

    @server.feature(types.WORKSPACE_DID_CHANGE_WATCHED_FILES)
    @guarded(None)
    def watched_files_changed(params: types.DidChangeWatchedFilesParams):
        # a robot file changed: every open script may now check differently
        for uri, state in list(server.documents.items()):
            if state.analyser is not None:
                state.analyser.forget()
            server.schedule_check(uri)

    lsp_requests.register(server)
    return server


def serve(config_paths=()):
    """Run the server on stdin/stdout until the client says exit."""
    import sys

    stdin, stdout = sys.stdin.buffer, sys.stdout.buffer
    # stdout is the protocol channel: anything printed by mistake goes to stderr
    sys.stdout = sys.stderr
    logging.basicConfig(level=logging.WARNING, stream=sys.stderr,
                        format="colc lsp: %(levelname)s: %(message)s")
    create_server(config_paths).start_io(stdin, stdout)
