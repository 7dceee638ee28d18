// The generated programs, one tab each (a read-only editor per program, kept across
// updates with its scroll). While the script has errors colc generates nothing:
// the panes keep the last programs that compiled, dimmed, under the first error's
// place and message, so what the robot would run never vanishes without a word.
import { EditorView, basicSetup } from 'codemirror';
import { EditorState } from '@codemirror/state';
import { StreamLanguage } from '@codemirror/language';
import { cpp } from '@codemirror/legacy-modes/mode/clike';
import { python } from '@codemirror/legacy-modes/mode/python';
import { selectTab } from './stage.js';

const $ = (id) => document.getElementById(id);
const HIGHLIGHT = { cpp: StreamLanguage.define(cpp), python: StreamLanguage.define(python) };
export const generatedViews = new Map();

// a robot's tab names its configuration, and its script where two scripts share one
function tabOf(o, named) {
  const tab = document.createElement('button');
  tab.setAttribute('role', 'tab');
  tab.dataset.tab = `code:${o.path}`;
  tab.dataset.config = o.config;
  tab.textContent = `${named ? `${o.script}/` : ''}${o.config} code`;
  tab.title = `${o.config} (${o.kind}): ${o.path}`;
  return tab;
}

function paneOf(o, named) {
  const pane = document.createElement('section');
  pane.className = `program ${o.language}`;
  pane.dataset.config = o.config;
  pane.dataset.language = o.language;
  pane.dataset.path = o.path;
  const title = document.createElement('h3');
  title.textContent = `${o.config} (${o.kind}) — ${o.path}`;
  const code = document.createElement('div');
  code.className = 'code';
  pane.append(title, code);
  const view = new EditorView({ parent: code, state: EditorState.create({ doc: o.text,
    extensions: [basicSetup, EditorState.readOnly.of(true), EditorView.editable.of(false),
      ...(HIGHLIGHT[o.language] ? [HIGHLIGHT[o.language]] : [])] }) });
  return { pane, view, tab: tabOf(o, named) };
}

export function showGenerated(outputs, diagnostics, fileName) {
  const box = $('generated');
  const errors = diagnostics.filter((d) => d.severity === 'error');
  const banner = $('code-error');
  if (!outputs.length && errors.length && generatedViews.size) {
    // keep what compiled last; say why it is not today's
    const e = errors[0];
    banner.textContent = `${e.file || fileName}${e.line ? `:${e.line}:${e.col}` : ''}: error: ${e.message}` +
      `${errors.length > 1 ? ` (and ${errors.length - 1} more)` : ''} — the code below is the last that compiled`;
    banner.hidden = false;
    box.classList.add('stale');
    box.dataset.stale = 'yes';
    return;
  }
  banner.hidden = true;
  box.classList.remove('stale');
  box.dataset.stale = 'no';
  const wanted = new Set(outputs.map((o) => o.path));
  let activeGone = false;
  for (const [path, entry] of generatedViews) {
    if (wanted.has(path)) continue;
    activeGone ||= entry.tab.classList.contains('active');
    entry.pane.remove(); entry.tab.remove(); entry.view.destroy(); generatedViews.delete(path);
  }
  const configs = outputs.map((o) => o.config);
  outputs.forEach((o) => {
    const named = configs.indexOf(o.config) !== configs.lastIndexOf(o.config);
    let entry = generatedViews.get(o.path);
    if (entry && entry.named !== named) {
      entry.tab.textContent = `${named ? `${o.script}/` : ''}${o.config} code`;
      entry.named = named;
    }
    if (!entry) {
      entry = { ...paneOf(o, named), named };
      generatedViews.set(o.path, entry);
    } else if (entry.view.state.doc.toString() !== o.text) {
      entry.view.dispatch({ changes: { from: 0, to: entry.view.state.doc.length, insert: o.text } });
    }
    box.append(entry.pane);          // in the order of the outputs
    $('code-tabs').append(entry.tab);
  });
  if (activeGone) selectTab('sim');
  else if (document.body.dataset.tab?.startsWith('code:')) selectTab(document.body.dataset.tab);
}
