// Tokenise documents with a TextMate grammar, using the engine VS Code uses
// (vscode-textmate + vscode-oniguruma).
//
//   node tokenize.js NODE_MODULES_DIR GRAMMAR.json < {"name": "text", ...}
//
// prints {"name": [[{"text", "scopes"}...] per line]} as JSON. A grammar that does
// not load, or a regular expression Oniguruma rejects, makes it exit non-zero.
"use strict";
const fs = require("fs");
const path = require("path");

async function main() {
  const [modules, grammarPath] = process.argv.slice(2);
  const textmate = require(path.join(modules, "vscode-textmate"));
  const oniguruma = require(path.join(modules, "vscode-oniguruma"));
  const wasm = fs.readFileSync(path.join(modules, "vscode-oniguruma", "release", "onig.wasm"));
  await oniguruma.loadWASM(wasm.buffer.slice(wasm.byteOffset, wasm.byteOffset + wasm.byteLength));
  const raw = fs.readFileSync(grammarPath, "utf8");
  const scopeName = JSON.parse(raw).scopeName;
  const registry = new textmate.Registry({
    onigLib: Promise.resolve({
      createOnigScanner: (patterns) => new oniguruma.OnigScanner(patterns),
      createOnigString: (text) => new oniguruma.OnigString(text),
    }),
    loadGrammar: async (name) =>
      name === scopeName ? textmate.parseRawGrammar(raw, grammarPath) : null,
  });
  const grammar = await registry.loadGrammar(scopeName);
  if (!grammar) throw new Error(`grammar ${scopeName} did not load`);
  const documents = JSON.parse(fs.readFileSync(0, "utf8"));
  const result = {};
  for (const [name, text] of Object.entries(documents)) {
    let stack = textmate.INITIAL;
    result[name] = text.split("\n").map((line) => {
      const { tokens, ruleStack } = grammar.tokenizeLine(line, stack);
      stack = ruleStack;
      return tokens.map((t) => ({ text: line.slice(t.startIndex, t.endIndex), scopes: t.scopes }));
    });
  }
  process.stdout.write(JSON.stringify(result));
}

main().catch((error) => {
  process.stderr.write(`tokenize.js: ${error && error.stack ? error.stack : error}\n`);
  process.exit(1);
});
