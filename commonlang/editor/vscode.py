"""The VS Code extension for CommonLang, as a folder of files built in memory.

`extension_files()` returns {relative path: text}: package.json, the language
configuration, the TextMate grammar (textmate.py), snippets, extension.js (which
starts `colc lsp`), a README and a licence. Every JSON file is a dict passed to
json.dumps; nothing here writes to disk (the command does, through emit.py).
"""

from __future__ import annotations

import json

from commonlang import __version__
from commonlang.editor.extension_client import EXTENSION_JS
from commonlang.editor.textmate import FILE_EXTENSION, SCOPE_NAME, grammar_json
from commonlang.editor.vocabulary import vocabulary

LANGUAGE_ID = "commonlang"
GRAMMAR_PATH = "syntaxes/commonlang.tmLanguage.json"
SNIPPETS_PATH = "snippets/commonlang.json"
CONFIGURATION_PATH = "language-configuration.json"
# vscode-languageclient 9 is the last major version that supports VS Code 1.82
CLIENT_VERSION = "^9.0.1"
VSCODE_ENGINE = "^1.82.0"


def _json(data) -> str:
    return json.dumps(data, indent=2, ensure_ascii=False) + "\n"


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
        "main": "./extension.js",
        "activationEvents": [f"onLanguage:{LANGUAGE_ID}"],
        "contributes": {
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
                },
            },
        },
        "dependencies": {"vscode-languageclient": CLIENT_VERSION},
    }


def language_configuration() -> dict:
    """language-configuration.json: comments, brackets, pairs, indentation."""
    return {
        "comments": {"lineComment": "//", "blockComment": ["/*", "*/"]},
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
            "increaseIndentPattern": r"^((?!//).)*\{[^}\"]*(//.*)?$",
            "decreaseIndentPattern": r"^\s*\}",
        },
        "wordPattern": r"-?[0-9]+|[A-Za-z_][A-Za-z0-9_]*",
        "onEnterRules": [
            # keep a /** ... */ or /* ... */ block comment going with ' * '
            {"beforeText": r"^\s*/\*(?!/)([^*]|\*(?!/))*$", "afterText": r"^\s*\*/$",
             "action": {"indent": "indentOutdent", "appendText": " * "}},
            {"beforeText": r"^\s*/\*(?!/)([^*]|\*(?!/))*$",
             "action": {"indent": "none", "appendText": " * "}},
            {"beforeText": r"^(\t|[ ])*[ ]\*([ ]([^*]|\*(?!/))*)?$",
             "action": {"indent": "none", "appendText": "* "}},
        ],
    }


def _installed_pairs():
    """(kind, configuration) pairs of the installed robot libraries (the shipped one
    and every `colc.robots` plug-in), for the script snippet's choice."""
    from commonlang.robots.catalog import read_catalog
    from commonlang.robots.files import search_path

    # a broken library file only loses its snippet choice
    catalog = read_catalog(search_path(None, environ={}))
    return [(e.robot.kind, e.name) for e in catalog.configurations.values()
            if e.robot.kind in catalog.kinds]


def _choice(options):
    r"""The options of a snippet choice ${n|a,b|}, with ',' '|' and '\' escaped."""
    def escape(text):
        return text.replace("\\", "\\\\").replace(",", "\\,").replace("|", "\\|")
    return ",".join(escape(o) for o in options)


def snippets() -> dict:
    """snippets/commonlang.json: a script, the collection, loop/setup, control flow."""
    pairs = [f"{kind}, {config}" for kind, config in _installed_pairs()] or ["Kind, Config"]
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


def readme(snippet_table) -> str:
    """README.md of the extension (what it does, what it needs, its settings)."""
    rows = "\n".join(f"| `{s['prefix']}` | {s['description']} |"
                     for s in snippet_table.values())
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
  (unsaved text included), hovers on metamethods with the documentation of each
  robot kind the script targets, completion of metamethods, methods, variables in
  scope and keywords, and go-to-definition.

## Requirements

Highlighting and snippets need nothing. The language features need `colc` on
`PATH` (install colc with pip), or `commonlang.server.path` set to it. Without colc the
extension only highlights; the *CommonLang* output channel says why.

Robot kind and configuration files are looked up like `colc build` does: next to
the script, in `COLC_PATH`, then in the robot library shipped with colc.

## Settings

| setting | default | meaning |
|---|---|---|
| `commonlang.server.enabled` | `true` | start the language server |
| `commonlang.server.path` | `colc` | the colc command |
| `commonlang.server.args` | `["lsp"]` | arguments that start the server on stdio |

## Installing

From this folder: `npm install`, then either copy the folder into
`~/.vscode/extensions/` or package it with `npx @vscode/vsce package
--allow-missing-repository` and install the `.vsix` with *Extensions: Install
from VSIX...*.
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


def extension_files() -> dict:
    """Every file of the extension folder: {relative path: text}."""
    snippet_table = snippets()
    return {
        "package.json": _json(package_manifest()),
        CONFIGURATION_PATH: _json(language_configuration()),
        GRAMMAR_PATH: grammar_json(),
        SNIPPETS_PATH: _json(snippet_table),
        "extension.js": EXTENSION_JS,
        "README.md": readme(snippet_table),
        "LICENSE": LICENSE,
        ".vscodeignore": "**/*.vsix\n",
    }
