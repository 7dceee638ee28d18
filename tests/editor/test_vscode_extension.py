"""`colc editor vscode`: the extension folder is complete, consistent and works."""

from __future__ import annotations

import json
import os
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
    # main is the bundle `npm run bundle` (vsce's prepublish step) makes from src/
    assert manifest["main"] == "./dist/extension.js"
    assert "src/extension.js" in manifest["scripts"]["bundle"]
    assert manifest["scripts"]["vscode:prepublish"] == "npm run bundle"
    assert (extension / "src" / "extension.js").is_file()
    # nothing to install at run time: the client library is inside the bundle
    assert "dependencies" not in manifest
    assert "vscode-languageclient" in manifest["devDependencies"]
    assert manifest["engines"]["vscode"].startswith("^")
    commands = {c["command"] for c in manifest["contributes"]["commands"]}
    assert {"commonlang.build", "commonlang.flash", "commonlang.simulate",
            "commonlang.serialMonitor", "commonlang.pickBoard", "commonlang.pickPort"} <= commands
    settings = manifest["contributes"]["configuration"]["properties"]
    assert {"commonlang.board", "commonlang.port", "commonlang.serial.baud",
            "commonlang.sim.scenario", "commonlang.build.output"} <= set(settings)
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


# Stand-ins for the `vscode` module (VS Code cannot run here): just the API the
# extension calls, recording what it does; the picker answers STUB_PICK's label.
STUB_VSCODE = """
const fs = require("fs");
const settings = JSON.parse(process.env.STUB_SETTINGS || "{}");
const file = process.env.STUB_DOCUMENT;
const stub = { log: [], messages: [], updates: [], executed: [], terminals: [], commands: {} };
global.stub = stub;
global.stubLog = stub.log;
module.exports = {
  window: {
    createOutputChannel: () => ({ appendLine: (t) => stub.log.push(t),
                                  append: (t) => stub.log.push(t), show() {}, dispose() {} }),
    activeTextEditor: file ? { document: {
      languageId: "commonlang", fileName: file, isDirty: false,
      getText: () => fs.readFileSync(file, "utf8"), save: async () => true } } : undefined,
    showQuickPick: async (items) =>
      items.find((i) => i.label === process.env.STUB_PICK) || items[0],
    showInformationMessage: (m) => stub.messages.push(["info", m]),
    showErrorMessage: (m) => stub.messages.push(["error", m]),
    withProgress: (options, task) => task(),
    createTerminal: (options) => { stub.terminals.push(options); return { show() {} }; },
  },
  workspace: {
    getConfiguration: () => ({ get: (k, d) => (k in settings ? settings[k] : d),
                               update: async (k, v) => stub.updates.push([k, v]) }),
    createFileSystemWatcher: (glob) => ({ glob }),
    findFiles: async () => [],
    workspaceFolders: undefined,
  },
  commands: {
    registerCommand: (name, handler) => { stub.commands[name] = handler; return {}; },
    executeCommand: async (name, ...args) =>
      stub.executed.push([name, ...args.map((a) => (a && a.fsPath) || a)]),
  },
  ProgressLocation: { Notification: 15 },
  ConfigurationTarget: { Global: 1, Workspace: 2 },
  Uri: { file: (p) => ({ fsPath: p }) },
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
(async () => {
  await require("./extension.js").activate({ subscriptions: [] });
  const command = process.env.STUB_COMMAND;
  if (command) await global.stub.commands[command]();
  const s = global.stub;
  console.log(JSON.stringify({ log: s.log, clients: global.stubClients || [],
    messages: s.messages, updates: s.updates, executed: s.executed,
    terminals: s.terminals, commands: Object.keys(s.commands) }));
})();
"""


@pytest.fixture
def stubbed(extension, tmp_path):
    """The generated src/extension.js next to stand-ins for the `vscode` module."""
    shutil.copy(extension / "src" / "extension.js", tmp_path / "extension.js")
    (tmp_path / "node_modules" / "vscode").mkdir(parents=True)
    (tmp_path / "node_modules" / "vscode" / "index.js").write_text(STUB_VSCODE)

    def activate(settings, with_client, command=None, document=None, pick=None):
        client_dir = tmp_path / "node_modules" / "vscode-languageclient"
        if with_client:
            client_dir.mkdir(exist_ok=True)
            (client_dir / "node.js").write_text(STUB_CLIENT)
        elif client_dir.exists():
            shutil.rmtree(client_dir)
        env = {"PATH": "/usr/bin:/bin:" + str(shutil.which("colc") or "").rsplit("/", 1)[0],
               "STUB_SETTINGS": json.dumps(settings), "STUB_COMMAND": command or "",
               "STUB_DOCUMENT": str(document or ""), "STUB_PICK": pick or ""}
        for name in ("HOME", "XDG_CACHE_HOME", "COLC_ARDUINO_DIR"):
            if name in os.environ:
                env[name] = os.environ[name]
        done = subprocess.run(["node", "-e", RUN_EXTENSION], cwd=tmp_path,
                              check=False, capture_output=True, text=True, timeout=300,
                              env=env)
        assert done.returncode == 0, done.stderr
        return json.loads(done.stdout)
    return activate


def test_extension_js_is_valid_javascript(extension):
    done = subprocess.run(["node", "--check", str(extension / "src" / "extension.js")],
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


@pytest.fixture
def script_copy(tmp_path):
    from colc_testing import ROOT

    folder = tmp_path / "project"
    folder.mkdir()
    shutil.copy(ROOT / "examples" / "MyScript.commonlang", folder)
    return folder / "MyScript.commonlang"


def test_the_commands_are_registered_without_colc(stubbed):
    result = stubbed({"server.path": "no-such-colc-here"}, with_client=True)
    assert {"commonlang.build", "commonlang.flash", "commonlang.simulate",
            "commonlang.serialMonitor", "commonlang.pickBoard",
            "commonlang.pickPort"} <= set(result["commands"])


def test_build_runs_colc_build_in_the_scripts_folder(stubbed, script_copy):
    colc = shutil.which("colc")
    result = stubbed({"server.path": colc, "server.enabled": False, "build.compile": False},
                     with_client=False, command="commonlang.build", document=script_copy)
    assert f"$ {colc} build MyScript.commonlang -o build" in "".join(result["log"])
    assert result["messages"] == [["info", "CommonLang: build done."]]
    assert (script_copy.parent / "build" / "LegoMindstormsEV3" / "MyScriptEV3_1.py").is_file()


def test_simulate_runs_the_chosen_robot_and_opens_the_plot(stubbed, script_copy):
    from colc_testing import ROOT

    colc = shutil.which("colc")
    scenario = ROOT / "examples" / "scenarios" / "whisker.toml"
    result = stubbed({"server.path": colc, "server.enabled": False,
                      "sim.scenario": str(scenario), "sim.duration": "1s"},
                     with_client=False, command="commonlang.simulate", document=script_copy,
                     pick="EV3_1")
    log = "".join(result["log"])
    assert "sim MyScript.commonlang --target EV3_1 --plot" in log
    assert f"--scenario {scenario}" in log
    ((command, plot),) = result["executed"]
    assert command == "vscode.open" and plot.endswith(".png")
    assert os.path.getsize(plot) > 0
    os.unlink(plot)


def test_flash_passes_the_picked_target_board_and_port(stubbed, script_copy):
    colc = shutil.which("colc")
    result = stubbed({"server.path": colc, "server.enabled": False, "board": "nano",
                      "port": "/dev/no-such-board"},
                     with_client=False, command="commonlang.flash", document=script_copy,
                     pick="ShieldBot1")
    assert (f"$ {colc} flash MyScript.commonlang --target ShieldBot1 -o build "
            "--port /dev/no-such-board --board nano") in "".join(result["log"])
    # no board there: colc says so, and the extension shows the error
    assert result["messages"][-1][0] == "error"


def test_board_and_port_pickers_save_settings(stubbed):
    colc = shutil.which("colc")
    result = stubbed({"server.path": colc, "server.enabled": False}, with_client=False,
                     command="commonlang.pickBoard", pick="mega2560")
    assert result["updates"] == [["board", "mega2560"]]
    result = stubbed({"server.path": colc, "server.enabled": False}, with_client=False,
                     command="commonlang.pickPort", pick="auto")
    assert result["updates"] == [["port", "auto"]]


def test_serial_monitor_opens_colc_monitor_in_a_terminal(stubbed):
    result = stubbed({"server.path": "colc", "server.enabled": False, "port": "/dev/ttyACM0",
                      "serial.baud": 115200}, with_client=False,
                     command="commonlang.serialMonitor")
    (terminal,) = result["terminals"]
    assert terminal["shellPath"] == "colc"
    assert terminal["shellArgs"] == ["monitor", "--port", "/dev/ttyACM0", "--baud", "115200"]
