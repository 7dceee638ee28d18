"""The CommonLang language server (pygls 2): `colc lsp`, on stdio.

On every open and change it checks the editor's text — saved or not — like
`colc check` (analysis.py) and publishes every error and warning with its range;
errors inside robot files go to those files and are summed up at the target pair
that names them.

Keeping up with typing: the messages are read as they arrive and queued
(message_loop.py); a change only records the new text, and the documents that
changed are checked when the queue is empty, each at its newest version, so edits
that arrive during a check cost one more check, not one each. A check parses,
checks and lowers again only the members the edit touched (DocumentAnalyser).
Requests are answered at once from the index of the last version checked that
parsed (document_index.py), its places moved by the edits made since
(edit_log.py), without waiting for a check; only rename and code actions, whose
edits must fit the text as it is now, check a changed document first. The
features themselves are plain functions over the index (language_features.py,
editing.py, quick_fixes.py, semantic.py, structure.py) and the formatter
(frontend/formatter.py); lsp_requests.py turns them into LSP.

A broken document must never stop the server: every handler catches everything at
its boundary; a failure while checking becomes a diagnostic, a failing request gets
an empty answer.
"""

from __future__ import annotations

import gc
import logging
import os
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from lsprotocol import types
from pygls.lsp.server import LanguageServer
from pygls.uris import from_fs_path, to_fs_path
from pygls.workspace import PositionCodec

from commonlang import __version__, diagnostic_codes
from commonlang.diagnostics import Diagnostic, Severity
from commonlang.driver import collector_paused
from commonlang.editor.analysis import Analysis, DocumentAnalyser
from commonlang.editor.document_index import Abandoned, DocumentIndex, index_document
from commonlang.editor.edit_log import EditLog
from commonlang.editor.lsp_support import client_range, guarded, read_lines, short_traceback
from commonlang.editor.message_loop import serve_stdio

if TYPE_CHECKING:
    from pygls.workspace import TextDocument

    from commonlang.editor.document_index import Occurrence

log = logging.getLogger(__name__)

_SEVERITY = {Severity.ERROR: types.DiagnosticSeverity.Error,
             Severity.WARNING: types.DiagnosticSeverity.Warning,
             Severity.NOTE: types.DiagnosticSeverity.Information}
SOURCE = "colc"
_FULL_COLLECTION_EVERY = 64       # checks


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

    analysis: Analysis | None = None    # the latest
    # of the last version parsed, with its index once made
    good: tuple[Analysis, DocumentIndex | None] | None = None
    foreign: set[str] = field(default_factory=set)   # other files' URIs it published to
    analyser: DocumentAnalyser | None = None     # keeps the pieces of its analyses
    dirty: bool = False           # changed since its last check
    checked_version: int | None = None  # the document version `analysis` is of
    edit_log: EditLog = field(default_factory=EditLog)   # edits since `good`'s text
    retried: tuple[int | None, int] | None = None   # (version, line) re-checked without it


def document_path(document: TextDocument) -> str:
    """The file a document stands for; unsaved 'untitled:' ones live in the cwd."""
    path = to_fs_path(document.uri) if document.uri.startswith("file:") else None
    return path or os.path.join(os.getcwd(), "untitled.commonlang")


class CommonLangServer(LanguageServer):
    """The server object; `create_server` registers its features."""

    def __init__(self, config_paths: Iterable[str] = ()) -> None:
        super().__init__("colc", __version__)
        self.config_paths = list(config_paths)
        # True under message_loop, which calls run_idle_checks whenever its queue is
        # empty; else (a direct call, another loop) a change is checked at once
        self.queued_checks = False
        self._checks = 0
        self._vocabulary_read = False
        self.documents: dict[str, DocumentState] = {}     # by uri
        # robot file uri -> {document uri: (file, [Diagnostic])}
        self.foreign: dict[str, dict[str, tuple[str, list[Diagnostic]]]] = {}

    # ----- positions -------------------------------------------------------------

    client_range = staticmethod(client_range)

    # ----- diagnostics -------------------------------------------------------------

    def schedule_check(self, uri: str) -> None:
        """Check the document once no message is waiting (at once outside the
        message loop); later changes before then make it one check."""
        state = self.documents.setdefault(uri, DocumentState())
        state.dirty = True
        if not self.queued_checks:
            self.flush(uri)

    def run_idle_checks(self, still_idle: Callable[[], bool] = lambda: True) -> None:
        """Check every changed document (the queue of messages is empty); then,
        while `still_idle()` says no message came meanwhile, prepare what the next
        request needs, so that it finds it done."""
        for uri in [u for u, state in self.documents.items() if state.dirty]:
            self.flush(uri)
        for uri, state in list(self.documents.items()):
            if not still_idle():
                return
            try:
                self._prepare(uri, state, still_idle)
            except Exception as exc:
                log.error("preparing %s failed: %s", uri, short_traceback(exc))
        if not self._vocabulary_read and self.documents and still_idle():
            # completion's keywords come from the grammar (vocabulary.py), read once
            # with textX: a few hundred ms the first completion need not wait for
            from commonlang.editor.vocabulary import vocabulary

            vocabulary()
            self._vocabulary_read = True

    def _prepare(self, uri, state, still_idle) -> None:
        """What the next request would otherwise do first: a text that does not
        parse tried without the line of its error (completion's scopes), the
        index of the version to answer from."""
        if state.dirty:
            return
        analysis = state.analysis
        if analysis is not None and not analysis.parsed and analysis.diagnostics \
                and analysis.diagnostics[0].line:
            document = self.workspace.get_text_document(uri)
            self._retry_without(uri, state, document, document.source.split("\n"),
                                analysis.diagnostics[0].line - 1)
            if not still_idle():
                return
        if state.good is not None and state.good[1] is None:
            try:
                self.good_index(state, stop=lambda: not still_idle())
            except Abandoned:
                pass        # a message came: it goes first (a request builds it then)

    def flush(self, uri: str) -> None:
        """Check the document now if it changed since its last check."""
        state = self.documents.get(uri)
        if state is None or not state.dirty:
            return
        try:
            self.check_document(uri)
        except Exception as exc:
            state.dirty = False
            log.error("checking %s failed: %s", uri, short_traceback(exc))

    def check_document(self, uri: str) -> None:
        """Analyse the document's current text and publish its diagnostics."""
        document = self.workspace.get_text_document(uri)
        state = self.documents.setdefault(uri, DocumentState())
        state.dirty = False
        path = document_path(document)
        lines = document.source.split("\n")
        if state.analyser is None or state.analyser.path != str(path):
            state.analyser = DocumentAnalyser(path, self.config_paths)
        state.checked_version = document.version
        try:
            with collector_paused():
                analysis = state.analyser.analyse(document.source)
            self._settle_collector()
        except RecursionError:
            state.analysis = None
            state.analyser = None       # its pieces may be half moved
            self._publish(uri, document, [self._internal(
                lines, document, "this file nests too deeply for colc to check it "
                                 "(expression or block nesting)")])
            return
        except Exception as exc:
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
        own: list[Diagnostic] = []
        others: dict[str, list[Diagnostic]] = {}      # by file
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

    def _settle_collector(self) -> None:
        """What a check leaves alive (the document's trees, kept for the next check)
        is moved out of the cyclic collector's sight: otherwise every collection
        walks a 10,000-line document's nodes again, and a check after a few edits
        costs twice what it should. Every so often everything is collected for
        real, so garbage in cycles is not kept for ever."""
        self._checks += 1
        if self._checks % _FULL_COLLECTION_EVERY == 0:
            gc.unfreeze()
            gc.collect()
        gc.freeze()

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

    def _publish(self, uri, document, diagnostics) -> None:
        self.text_document_publish_diagnostics(types.PublishDiagnosticsParams(
            uri=uri, diagnostics=diagnostics, version=document.version))

    def _publish_foreign(self, uri, state, others) -> None:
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

    def forget(self, uri: str) -> None:
        """A closed document: no diagnostics, in it or in the robot files it used."""
        state = self.documents.pop(uri, None)
        self.text_document_publish_diagnostics(types.PublishDiagnosticsParams(
            uri=uri, diagnostics=[]))
        if state is not None:
            state.good = None
            self._publish_foreign(uri, state, {})

    # ----- requests ----------------------------------------------------------------

    @staticmethod
    def good_index(state: DocumentState, stop: Callable[[], bool] | None = None
                   ) -> DocumentIndex:
        """The DocumentIndex of `state.good`, built on first use (given up when
        `stop()` says so: Abandoned)."""
        assert state.good is not None           # asked of a state with a good version
        analysis, index = state.good
        if index is None:
            assert analysis.program is not None     # a good version parsed
            index = index_document(analysis.program, analysis.source, stop)
            state.good = (analysis, index)
        return index

    def index_for(self, uri: str, position: types.Position, fresh: bool = False
                  ) -> View | None:
        """A View for a request at `position` (client units of the current text).

        The answer comes from the last version that parsed, its places moved by the
        edits since (edit_log.py), so a request during a burst of typing is answered
        at once. With `fresh` (rename: its edits must fit the current text) a changed
        document is checked first, and a text that does not parse is tried once more
        without the line of its syntax error. None when no version parsed yet, or
        the place is inside what was edited since."""
        state = self.documents.get(uri)
        if state is None:
            return None
        if fresh or state.good is None:
            self.flush(uri)        # (with nothing checked yet there is nothing to use)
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
            moved = log.back(at)
            if moved is None:
                return None
            at = moved
        codec = document.position_codec
        old_lines = analysis.source.text.split("\n")
        server_pos = codec.position_from_client_units(old_lines, types.Position(*at))
        return View(analysis, index, server_pos.line + 1, server_pos.character + 1, lines,
                    codec, old_lines, log)

    def _retry_without(self, uri, state, document, lines, row) -> bool:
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
        except Exception as exc:
            log.error("re-checking %s failed: %s", uri, short_traceback(exc))
            state.analyser = None
            return False
        if not retry.parsed:
            return False
        state.good = (retry, None)
        state.edit_log.mark()
        return True

    def completion_index(self, uri: str, position: types.Position) -> View | None:
        """Like index_for, without waiting for a check; but when the last check was
        of the current text and it does not parse, that text is tried without the
        line being typed, so completion sees the scopes of what is there now."""
        state = self.documents.get(uri)
        if state is not None and not state.dirty and state.analysis is not None \
                and not state.analysis.parsed:
            document = self.workspace.get_text_document(uri)
            self._retry_without(uri, state, document, document.source.split("\n"),
                                position.line)
        return self.index_for(uri, position)


@dataclass
class View:
    """What a request is answered from: an analysis, its index, the request's place
    in it (1-based line and column in characters), and how to show its places in
    the current text (`log` is None when the analysis is of the current text)."""

    analysis: Analysis
    index: DocumentIndex
    line: int
    col: int
    lines: list[str]        # the current text
    codec: PositionCodec
    old_lines: list[str]    # the analysed text
    log: EditLog | None = None

    def range(self, line: int, col: int, length: int) -> types.Range | None:
        """The current client range of a 1-based place of the analysed text, or None."""
        found = CommonLangServer.client_range(self.old_lines, self.codec, line, col, length)
        if self.log is None:
            return found
        start = self.log.forward((found.start.line, found.start.character))
        end = self.log.forward((found.end.line, found.end.character))
        if start is None or end is None:
            return None
        return types.Range(start=types.Position(*start), end=types.Position(*end))

    def still_there(self, occ: Occurrence) -> bool:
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


def create_server(config_paths: Iterable[str] = ()) -> CommonLangServer:
    """A server with every feature registered (started by `serve`, or by tests):
    the document's life cycle here, the requests in lsp_requests.py."""
    from commonlang.editor import lsp_requests  # it builds on this module's classes

    server = CommonLangServer(config_paths)

    @server.feature(types.TEXT_DOCUMENT_DID_OPEN)
    @guarded(None)
    def did_open(params: types.DidOpenTextDocumentParams) -> None:
        # at once: the requests an editor sends right after opening (outline,
        # semantic tokens) have no earlier version to be answered from
        server.check_document(params.text_document.uri)

    @server.feature(types.TEXT_DOCUMENT_DID_CHANGE)
    @guarded(None)
    def did_change(params: types.DidChangeTextDocumentParams) -> None:
        uri = params.text_document.uri
        server.documents.setdefault(uri, DocumentState()).edit_log.record(
            params.content_changes)
        server.schedule_check(uri)

    @server.feature(types.TEXT_DOCUMENT_DID_SAVE)
    @guarded(None)
    def did_save(params: types.DidSaveTextDocumentParams) -> None:
        server.schedule_check(params.text_document.uri)

    @server.feature(types.TEXT_DOCUMENT_DID_CLOSE)
    @guarded(None)
    def did_close(params: types.DidCloseTextDocumentParams) -> None:
        server.forget(params.text_document.uri)

    @server.feature(types.WORKSPACE_DID_CHANGE_WATCHED_FILES)
    @guarded(None)
    def watched_files_changed(params: types.DidChangeWatchedFilesParams) -> None:
        # a robot file changed: every open script may now check differently
        for uri, state in list(server.documents.items()):
            if state.analyser is not None:
                state.analyser.forget()
            server.schedule_check(uri)

    lsp_requests.register(server)
    return server


def serve(config_paths: Iterable[str] = ()) -> None:
    """Run the server on stdin/stdout until the client says exit."""
    import sys

    stdin, stdout = sys.stdin.buffer, sys.stdout.buffer
    # stdout is the protocol channel: anything printed by mistake goes to stderr
    sys.stdout = sys.stderr
    logging.basicConfig(level=logging.WARNING, stream=sys.stderr,
                        format="colc lsp: %(levelname)s: %(message)s")
    serve_stdio(create_server(config_paths), stdin, stdout)
