// CommonLang Studio's page. It edits and shows; every judgement about the program
// (its blocks, its text, its diagnostics, its generated code, its simulation) comes
// from colc itself through the server's websocket.
import * as Blockly from 'blockly/core';
import * as En from 'blockly/msg/en';
import { EditorView, basicSetup } from 'codemirror';
import { EditorState } from '@codemirror/state';
import { setDiagnostics, lintGutter } from '@codemirror/lint';
import { context } from './blocks.js';
import { commonlang } from './language.js';
import { toolbox } from './toolbox.js';
import { Simulation } from './simulation.js';
import { generatedViews, showGenerated } from './code.js';
import { selectTab, status, wireTabs } from './stage.js';
import { Files } from './files.js';
import { Jobs } from './jobs.js';
import { tracedCalls, showTraced } from './traced.js';
import { preference, setPreference } from './drafts.js';

Blockly.setLocale(En);

const studio = { name: null, view: null, palette: null, robots: [], requests: 0, latest: 0,
  loadingBlocks: false, applyingText: false, sim: null, views: 0 };
studio.Blockly = Blockly;
window.studio = studio;            // for the browser tests and the curious

const $ = (id) => document.getElementById(id);

// ----- the websocket ----------------------------------------------------------------

let socket; const waiting = new Map(); const listeners = new Map();
function connect() {
  return new Promise((resolve) => {
    socket = new WebSocket(`ws://${location.host}/ws`);
    socket.onopen = () => resolve();
    socket.onmessage = (event) => {
      const message = JSON.parse(event.data);
      const listener = listeners.get(message.id);
      if (listener && message.kind === 'line') { listener(message); return; }
      const done = waiting.get(message.id);
      if (done) { waiting.delete(message.id); listeners.delete(message.id); done(message); }
    };
    socket.onclose = () => status('the studio server has stopped: start colc studio again (your changes are kept as a draft)', 'failed');
  });
}
let pending = 0;
function busy(change) {
  pending += change;
  document.body.dataset.pending = String(pending);
}
function ask(kind, payload, onLine) {
  const id = ++studio.requests;
  busy(1);
  socket.send(JSON.stringify({ id, kind, name: studio.name, ...payload }));
  if (onLine) listeners.set(id, onLine);
  return new Promise((resolve) => waiting.set(id, (m) => { busy(-1); resolve({ ...m, id }); }));
}
async function api(path, options = {}) {
  const response = await fetch(path, { headers: { 'Content-Type': 'application/json' }, ...options });
  const data = await response.json().catch(() => ({ error: `the server answered ${response.status} ${response.statusText}` }));
  if (!response.ok) throw new Error(data.error || response.statusText);
  return data;
}

// ----- the text pane ------------------------------------------------------------------

let editor;
function makeEditor(vocabulary) {
  editor = new EditorView({
    parent: $('text'),
    state: EditorState.create({
      doc: '',
      extensions: [basicSetup, commonlang(vocabulary), lintGutter(), EditorView.lineWrapping, tracedCalls,
        EditorView.updateListener.of((update) => {
          if (!update.docChanged) return;
          files.edited();
          if (!studio.applyingText) textChanged();
        })],
    }),
  });
  studio.editor = editor;
}
// asEdit: the change counts as the user's (a restored draft): the blocks follow it
function setText(text, asEdit = false) {
  if (editor.state.doc.toString() === text) return;
  studio.applyingText = !asEdit;
  editor.dispatch({ changes: { from: 0, to: editor.state.doc.length, insert: text } });
  studio.applyingText = false;
}
function offset(doc, line, col) {
  if (!line || line > doc.lines) return 0;
  const l = doc.line(line);
  return Math.min(l.from + Math.max(col - 1, 0), l.to);
}

// ----- the block workspace -----------------------------------------------------------

// While a text's blocks are loaded, a block sits where the text put it even when its
// type does not fit (`TurnLeft(true)`): the checker's error then shows on it. Edits
// by hand are checked by type as usual.
class ProgramChecker extends Blockly.ConnectionChecker {
  doTypeChecks(a, b) { return studio.loadingBlocks || super.doTypeChecks(a, b); }
}
Blockly.registry.register(Blockly.registry.Type.CONNECTION_CHECKER, 'cl_program', ProgramChecker);

let workspace;
function makeWorkspace() {
  workspace = Blockly.inject('blocks', {
    toolbox: toolbox(studio.palette, studio.robots, []),
    plugins: { connectionChecker: 'cl_program' },
    media: 'static/media/', trashcan: true, sounds: false, renderer: 'geras',
    zoom: { controls: true, wheel: true, startScale: 0.8 }, move: { scrollbars: true, drag: true, wheel: false },
  });
  studio.workspace = workspace;
  const fit = () => Blockly.svgResize(workspace);
  window.addEventListener('resize', fit);
  new ResizeObserver(fit).observe($('blocks'));
  workspace.addChangeListener((event) => {
    if (studio.loadingBlocks || event.isUiEvent) return;
    blocksChanged();
  });
}

function lackingOf(name) {
  return studio.robots.filter((r) => r.found && !r.implements.includes(name)).map((r) => r.config);
}
context.lacking = lackingOf;

// a robot block dragged in is declared in metamethodscollection (added when missing)
function declareUsed() {
  for (const block of workspace.getAllBlocks(true)) {
    if (!['cl_call', 'cl_call_stmt'].includes(block.type) || !block.state_.meta || !block.getParent()) continue;
    const { name, params, returns } = block.state_;
    const decls = workspace.getAllBlocks(false).filter((b) => b.type === 'cl_meta_decl');
    if (decls.some((d) => d.getFieldValue('NAME') === name)) continue;
    let collection = workspace.getAllBlocks(false).find((b) => b.type === 'cl_metamethods');
    if (!collection) {
      collection = workspace.newBlock('cl_metamethods');
      collection.initSvg(); collection.render();
      const scripts = workspace.getAllBlocks(false).filter((b) => b.type === 'cl_script');
      let last = scripts.length ? scripts[scripts.length - 1] : null;
      while (last && last.getNextBlock()) last = last.getNextBlock();
      if (last) last.nextConnection.connect(collection.previousConnection);
    }
    const decl = workspace.newBlock('cl_meta_decl');
    decl.setFieldValue(returns || 'void', 'TYPE');
    decl.setFieldValue(name, 'NAME');
    decl.setFieldValue(params.map(([t, n]) => `${t} ${n}`).join(', '), 'PARAMS');
    decl.initSvg(); decl.render();
    let tail = collection.getInputTargetBlock('DECLS');
    while (tail && tail.getNextBlock()) tail = tail.getNextBlock();
    (tail ? tail.nextConnection : collection.getInput('DECLS').connection).connect(decl.previousConnection);
  }
}

function loadBlocks(state) {
  studio.loadingBlocks = true;
  Blockly.Events.disable();
  try {
    const metrics = [workspace.scrollX, workspace.scrollY];
    workspace.clear();
    Blockly.serialization.workspaces.load(state, workspace);
    if (studio.views > 1) workspace.scroll(metrics[0], metrics[1]);
  } finally {
    Blockly.Events.enable();
    studio.loadingBlocks = false;
  }
}

// a file just opened shows its blocks from their top left, whatever the palette's
// width did to the workspace's scroll meanwhile
function scrollToContent() {
  const box = workspace.getBlocksBoundingBox();
  if (!box || box.right <= box.left) return;
  const view = workspace.getMetricsManager().getViewMetrics(true);
  const margin = 20 / workspace.scale;
  workspace.scroll(workspace.scrollX + (view.left - box.left + margin) * workspace.scale,
    workspace.scrollY + (view.top - box.top + margin) * workspace.scale);
}

function showBlockDiagnostics(list) {
  const byBlock = new Map();
  for (const d of list) {
    if (!byBlock.has(d.id)) byBlock.set(d.id, []);
    byBlock.get(d.id).push(`${d.severity}: ${d.message}`);
  }
  studio.loadingBlocks = true;
  Blockly.Events.disable();
  try {
    for (const block of workspace.getAllBlocks(false)) {
      const messages = byBlock.get(block.id);
      block.setWarningText(messages ? messages.join('\n') : null);
    }
  } finally { Blockly.Events.enable(); studio.loadingBlocks = false; }
}

// ----- one program, two editors ---------------------------------------------------------

let textTimer, blocksTimer;
function textChanged() {
  if (textTimer) { clearTimeout(textTimer); busy(-1); }
  const version = ++studio.latest;
  busy(1);
  textTimer = setTimeout(async () => {
    textTimer = null; busy(-1);
    const view = await ask('text', { text: editor.state.doc.toString() });
    if (version !== studio.latest) return;         // an older edit's answer
    show(view, true);
  }, 300);
}
function blocksChanged() {
  if (blocksTimer) { clearTimeout(blocksTimer); busy(-1); }
  const version = ++studio.latest;
  busy(1);
  blocksTimer = setTimeout(async () => {
    blocksTimer = null; busy(-1);
    if (workspace.isDragging()) { blocksChanged(); return; }
    Blockly.Events.setGroup(true);
    declareUsed();
    Blockly.Events.setGroup(false);
    if (version !== studio.latest) return;        // declaring changed the blocks again
    const blocks = Blockly.serialization.workspaces.save(workspace);
    const view = await ask('blocks', { blocks });
    if (version !== studio.latest) return;
    show(view, false);
  }, 300);
}

function show(view, fromText) {
  if (view.kind === 'error') { status(view.error, 'failed'); return; }
  studio.view = view;
  studio.views += 1;
  const robotsChanged = JSON.stringify(view.robots) !== JSON.stringify(studio.robots);
  studio.robots = view.robots || [];
  if (!fromText) setText(view.text);
  if (fromText && view.blocks) loadBlocks(view.blocks);
  $('blocks').classList.toggle('stale', fromText && !view.blocks);
  showDiagnostics(view.diagnostics);
  showBlockDiagnostics(view.block_diagnostics || []);
  showGenerated(view.generated, view.diagnostics, studio.name);
  studio.calls = view.calls || [];
  showRobots();
  if (robotsChanged || fromText) refreshToolbox();
  if (robotsChanged) for (const b of workspace.getAllBlocks(false)) if (b.refreshLacking_) b.refreshLacking_();
  document.body.dataset.views = String(studio.views);
  const errors = view.diagnostics.filter((d) => d.severity === 'error');
  if (errors.length) status(`${errors.length} error(s): ${errors[0].line ? `line ${errors[0].line}: ` : ''}${errors[0].message}`, 'errors');
  else if (!['running', 'failed'].includes($('status').dataset.state)) status('up to date', 'idle');
}

let shownToolbox = '';
function refreshToolbox() {
  const methods = workspace.getAllBlocks(false).filter((b) => b.type === 'cl_method')
    .map((b) => ({ name: b.getFieldValue('NAME'), returns: b.getFieldValue('TYPE'),
      params: (b.getFieldValue('PARAMS') || '').split(',').map((p) => p.trim().split(/\s+/)).filter((p) => p.length === 2) }));
  const wanted = toolbox(studio.palette, studio.robots, methods, $('search').value);
  // (the robots too: the palette's blocks say which of them lack a metamethod)
  const json = JSON.stringify([wanted, studio.robots]);
  if (json === shownToolbox) return;        // (an update closes an open palette)
  shownToolbox = json;
  workspace.updateToolbox(wanted);
  // a search shows what it found at once
  if ($('search').value.trim()) workspace.getToolbox().selectItemByPosition(0);
}

function showDiagnostics(list) {
  const doc = editor.state.doc;
  const marks = list.filter((d) => d.line).map((d) => {
    const from = offset(doc, d.line, d.col);
    return { from, to: Math.min(from + Math.max(d.length || 1, 1), doc.length), severity: d.severity === 'note' ? 'info' : d.severity,
      message: d.message + (d.notes.length ? `\n${d.notes.join('\n')}` : '') };
  });
  editor.dispatch(setDiagnostics(editor.state, marks));
  const box = $('problems');
  box.replaceChildren(...list.map((d) => {
    const item = document.createElement('li');
    item.className = d.severity;
    item.textContent = `${d.file || studio.name}${d.line ? `:${d.line}:${d.col}` : ''}: ${d.severity}: ${d.message}`;
    return item;
  }));
}

studio.generated = generatedViews;

function showRobots() {
  $('robots').textContent = studio.robots.map((r) => `${r.config} (${r.kind})${r.found ? '' : ' — not found'}`).join(' · ');
  const select = $('target');
  const chosen = select.value;
  select.replaceChildren(new Option('every target', ''),
    ...studio.robots.map((r) => new Option(`${r.script}/${r.config}`, `${r.script}/${r.config}`)));
  select.value = [...select.options].some((o) => o.value === chosen) ? chosen : '';
}

// ----- files, simulate, build, flash ---------------------------------------------------

const files = new Files({
  text: () => editor.state.doc.toString(),
  setText: (text, asEdit) => setText(text, asEdit),
  api,
  opened: async (name, text, palette) => {
    studio.name = name;
    studio.palette = palette;
    context.docs = Object.fromEntries(palette.metamethods.map((m) => [m.name,
      `${m.signature}\n${m.docs.map((d) => `${d.kind}: ${d.doc}`).join('\n')}`]));
    context.factDocs = Object.fromEntries((palette.facts || []).map((f) => [f.name,
      `${f.name}(${f.types.join(', ')})\n${f.docs.map((d) => `${d.kind}: ${d.doc}`).join('\n')}`]));
    const view = await ask('text', { text });
    show(view, true);
    if (!view.blocks) loadBlocks({ blocks: { languageVersion: 0, blocks: [] } });
    scrollToContent();
  },
  robots: () => studio.robots,
});
studio.files = files;

const jobs = new Jobs({ ask, text: () => editor.state.doc.toString(), files,
  name: () => studio.name, sim: () => studio.sim });

// the event under the playback's cursor: its metamethod's calls in the text and blocks
function traced(event) {
  const name = event && event.source === 'meta' ? event.name : null;
  const calls = name ? (studio.calls || []).filter((c) => c.name === name) : [];
  showTraced(editor, calls);
  for (const id of studio.highlighted || []) workspace.highlightBlock(id, false);
  studio.highlighted = name ? workspace.getAllBlocks(false)
    .filter((b) => ['cl_call', 'cl_call_stmt'].includes(b.type) && b.state_ && b.state_.name === name).map((b) => b.id) : [];
  for (const id of studio.highlighted) workspace.highlightBlock(id, true);
  document.body.dataset.traced = name || '';
}

function largeText(on, toggled = true) {
  document.body.classList.toggle('large', on);
  $('large').setAttribute('aria-pressed', String(on));
  setPreference('large', on ? 'yes' : 'no');
  if (workspace && (toggled || on)) {
    workspace.setScale(on ? 1.15 : 0.8);
    Blockly.svgResize(workspace);
    if (toggled) workspace.scrollCenter();       // the blocks stay in view
  }
  editor?.requestMeasure();
}

// ----- start ---------------------------------------------------------------------------------

async function start() {
  const session = await api('api/session');
  // the cookie carries the token from now on: out of the address bar (a projector
  // shows it to the class) and the history, and a reload still works
  if (new URLSearchParams(location.search).has('token')) history.replaceState(null, '', location.pathname);
  await connect();
  makeEditor(session.vocabulary);
  studio.palette = await api(`api/palette?name=${encodeURIComponent(session.file || session.files[0] || 'new.commonlang')}`)
    .catch(() => ({ metamethods: [], configurations: {}, kinds: {} }));
  makeWorkspace();
  wireTabs();
  studio.sim = new Simulation({ canvas: $('sim'), trace: $('trace'), play: $('play'), step: $('step'),
    scrub: $('scrub'), time: $('sim-time'), speed: $('speed'), skipped: $('skipped') }, traced);
  files.start(session);
  $('scenario').replaceChildren(new Option('no scenario', ''), ...session.scenarios.map((s) => new Option(s, s)));
  $('save').onclick = () => files.save();
  $('new').onclick = () => files.create();
  $('simulate').onclick = () => jobs.simulate();
  $('build').onclick = () => jobs.run('build');
  $('flash').onclick = () => jobs.run('flash');
  $('large').onclick = () => largeText(!document.body.classList.contains('large'));
  $('guide-button').onclick = () => selectTab('guide');
  let searchTimer;
  $('search').oninput = () => { clearTimeout(searchTimer); searchTimer = setTimeout(refreshToolbox, 150); };
  largeText(preference('large', 'no') === 'yes', false);
  if (preference('guided', 'no') !== 'yes') { selectTab('guide'); setPreference('guided', 'yes'); } else selectTab('sim');
  const first = session.file || session.files[0];
  if (first) { await files.open(first); if ($('status').dataset.state === 'running') status(`opened ${first}`, 'idle'); }
  else status('no .commonlang file here yet: press New', 'idle');
  document.body.dataset.ready = 'yes';
}
start().catch((error) => { status(`the studio could not start: ${error.message}`, 'failed'); throw error; });
