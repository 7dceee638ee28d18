"""`colc editor vscode`: the extension folder is complete, consistent and works."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import textwrap

import pytest
from colc_testing import run_colc

from commonlang.editor.analysis import analyse
from commonlang.frontend.parser import parse
from commonlang.frontend.source import SourceFile


@pytest.fixture(scope="module")
def extension(tmp_path_factory):
    folder = tmp_path_factory.mktemp("ext") / "commonlang-vscode"
    done = run_colc("editor", "vscode", "-o", folder)
    assert done.returncode == 0, done.stderr
    assert str(folder) in done.stdout
    return folder


def load(folder, rel):
    return json.loads((folder / rel).read_text())


def test_manifest_contributes_language_grammar_snippets(extension, grammar_file):
    manifest = load(extension, "package.json")
    (language,) = manifest["contributes"]["languages"]
    assert language["id"] == "commonlang" and language["extensions"] == [".commonlang"]
    (grammar,) = manifest["contributes"]["grammars"]
    assert grammar["language"] == "commonlang"
    assert load(extension, grammar["path"]) == json.loads(grammar_file.read_text())
    assert load(extension, grammar["path"])["scopeName"] == grammar["scopeName"]
    (snippets,) = manifest["contributes"]["snippets"]
    assert (extension / snippets["path"]).is_file()
    assert (extension / language["configuration"]).is_file()
    assert (extension / manifest["main"]).is_file()
    assert "vscode-languageclient" in manifest["dependencies"]
    assert manifest["engines"]["vscode"].startswith("^")
    for rel in ("README.md", "LICENSE"):
        assert (extension / rel).read_text().strip()


def test_writing_again_replaces_the_folder_contents(extension):
    (extension / "package.json").write_text("{}")
    done = run_colc("editor", "vscode", "-o", extension)
    assert done.returncode == 0, done.stderr
    assert load(extension, "package.json")["name"] == "commonlang"


def test_textmate_to_a_folder_is_a_usage_error(tmp_path):
    done = run_colc("editor", "textmate", "-o", tmp_path)
    assert done.returncode == 2 and "is a folder" in done.stderr


def _expand(body):
    """A snippet body with every placeholder replaced by its default (first choice);
    a bare $N repeats placeholder N's default, as in VS Code."""
    text = "\n".join(body) if isinstance(body, list) else body
    defaults = {}

    def choice(m):
        defaults[m.group(1)] = re.sub(r"\\(.)", r"\1", m.group(2))
        return defaults[m.group(1)]

    def placeholder(m):
        defaults[m.group(1)] = m.group(2)
        return m.group(2)

    text = re.sub(r"\$\{(\d+)\|((?:\\.|[^,|])*)[^}]*\}", choice, text)
    text = re.sub(r"\$\{(\d+):([^}]*)\}", placeholder, text)
    return re.sub(r"\$(\d+)", lambda m: defaults.get(m.group(1), ""), text)


def test_snippets_expand_to_valid_commonlang(extension, tmp_path):
    snippets = load(extension, "snippets/commonlang.json")
    by_prefix = {s["prefix"]: s["body"] for s in snippets.values()}
    assert {"script", "metamethodscollection", "loop", "if", "for", "while"} <= set(by_prefix)
    program = _expand(by_prefix["script"]) + "\n" + _expand(by_prefix["metamethodscollection"])
    analysis = analyse(tmp_path / "Snippet.commonlang", program)
    assert [d.message for d in analysis.diagnostics if d.severity.value == "error"] == []
    # the statement snippets parse inside a method body
    for prefix in ("if", "ifelse", "for", "while"):
        body = textwrap.indent(_expand(by_prefix[prefix]), "        ")
        text = ("script S targets (A, B) {\n    void loop() {\n" + body +
                "\n    }\n}\nmetamethodscollection {\n}\n")
        parse(SourceFile("s.commonlang", text))
    for prefix in ("loop", "setup", "method"):
        text = "script S targets (A, B) {\n" + _expand(by_prefix[prefix]) + \
               "\n}\nmetamethodscollection {\n}\n"
        parse(SourceFile("s.commonlang", text))


def node(script, cwd):
    done = subprocess.run(["node", "-e", script], cwd=cwd, check=False, capture_output=True,
                          text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_language_configuration_patterns_work_in_javascript(extension):
    config = load(extension, "language-configuration.json")
    assert config["comments"] == {"lineComment": "//", "blockComment": ["/*", "*/"]}
    assert ["{", "}"] in config["brackets"] and ["(", ")"] in config["brackets"]
    rules = config["indentationRules"]
    lines = ["void loop() {", "    if (x) { // go", "}", "x = 1;", 's = "{";', "} else {"]
    script = (f"const r = {json.dumps(rules)};"
              f"const lines = {json.dumps(lines)};"
              "console.log(JSON.stringify(lines.map(l => ["
              "new RegExp(r.increaseIndentPattern).test(l),"
              "new RegExp(r.decreaseIndentPattern).test(l)])));")
    result = json.loads(node(script, extension))
    assert result == [[True, False], [True, False], [False, True], [False, False],
                      [False, False], [True, True]]
    for pair in config["autoClosingPairs"]:
        assert pair["open"] and pair["close"]


STUB_VSCODE = """
const settings = JSON.parse(process.env.STUB_SETTINGS || "{}");
global.stubLog = [];
module.exports = {
  window: { createOutputChannel: () => ({ appendLine: (t) => global.stubLog.push(t),
                                          dispose() {} }) },
  workspace: {
    getConfiguration: () => ({ get: (k, d) => (k in settings ? settings[k] : d) }),
    createFileSystemWatcher: (glob) => ({ glob }),
  },
};
"""

STUB_CLIENT = """
global.stubClients = [];
class LanguageClient {
  constructor(id, name, server, client) {
    global.stubClients.push({ id, server, selector: client.documentSelector });
  }
  async start() { global.stubClients[global.stubClients.length - 1].started = true; }
  stop() {}
}
module.exports = { LanguageClient, TransportKind: { stdio: 0 } };
"""

RUN_EXTENSION = """
require("./extension.js").activate({ subscriptions: [] }).then(() => {
  console.log(JSON.stringify({ log: global.stubLog, clients: global.stubClients || [] }));
});
"""


@pytest.fixture
def stubbed(extension, tmp_path):
    """The generated extension.js next to stand-ins for the `vscode` module."""
    shutil.copy(extension / "extension.js", tmp_path / "extension.js")
    (tmp_path / "node_modules" / "vscode").mkdir(parents=True)
    (tmp_path / "node_modules" / "vscode" / "index.js").write_text(STUB_VSCODE)

    def activate(settings, with_client):
        client_dir = tmp_path / "node_modules" / "vscode-languageclient"
        if with_client:
            client_dir.mkdir(exist_ok=True)
            (client_dir / "node.js").write_text(STUB_CLIENT)
        elif client_dir.exists():
            shutil.rmtree(client_dir)
        done = subprocess.run(["node", "-e", RUN_EXTENSION], cwd=tmp_path,
                              check=False, capture_output=True, text=True, timeout=60,
                              env={"PATH": "/usr/bin:/bin:" + str(shutil.which("colc")
                                                                   or "").rsplit("/", 1)[0],
                                   "STUB_SETTINGS": json.dumps(settings)})
        assert done.returncode == 0, done.stderr
        return json.loads(done.stdout)
    return activate


def test_extension_js_is_valid_javascript(extension):
    done = subprocess.run(["node", "--check", str(extension / "extension.js")],
                          check=False, capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr


def test_without_colc_the_extension_only_highlights(stubbed):
    result = stubbed({"server.path": "no-such-colc-here"}, with_client=True)
    assert result["clients"] == []
    assert any("cannot be run" in line for line in result["log"])


def test_with_colc_it_starts_colc_lsp_on_stdio(stubbed):
    colc = shutil.which("colc")
    result = stubbed({"server.path": colc}, with_client=True)
    (client,) = result["clients"]
    assert client["server"] == {"command": colc, "args": ["lsp"], "transport": 0}
    assert client["started"] is True
    assert {"scheme": "file", "language": "commonlang"} in client["selector"]


def test_missing_client_library_or_disabled_server_is_not_fatal(stubbed):
    result = stubbed({"server.path": shutil.which("colc")}, with_client=False)
    assert result["clients"] == []
    assert any("vscode-languageclient is missing" in line for line in result["log"])
    result = stubbed({"server.enabled": False}, with_client=True)
    assert result["clients"] == [] and any("disabled" in line for line in result["log"])


def test_lsp_command_accepts_the_stdio_flag_vscode_adds():
    done = run_colc("lsp", "--help")
    assert done.returncode == 0 and "language server" in done.stdout.lower()
    done = run_colc("lsp", "--stdio", "--no-such-option")
    assert done.returncode == 2 and "--no-such-option" in done.stderr
