// The jobs the buttons start (Simulate, Build, Flash / deploy) and what the page says
// of them: the status line running, then succeeded or failed with the cause in words
// (a command's last error line), every line in the log tab.
import { log, selectTab, status } from './stage.js';

const $ = (id) => document.getElementById(id);

// the last error line of a command's output, as the cause of its failure
function causeOf(lines, fallback) {
  const errors = lines.filter((l) => l.stream === 'err' && l.line.trim());
  const said = errors.filter((l) => /error/i.test(l.line));
  const line = (said.length ? said[said.length - 1] : errors[errors.length - 1])?.line;
  return line ? line.replace(/^colc: error: /, '') : fallback;
}

export class Jobs {
  // hooks: ask(kind, payload, onLine), text(), files (Files), name(), sim() (Simulation)
  constructor(hooks) { this.hooks = hooks; }

  async simulate() {
    const { ask } = this.hooks;
    status('Simulate: running…', 'running');
    document.body.dataset.sim = 'running';
    const scenario = $('scenario').value || null;
    const fleet = $('fleet').checked;
    const result = await ask('simulate', { text: this.hooks.text(), scenario,
      target: $('target').value || null, duration_ms: Number($('duration').value) * 1000 || undefined, fleet });
    log(`colc sim ${this.hooks.name()}${scenario ? ` --scenario ${scenario}` : ''}${fleet ? ' --fleet' : ''}`, 'out', true);
    for (const s of result.skipped || []) log(`${s.config} (${s.kind}) is not simulated: ${s.reason}`, 'err');
    selectTab('sim');
    if (result.kind === 'error' || !result.ok) {
      document.body.dataset.sim = 'failed';
      const messages = result.error ? [result.error]
        : (result.diagnostics || []).map((d) => `${d.line ? `${d.line}:${d.col}: ` : ''}${d.message}`);
      if (result.message) messages.push(result.message);
      log(messages.join('\n'), 'err');
      status(`Simulate failed: ${messages[0] || 'no robot could run'}`, 'failed');
      this.hooks.sim().load({ runs: [], skipped: result.skipped || [], arena: null, fleet: false });
      return;
    }
    const failed = result.runs.filter((r) => r.failure.length);
    for (const run of result.runs) log(`${run.label}: ${run.events.length} events, ended ${run.end[1]} at ${run.end[0]} ms`);
    for (const run of failed) log(`${run.label}: ${run.failure.map((d) => d.message).join('; ')}`, 'err');
    const skipped = (result.skipped || []).map((s) => s.config);
    if (failed.length) status(`Simulate: ${failed[0].label} failed: ${failed[0].failure[0].message}`, 'failed');
    else {
      status(`Simulate succeeded: ${result.runs.length} robot(s)` +
        `${skipped.length ? `; not simulated: ${skipped.join(', ')} (see the simulator)` : ''}`, 'succeeded');
    }
    this.hooks.sim().load(result);
  }

  async run(kind) {
    const { ask, files } = this.hooks;
    if (!(await files.save())) return;
    const what = kind === 'build' ? 'Build' : 'Flash';
    log(`colc ${kind} ${this.hooks.name()}`, 'out', true);
    status(`${what}: running…`, 'running');
    document.body.dataset.job = 'running';
    const lines = [];
    const result = await ask(kind, { target: $('target').value || null, port: $('port').value || null,
      host: $('host').value || null, compile: $('compile').checked },
    (line) => { lines.push(line); log(line.line, line.stream); });
    if (result.kind === 'error') {
      log(result.error, 'err');
      status(`${what} failed: ${result.error}`, 'failed');
      document.body.dataset.job = 'failed';
      return;
    }
    log(`colc ${kind}: ${result.status === 0 ? 'done' : `failed (exit status ${result.status})`}`);
    if (result.status === 0) status(`${what} succeeded${kind === 'build' ? ': the programs are in build/' : ''}`, 'succeeded');
    else status(`${what} failed: ${causeOf(lines, `exit status ${result.status}`)}`, 'failed');
    document.body.dataset.job = result.status === 0 ? 'done' : 'failed';
  }
}
