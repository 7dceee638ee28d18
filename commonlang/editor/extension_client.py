"""The JavaScript entry point of the VS Code extension (src/extension.js).

It is the one piece of the extension that is code rather than data, and it does
not depend on the language: it starts `colc lsp` through vscode-languageclient
when colc can be run (highlighting and snippets, declared in package.json, need
nothing), and adds the commands Build, Flash, Simulate and Serial monitor, which run
colc in the script's folder, with a board and a port picker whose choices are
settings. `npm run bundle` (esbuild; vsce runs it before packaging) makes
dist/extension.js with vscode-languageclient inside, so the packaged extension
needs no node_modules.

The source is a real JavaScript file, package data beside this module
(extension_src/extension.js), so that editors and linters see it as what it is; it
is copied into the extension folder unchanged.
"""

from __future__ import annotations

from importlib import resources

SOURCE = "extension_src/extension.js"


def extension_js() -> str:
    """The text of src/extension.js, exactly as shipped (newlines untranslated)."""
    source = resources.files(__package__).joinpath(SOURCE)
    return source.read_bytes().decode("utf-8")
