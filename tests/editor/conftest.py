"""Fixtures of the editor tests: the TextMate engine VS Code uses (through Node) and a
real `colc lsp` process driven by pygls' language client over stdio."""

from __future__ import annotations

import asyncio
import hashlib
import json
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent


# ----- TextMate tokenising --------------------------------------------------------

def _node_modules() -> Path:
    """vscode-textmate and vscode-oniguruma as pinned in tests/editor/package.json.

    A `node_modules` next to package.json (npm install in tests/editor) is used as is;
    otherwise they are installed once into ~/.cache/colc-tests/, keyed by the
    content of package.json (about a second, from the npm registry)."""
    local = HERE / "node_modules"
    if (local / "vscode-textmate").is_dir() and (local / "vscode-oniguruma").is_dir():
        return local
    manifest = (HERE / "package.json").read_bytes()
    key = hashlib.sha256(manifest).hexdigest()[:16]
    cache = Path.home() / ".cache" / "colc-tests" / f"textmate-{key}"
    if not (cache / "node_modules" / "vscode-textmate").is_dir():
        npm = shutil.which("npm")
        if npm is None:
            pytest.fail("npm is needed to install vscode-textmate for the editor tests")
        cache.parent.mkdir(parents=True, exist_ok=True)
        staging = Path(tempfile.mkdtemp(prefix="textmate-", dir=cache.parent))
        (staging / "package.json").write_bytes(manifest)
        done = subprocess.run([npm, "install", "--no-audit", "--no-fund", "--no-package-lock"],
                              cwd=staging, check=False, capture_output=True, text=True, timeout=300)
        if done.returncode != 0:
            pytest.fail(f"npm install of vscode-textmate failed:\n{done.stderr}")
        try:
            staging.rename(cache)
        except OSError:  # another run installed it meanwhile
            shutil.rmtree(staging, ignore_errors=True)
    return cache / "node_modules"


@pytest.fixture(scope="session")
def node_modules():
    return _node_modules()


@pytest.fixture(scope="session")
def grammar_file(tmp_path_factory):
    """The grammar as `colc editor textmate` writes it (the installed entry point)."""
    from colc_testing import run_colc

    path = tmp_path_factory.mktemp("textmate") / "commonlang.tmLanguage.json"
    done = run_colc("editor", "textmate", "-o", path)
    assert done.returncode == 0, done.stderr
    return path


@pytest.fixture(scope="session")
def tokenize(node_modules, grammar_file):
    """tokenize({name: text}) -> {name: [[(text, scopes), ...] per line]}."""
    def run(documents):
        done = subprocess.run(["node", str(HERE / "tokenize.js"), str(node_modules),
                               str(grammar_file)], input=json.dumps(documents),
                              check=False, capture_output=True, text=True, timeout=60)
        assert done.returncode == 0, done.stderr
        result = json.loads(done.stdout)
        return {name: [[(t["text"], t["scopes"]) for t in line] for line in lines]
                for name, lines in result.items()}
    return run


# ----- the language server ----------------------------------------------------------

class LspSession:
    """A running `colc lsp` and a pygls client, used synchronously from tests."""

    def __init__(self, env, cwd):
        from lsprotocol import types
        from pygls.lsp.client import LanguageClient

        self.types = types
        self.loop = asyncio.new_event_loop()
        self.client = LanguageClient("colc-tests", "1")
        self.diagnostics = {}            # uri -> PublishDiagnosticsParams (latest)
        self.versions = {}

        @self.client.feature(types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS)
        def published(params):
            self.diagnostics[params.uri] = params

        colc = shutil.which("colc")
        if colc is None:
            pytest.fail("the colc command is not installed (pip install .)")
        self.run(self.client.start_io(colc, "lsp", "--stdio", env=env, cwd=str(cwd)))
        # the client never reads the server's stderr; a full pipe would block the server
        self.stderr_lines = []
        self.drain = self.loop.create_task(self._drain(self.client._server.stderr))
        capabilities = types.ClientCapabilities(
            general=types.GeneralClientCapabilities(
                position_encodings=[types.PositionEncodingKind.Utf16]))
        self.initialized = self.run(self.client.initialize_async(types.InitializeParams(
            capabilities=capabilities, process_id=os.getpid(), root_uri=None)))
        self.client.initialized(types.InitializedParams())

    async def _drain(self, stream):
        while line := await stream.readline():
            self.stderr_lines.append(line.decode("utf-8", "replace"))

    def run(self, coroutine, timeout=20):
        return self.loop.run_until_complete(asyncio.wait_for(coroutine, timeout))

    @property
    def alive(self):
        server = self.client._server
        return server is not None and server.returncode is None

    def _wait_diagnostics(self, uri, version, timeout=20):
        async def wait():
            while True:
                got = self.diagnostics.get(uri)
                if got is not None and got.version == version:
                    return got.diagnostics
                if not self.alive:
                    raise AssertionError("the language server died:\n"
                                         + "".join(self.stderr_lines[-40:]))
                await asyncio.sleep(0.005)
        return self.run(wait(), timeout)

    def open(self, uri, text):
        """Open a document; returns the diagnostics published for it."""
        t = self.types
        self.versions[uri] = 1
        self.client.text_document_did_open(t.DidOpenTextDocumentParams(
            text_document=t.TextDocumentItem(uri=uri, language_id="commonlang", version=1,
                                             text=text)))
        return self._wait_diagnostics(uri, 1)

    def change(self, uri, text):
        """Replace the whole text; returns the diagnostics of the new version."""
        t = self.types
        self.versions[uri] += 1
        version = self.versions[uri]
        self.client.text_document_did_change(t.DidChangeTextDocumentParams(
            text_document=t.VersionedTextDocumentIdentifier(uri=uri, version=version),
            content_changes=[t.TextDocumentContentChangeWholeDocument(text=text)]))
        return self._wait_diagnostics(uri, version)

    def close(self, uri):
        t = self.types
        self.client.text_document_did_close(t.DidCloseTextDocumentParams(
            text_document=t.TextDocumentIdentifier(uri=uri)))

    def _where(self, uri, line, character):
        t = self.types
        return {"text_document": t.TextDocumentIdentifier(uri=uri),
                "position": t.Position(line=line, character=character)}

    def hover(self, uri, line, character):
        return self.run(self.client.text_document_hover_async(
            self.types.HoverParams(**self._where(uri, line, character))))

    def completion(self, uri, line, character):
        result = self.run(self.client.text_document_completion_async(
            self.types.CompletionParams(**self._where(uri, line, character))))
        return result.items if hasattr(result, "items") else (result or [])

    def definition(self, uri, line, character):
        return self.run(self.client.text_document_definition_async(
            self.types.DefinitionParams(**self._where(uri, line, character)))) or []

    def symbols(self, uri):
        return self.run(self.client.text_document_document_symbol_async(
            self.types.DocumentSymbolParams(
                text_document=self.types.TextDocumentIdentifier(uri=uri)))) or []

    def stop(self):
        try:
            if self.alive:
                self.run(self.client.shutdown_async(None), timeout=10)
                self.client.exit(None)
            self.run(self.client.stop(), timeout=10)
            self.run(self.drain, timeout=10)
        finally:
            self.loop.close()


@pytest.fixture(scope="module")
def lsp(tmp_path_factory):
    """One server per test module; documents live in a fresh folder."""
    env = dict(os.environ)
    env.pop("COLC_PATH", None)
    env["XDG_CACHE_HOME"] = str(tmp_path_factory.mktemp("lsp-cache"))
    session = LspSession(env, tmp_path_factory.mktemp("lsp-cwd"))
    yield session
    session.stop()
