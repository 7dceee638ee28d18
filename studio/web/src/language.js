// CommonLang highlighting for CodeMirror, from the words the server reads out of
// colc's grammar (commonlang/editor/vocabulary.py), never a list of its own.
import { StreamLanguage } from '@codemirror/language';

function restOfComment(stream, state) {
  if (stream.skipTo('*/')) { stream.next(); stream.next(); state.inComment = false; } else stream.skipToEnd();
  return 'comment';
}

export function commonlang(vocabulary) {
  const keywords = new Set(vocabulary.keywords);
  const types = new Set(vocabulary.types);
  const atoms = new Set(vocabulary.booleans);
  return StreamLanguage.define({
    name: 'commonlang',
    startState: () => ({ inComment: false }),
    token(stream, state) {
      if (state.inComment) return restOfComment(stream, state);
      if (stream.eatSpace()) return null;
      if (stream.match('//')) { stream.skipToEnd(); return 'comment'; }
      if (stream.match('/*')) { state.inComment = true; return restOfComment(stream, state); }
      const quote = stream.peek();
      if (quote === '"' || quote === "'") {
        stream.next();
        let ch;
        while ((ch = stream.next()) != null) {
          if (ch === '\\') stream.next(); else if (ch === quote) break;
        }
        return 'string';
      }
      if (stream.match(/^[0-9]+/)) return 'number';
      const word = stream.match(/^[A-Za-z_][A-Za-z0-9_]*/);
      if (word) {
        const w = word[0];
        if (keywords.has(w)) return 'keyword';
        if (types.has(w)) return 'typeName';
        if (atoms.has(w)) return 'atom';
        if (/^[A-Z]/.test(w) && stream.match(/^\s*\(/, false)) return 'function';
        return 'variableName';
      }
      stream.next();
      return 'operator';
    },
    languageData: { commentTokens: { line: '//', block: { open: '/*', close: '*/' } } },
  });
}
