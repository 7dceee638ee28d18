// The trace's event under the playback cursor, shown in the text: every call of its
// metamethod is marked (the trace names the metamethod, not the call site) and the
// first is scrolled into view.
import { StateEffect, StateField } from '@codemirror/state';
import { Decoration, EditorView } from '@codemirror/view';

const setTraced = StateEffect.define();
const mark = Decoration.mark({ class: 'cm-traced' });

export const tracedCalls = StateField.define({
  create: () => Decoration.none,
  update(marks, tr) {
    marks = marks.map(tr.changes);
    for (const effect of tr.effects) if (effect.is(setTraced)) marks = effect.value;
    return marks;
  },
  provide: (field) => EditorView.decorations.from(field),
});

// calls: [{name, line, col}] (the server's, of the text shown)
export function showTraced(editor, calls) {
  const doc = editor.state.doc;
  const ranges = calls.filter((c) => c.line >= 1 && c.line <= doc.lines).map((c) => {
    const line = doc.line(c.line);
    const from = Math.min(line.from + c.col - 1, line.to);
    return mark.range(from, Math.min(from + c.name.length, line.to));
  }).filter((r) => r.to > r.from);
  const effects = [setTraced.of(Decoration.set(ranges, true))];
  if (ranges.length) effects.push(EditorView.scrollIntoView(ranges[0].from, { y: 'nearest' }));
  editor.dispatch({ effects });
}
