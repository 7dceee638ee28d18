// Files and never losing work: which file is open, whether its text differs from
// what is saved (a ● in the title, the file list and on Save), Ctrl/Cmd+S, a draft
// of every unsaved change in the browser's storage offered back when the file is
// opened again (after a reload or a crash), a question before a switch or a reload
// would discard changes, and a new file. Saving is the server's (atomic on disk).
import { dropDraft, keepDraft, readDraft } from './drafts.js';
import { status } from './stage.js';

const $ = (id) => document.getElementById(id);
const SUFFIX = '.commonlang';
const DRAFT_DELAY_MS = 250;

export class Files {
  // hooks: text(), setText(text, asEdit), api(path, options), opened(name, text, palette), robots()
  constructor(hooks) {
    this.hooks = hooks; this.name = null; this.saved = null; this.folder = ''; this.names = [];
    this.loading = false;
  }

  start(session) {
    this.folder = session.folder;
    this.names = session.files;
    this.list();
    $('file').onchange = () => this.open($('file').value);
    window.addEventListener('keydown', (event) => {
      if ((event.ctrlKey || event.metaKey) && !event.altKey && event.key.toLowerCase() === 's') {
        event.preventDefault();
        event.stopPropagation();
        this.save();
      }
    }, true);
    window.addEventListener('beforeunload', (event) => {
      this.keep();
      if (this.dirty()) { event.preventDefault(); event.returnValue = ''; }
    });
    $('discard').onclick = () => { dropDraft(this.folder, this.name); $('draft').hidden = true; };
  }

  dirty() { return this.name !== null && this.saved !== null && this.hooks.text() !== this.saved; }

  // the editor's text changed (typed, or from the blocks)
  edited() {
    if (this.loading || this.name === null) return;
    clearTimeout(this.timer);
    this.timer = setTimeout(() => this.keep(), DRAFT_DELAY_MS);
    this.mark();
  }

  keep() {
    clearTimeout(this.timer);
    if (this.name !== null && this.saved !== null) keepDraft(this.folder, this.name, this.hooks.text(), this.saved);
  }

  // the changes discarded: their draft goes, and so does a keep() still to come,
  // which would write it back while the next file loads (a slow server made the
  // discarded change come back as a draft)
  forget() {
    clearTimeout(this.timer);
    dropDraft(this.folder, this.name);
  }

  mark() {
    const dirty = this.dirty();
    document.title = `${dirty ? '● ' : ''}${this.name || 'no file'} — CommonLang Studio`;
    document.body.dataset.unsaved = dirty ? 'yes' : 'no';
    const save = $('save');
    save.classList.toggle('unsaved', dirty);
    save.textContent = dirty ? 'Save ●' : 'Save';
    for (const option of $('file').options) {
      option.textContent = `${option.value === this.name && dirty ? '● ' : ''}${option.value}`;
    }
  }

  list() {
    const select = $('file');
    select.replaceChildren(...this.names.map((f) => new Option(f, f)));
    if (this.name) select.value = this.name;
    this.mark();
  }

  async open(name, { force = false } = {}) {
    if (!force && this.name !== null && name !== this.name && this.dirty()) {
      const discard = window.confirm(`"${this.name}" has changes that are not saved.\n\n` +
        `OK: discard them and open "${name}".\nCancel: stay (and save them with Ctrl+S).`);
      if (!discard) { $('file').value = this.name; return false; }
      this.forget();
    } else if (this.name !== null && name !== this.name) {
      this.keep();
    }
    const query = encodeURIComponent(name);
    const [file, palette] = await Promise.all([
      this.hooks.api(`api/file?name=${query}`), this.hooks.api(`api/palette?name=${query}`)]);
    this.loading = true;
    try {
      this.name = name;
      this.saved = file.text;
      this.hooks.setText(file.text, false);
    } finally { this.loading = false; }
    $('file').value = name;
    this.mark();
    this.offerDraft(file.text);
    await this.hooks.opened(name, file.text, palette);
    return true;
  }

  offerDraft(text) {
    const draft = readDraft(this.folder, this.name);
    const bar = $('draft');
    if (!draft || draft.text === text) { bar.hidden = true; return; }
    const when = new Date(draft.at).toLocaleString();
    $('draft-text').textContent = `A draft of ${this.name} from ${when} has changes that were not saved` +
      `${draft.base !== text ? ' (and the file has changed on disk since)' : ''}.`;
    bar.hidden = false;
    $('restore').onclick = () => {
      bar.hidden = true;
      this.hooks.setText(draft.text, true);       // an edit: the blocks follow, the marker shows
      status(`restored the draft of ${this.name}: save it with Ctrl+S`, 'idle');
    };
  }

  async save() {
    if (this.name === null) { status('nothing to save: no file is open', 'failed'); return false; }
    const name = this.name; const text = this.hooks.text();
    status(`Save: saving ${name}…`, 'running');
    try {
      await this.hooks.api('api/file', { method: 'PUT', body: JSON.stringify({ name, text }) });
    } catch (error) {
      status(`Save failed: ${error.message} (your changes are kept as a draft)`, 'failed');
      this.keep();
      return false;
    }
    if (this.name === name) {
      this.saved = text;
      dropDraft(this.folder, name);
      if (this.hooks.text() !== text) this.keep();       // typed on while saving
      this.mark();
    }
    status(`saved ${name}`, 'succeeded');
    return true;
  }

  starter(name) {
    const base = name.split('/').pop().slice(0, -SUFFIX.length).replace(/[^A-Za-z0-9_]/g, '');
    const script = /^[A-Za-z]/.test(base) ? base : `Script${base}`;
    const robots = this.hooks.robots().filter((r) => r.found);
    if (!robots.length) return '';
    const pairs = [...new Map(robots.map((r) => [r.config, `(${r.kind}, ${r.config})`])).values()];
    return `script ${script} targets ${pairs.join(', ')} {\n    void loop() {\n    }\n}\n\nmetamethodscollection {\n}\n`;
  }

  async create() {
    let name = window.prompt('The new file\'s name (in the studio\'s folder):', 'MyProgram.commonlang');
    if (!name) return false;
    name = name.trim();
    if (!name.endsWith(SUFFIX)) name += SUFFIX;
    if (this.dirty() && !window.confirm(`"${this.name}" has changes that are not saved.\n\n` +
        `OK: discard them and create "${name}".\nCancel: stay.`)) return false;
    try {
      const answer = await this.hooks.api('api/file', { method: 'PUT',
        body: JSON.stringify({ name, text: this.starter(name), create: true }) });
      this.names = answer.files;
    } catch (error) {
      status(`New file failed: ${error.message}`, 'failed');
      return false;
    }
    if (this.dirty()) this.forget();
    this.list();
    await this.open(name, { force: true });
    status(`created ${name}`, 'succeeded');
    return true;
  }
}
