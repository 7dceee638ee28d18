"""The VS Code extension for CommonLang, as a folder of files built in memory.

`extension_files()` returns {relative path: text}: package.json, the language
configuration, the TextMate grammar (textmate.py), snippets, src/extension.js (the
language client and the Build / Flash / Simulate / Serial monitor commands), a
README and a licence. Every JSON file is a dict passed to json.dumps; nothing here
writes to disk (the command does, through emit.py).

The extension is bundled: package.json has no runtime dependencies, and vsce's
`vscode:prepublish` step runs esbuild, which puts vscode-languageclient into
dist/extension.js, so `npm ci && npx vsce package` makes a .vsix that needs no
node_modules. The repository keeps a generated copy with its package-lock.json in
editors/vscode/ (tests/editor/test_vscode_package.py keeps the two equal and
packages it).
"""

from __future__ import annotations

import json
import re
from collections.abc import Mapping
from typing import Any

from commonlang import __version__
from commonlang.editor.extension_client import extension_js
from commonlang.editor.textmate import FILE_EXTENSION, SCOPE_NAME, grammar_json
from commonlang.editor.vocabulary import vocabulary
from commonlang.frontend import lexicon

LANGUAGE_ID = "commonlang"
GRAMMAR_PATH = "syntaxes/commonlang.tmLanguage.json"
SNIPPETS_PATH = "snippets/commonlang.json"
CONFIGURATION_PATH = "language-configuration.json"
# vscode-languageclient 9 is the last major version that supports VS Code 1.82
CLIENT_VERSION = "9.0.1"
VSCODE_ENGINE = "^1.82.0"
# build tools, pinned: the committed package-lock.json was made with these
ESBUILD_VERSION = "0.28.2"
VSCE_VERSION = "3.9.2"      # the last major version that runs on Node 20
SOURCE_PATH = "src/extension.js"
BUNDLE_PATH = "dist/extension.js"


def _json(data) -> str:
    return json.dumps(data, indent=2, ensure_ascii=False) + "\n"


COMMANDS = [
    {"command": "commonlang.build", "title": "Build", "category": "CommonLang",
     "icon": "$(tools)"},
    {"command": "commonlang.flash", "title": "Flash to a Robot", "category": "CommonLang",
     "icon": "$(zap)"},
    {"command": "commonlang.simulate", "title": "Simulate (show the plot)",
     "category": "CommonLang", "icon": "$(play)"},
    {"command": "commonlang.serialMonitor", "title": "Serial Monitor", "category": "CommonLang"},
    {"command": "commonlang.pickBoard", "title": "Select Arduino Board", "category": "CommonLang"},
    {"command": "commonlang.pickPort", "title": "Select Serial Port", "category": "CommonLang"},
]
_NEEDS_SCRIPT = ("commonlang.build", "commonlang.flash", "commonlang.simulate")

# what the commands need; colc's own defaults where it has them
SETTINGS: dict[str, dict[str, Any]] = {
    "commonlang.build.output": {
        "type": "string", "default": "build",
        "description": "Folder (next to the script) the programs are written to (colc -o)."},
    "commonlang.build.compile": {
        "type": "boolean", "default": True,
        "description": "Build also compiles the Arduino firmware (.hex/.elf) with avr-gcc."},
    "commonlang.board": {
        "type": "string", "default": "",
        "description": "Arduino board (uno, nano, mega2560); empty: the robot kind's. "
                       "Set it with 'CommonLang: Select Arduino Board'."},
    "commonlang.port": {
        "type": "string", "default": "auto",
        "description": "Serial port to flash and monitor; 'auto': the one Arduino-like "
                       "port. Set it with 'CommonLang: Select Serial Port'."},
    "commonlang.serial.baud": {
        # (unset: colc monitor's own default, the one every colc command shares)
        "type": ["number", "null"], "default": None,
        "description": "Serial monitor speed in baud; empty: colc monitor's default "
                       "(the shipped robots' speed)."},
    "commonlang.ev3.host": {
        "type": "string", "default": "",
        "description": "EV3 brick (host name or address) that Flash copies to over SSH."},
    "commonlang.sim.scenario": {
        "type": "string", "default": "",
        "description": "Scenario file for Simulate; empty: pick one of the workspace's."},
    "commonlang.sim.duration": {
        "type": "string", "default": "10s", "description": "Simulated time (colc sim "
                                                           "--duration)."},
}


def package_manifest() -> dict:
    """package.json: the language, its grammar and snippets, the server settings."""
    return {
        "name": "commonlang",
        "displayName": "CommonLang",
        "description": "CommonLang (.commonlang) robot scripts: highlighting, snippets, and "
                       "diagnostics, hovers, completion and go-to-definition from colc",
        "version": __version__,
        "publisher": "commonlang",
        "license": "MIT",
        "engines": {"vscode": VSCODE_ENGINE},
        "categories": ["Programming Languages", "Snippets", "Linters"],
        "keywords": ["commonlang", "robot", "arduino", "ev3"],
        "main": f"./{BUNDLE_PATH}",
        "activationEvents": [f"onLanguage:{LANGUAGE_ID}"] +
                            [f"onCommand:{c['command']}" for c in COMMANDS],
        "scripts": {
            "bundle": f"esbuild {SOURCE_PATH} --bundle --outfile={BUNDLE_PATH} "
                      "--external:vscode --format=cjs --platform=node --target=node18 --minify",
            "vscode:prepublish": "npm run bundle",
            "package": "vsce package --allow-missing-repository",
        },
        "contributes": {
            "commands": COMMANDS,
            "menus": {
                "commandPalette": [{"command": c["command"],
                                    "when": f"editorLangId == {LANGUAGE_ID}"}
                                   for c in COMMANDS if c["command"] in _NEEDS_SCRIPT],
                "editor/title/run": [{"command": c, "when": f"resourceLangId == {LANGUAGE_ID}",
                                      "group": "navigation"} for c in _NEEDS_SCRIPT],
            },
            "languages": [{
                "id": LANGUAGE_ID,
                "aliases": ["CommonLang", "commonlang", "CoL"],
                "extensions": [f".{FILE_EXTENSION}"],
                "configuration": f"./{CONFIGURATION_PATH}",
            }],
            "grammars": [{"language": LANGUAGE_ID, "scopeName": SCOPE_NAME,
                          "path": f"./{GRAMMAR_PATH}"}],
            "snippets": [{"language": LANGUAGE_ID, "path": f"./{SNIPPETS_PATH}"}],
            "configuration": {
                "title": "CommonLang",
                "properties": {
                    "commonlang.server.enabled": {
                        "type": "boolean", "default": True,
                        "description": "Start the colc language server for diagnostics, "
                                       "hovers, completion and go-to-definition."},
                    "commonlang.server.path": {
                        "type": "string", "default": "colc",
                        "description": "The colc command (a name on PATH or a full path)."},
                    "commonlang.server.args": {
                        "type": "array", "items": {"type": "string"}, "default": ["lsp"],
                        "description": "Arguments that make colc serve the language server "
                                       "protocol on stdio."},
                    **SETTINGS,
                },
            },
        },
        # everything is bundled into dist/extension.js: nothing to install at run time
        "devDependencies": {"vscode-languageclient": CLIENT_VERSION,
                            "esbuild": ESBUILD_VERSION, "@vscode/vsce": VSCE_VERSION},
    }


def language_configuration() -> dict:
    """language-configuration.json: comments, brackets, pairs, indentation."""
    # the editor's regular expressions around the lexicon's comment markers: a line
    # that opens a block comment it does not close, the ' * ' that continues one
    line = re.escape(lexicon.LINE_COMMENT)
    opener, closer = lexicon.BLOCK_COMMENT
    star, rest = re.escape(closer[0]), re.escape(closer[1:])
    not_closed = f"([^{closer[0]}]|{star}(?!{rest}))*"
    opened = rf"^\s*{re.escape(opener)}(?!{rest}){not_closed}$"
    return {
        "comments": {"lineComment": lexicon.LINE_COMMENT,
                     "blockComment": list(lexicon.BLOCK_COMMENT)},
        "brackets": [["{", "}"], ["(", ")"]],
        "autoClosingPairs": [
            {"open": "{", "close": "}"},
            {"open": "(", "close": ")"},
            {"open": '"', "close": '"', "notIn": ["string", "comment"]},
            {"open": "/*", "close": " */", "notIn": ["string"]},
        ],
        "autoCloseBefore": ";:.,=}) \n\t",
        "surroundingPairs": [["{", "}"], ["(", ")"], ['"', '"']],
        # indent after a line that opens a block (a trailing // comment allowed),
        # outdent a line that starts by closing one
        "indentationRules": {
            "increaseIndentPattern": rf"^((?!{line}).)*\{{[^}}\"]*({line}.*)?$",
            "decreaseIndentPattern": r"^\s*\}",
        },
        "wordPattern": f"-?{lexicon.INTEGER}|{lexicon.WORD}",
        "onEnterRules": [
            # keep a /** ... */ or /* ... */ block comment going with ' * '
            {"beforeText": opened, "afterText": rf"^\s*{star}{rest}$",
             "action": {"indent": "indentOutdent", "appendText": " * "}},
            {"beforeText": opened,
             "action": {"indent": "none", "appendText": " * "}},
            {"beforeText": rf"^(\t|[ ])*[ ]{star}([ ]{not_closed})?$",
             "action": {"indent": "none", "appendText": "* "}},
        ],
    }


def _installed_pairs(shipped_only=False):
    """(kind, configuration) pairs of the installed robot libraries (the shipped ones
    and every `colc.robots` plug-in; with `shipped_only`, colc's own), for the script
    snippet's choice."""
    from commonlang.robots.catalog import read_catalog
    from commonlang.robots.files import search_path

    # a broken library file only loses its snippet choice
    catalog = read_catalog(search_path(None, environ={}))
    return [(e.robot.kind, e.name) for e in catalog.configurations.values()
            if e.robot.kind in catalog.kinds and (not shipped_only or _shipped(e))]


def _shipped(entry) -> bool:
    """Whether a catalog entry comes from a robot library colc itself ships."""
    library = entry.library
    return library is not None and library.shipped


def _choice(options):
    r"""The options of a snippet choice ${n|a,b|}, with ',' '|' and '\' escaped."""
    def escape(text):
        return text.replace("\\", "\\\\").replace(",", "\\,").replace("|", "\\|")
    return ",".join(escape(o) for o in options)


def snippets(shipped_only: bool = False) -> dict[str, dict[str, Any]]:
    """snippets/commonlang.json: a script, the collection, loop/setup, control flow."""
    pairs = [f"{kind}, {config}" for kind, config in _installed_pairs(shipped_only)] or \
        ["Kind, Config"]
    types = vocabulary().types
    return {
        "Script": {
            "prefix": "script",
            "description": "A script with one target pair and a loop() method",
            "body": ["script ${1:MyScript} targets (${2|" + _choice(pairs) + "|}) {",
                     "\tvoid loop() {", "\t\t$0", "\t}", "}"]},
        "Metamethods collection": {
            "prefix": "metamethodscollection",
            "description": "The metamethods the scripts of this file may call",
            "body": ["metamethodscollection {",
                     "\tmeta ${1|" + _choice(types) + "|} ${2:Name}($3);$0", "}"]},
        "Metamethod declaration": {
            "prefix": "meta",
            "description": "Declare a metamethod (a capitalised name)",
            "body": ["meta ${1|" + _choice(types) + "|} ${2:Name}($3);"]},
        "Loop": {
            "prefix": "loop",
            "description": "void loop(): the robot calls it forever",
            "body": ["void loop() {", "\t$0", "}"]},
        "Setup": {
            "prefix": "setup",
            "description": "void setup(): runs once, after the robot's own setup",
            "body": ["void setup() {", "\t$0", "}"]},
        "Method": {
            "prefix": "method",
            "description": "A user method (a lower-case name)",
            "body": ["${1|" + _choice(types) + "|} ${2:name}($3) {", "\t$0", "}"]},
        "If": {
            "prefix": "if",
            "description": "if statement",
            "body": ["if (${1:condition}) {", "\t$0", "}"]},
        "If else": {
            "prefix": "ifelse",
            "description": "if / else statement",
            "body": ["if (${1:condition}) {", "\t$2", "} else {", "\t$0", "}"]},
        "While": {
            "prefix": "while",
            "description": "while loop",
            "body": ["while (${1:condition}) {", "\t$0", "}"]},
        "For": {
            "prefix": "for",
            "description": "counting for loop",
            "body": ["for (int ${1:i} = 0; $1 < ${2:10}; $1++) {", "\t$0", "}"]},
    }


# what each command of the README's table runs
_COMMAND_RUNS = [
    ("Build", "`colc build SCRIPT -o build --compile`"),
    ("Flash to a Robot", "`colc flash SCRIPT --target CONFIG --port PORT` (a picker when the "
                         "script has several robots)"),
    ("Simulate (show the plot)", "`colc sim SCRIPT --target CONFIG --scenario FILE --plot "
                                 "...`, then opens the plot"),
    ("Serial Monitor", "`colc monitor --port PORT --baud BAUD` in a terminal"),
    ("Select Arduino Board / Select Serial Port",
     "pick from `colc boards` / `colc ports`; saved as settings"),
]


def readme(snippet_table: Mapping[str, Mapping[str, Any]]) -> str:
    """README.md of the extension (what it does, what it needs, its settings)."""
    rows = "\n".join(f"| `{s['prefix']}` | {s['description']} |"
                     for s in snippet_table.values())
    commands = "\n".join(f"| CommonLang: {title} | {runs} |" for title, runs in _COMMAND_RUNS)
    return f"""# CommonLang for VS Code

Support for CommonLang robot scripts (`.commonlang`): one robot behaviour,
compiled by `colc` into the native program of every robot it targets.

Generated by `colc editor vscode` (colc {__version__}); regenerate it rather than
editing it.

## Features

- Syntax highlighting (a TextMate grammar generated from colc's own grammar).
- Snippets:

| prefix | inserts |
|---|---|
{rows}

- With colc installed: every error and warning of `colc check` while you type
  (unsaved text included), quick fixes, hovers with the documentation of each
  robot kind the script targets, completion, signature help, go-to-definition,
  references, rename, formatting, folding and semantic highlighting.
- Commands (Command Palette, and the editor's run menu):

| command | runs |
|---|---|
{commands}

## Requirements

Highlighting and snippets need nothing. The language features and commands need
`colc` on `PATH` (install colc with pip), or `commonlang.server.path` set to it.
Without colc the extension only highlights; the *CommonLang* output channel says
why.

Robot kind and configuration files are looked up like `colc build` does: next to
the script, in `COLC_PATH`, then in the robot libraries installed with colc.

## Settings

| setting | default | meaning |
|---|---|---|
| `commonlang.server.enabled` | `true` | start the language server |
| `commonlang.server.path` | `colc` | the colc command |
| `commonlang.server.args` | `["lsp"]` | arguments that start the server on stdio |
""" + "\n".join(f"| `{name}` | `{json.dumps(spec['default'])}` | {spec['description']} |"
               for name, spec in SETTINGS.items()) + """

## Installing

From this folder: `npm ci` (or `npm install`), then `npx vsce package` — it
bundles the extension into `dist/extension.js` first — and install the `.vsix`
with *Extensions: Install from VSIX...* (or `code --install-extension`).
"""


LICENSE = """MIT License

Copyright (c) the colc authors

Permission is hereby granted, free of charge, to any person obtaining a copy
of this software and associated documentation files (the "Software"), to deal
in the Software without restriction, including without limitation the rights
to use, copy, modify, merge, publish, distribute, sublicense, and/or sell
copies of the Software, and to permit persons to whom the Software is
furnished to do so, subject to the following conditions:

The above copyright notice and this permission notice shall be included in all
copies or substantial portions of the Software.

THE SOFTWARE IS PROVIDED "AS IS", WITHOUT WARRANTY OF ANY KIND, EXPRESS OR
IMPLIED, INCLUDING BUT NOT LIMITED TO THE WARRANTIES OF MERCHANTABILITY,
FITNESS FOR A PARTICULAR PURPOSE AND NONINFRINGEMENT. IN NO EVENT SHALL THE
AUTHORS OR COPYRIGHT HOLDERS BE LIABLE FOR ANY CLAIM, DAMAGES OR OTHER
LIABILITY, WHETHER IN AN ACTION OF CONTRACT, TORT OR OTHERWISE, ARISING FROM,
OUT OF OR IN CONNECTION WITH THE SOFTWARE OR THE USE OR OTHER DEALINGS IN THE
SOFTWARE.
"""


def extension_files(shipped_only: bool = False) -> dict[str, str]:
    """Every file of the extension folder: {relative path: text}; its snippets offer
    the installed robots, or with `shipped_only` colc's own (the copy kept in the
    repository, which must not depend on what else is installed)."""
    snippet_table = snippets(shipped_only)
    return {
        "package.json": _json(package_manifest()),
        CONFIGURATION_PATH: _json(language_configuration()),
        GRAMMAR_PATH: grammar_json(),
        SNIPPETS_PATH: _json(snippet_table),
        SOURCE_PATH: extension_js(),
        "README.md": readme(snippet_table),
        "LICENSE": LICENSE,
        # the package holds the bundle, not its sources or the build tools
        # (.gitignore too: a file without an extension has no content type in the
        # package's [Content_Types].xml)
        ".vscodeignore": "**/*.vsix\nsrc/**\nnode_modules/**\n.gitignore\n",
        ".gitignore": "node_modules/\ndist/\n*.vsix\n",
    }
