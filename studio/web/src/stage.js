// The stage on the right (the simulator, one tab per robot's generated program, the
// log, the first steps) and the status line under everything: what the studio is
// doing, whether the last job succeeded, and why it failed, in words, in red.
const $ = (id) => document.getElementById(id);

export function selectTab(name) {
  for (const tab of document.querySelectorAll('#tabs [data-tab]')) {
    const on = tab.dataset.tab === name;
    tab.classList.toggle('active', on);
    tab.setAttribute('aria-selected', String(on));
  }
  const program = name.startsWith('code:') ? name.slice(5) : null;
  for (const panel of document.querySelectorAll('#stage > .panel')) {
    const on = program ? panel.id === 'generated' : panel.id === (name === 'sim' ? 'panel-sim' : name);
    panel.classList.toggle('active', on);
  }
  for (const pane of document.querySelectorAll('#generated .program')) {
    pane.classList.toggle('active', pane.dataset.path === program);
  }
  document.body.dataset.tab = name;
}

export function wireTabs() {
  $('tabs').addEventListener('click', (event) => {
    const tab = event.target.closest('[data-tab]');
    if (tab) selectTab(tab.dataset.tab);
  });
  $('show-log').onclick = () => selectTab('log');
}

// state: running | succeeded | failed | errors (the program has errors) | idle
export function status(text, state = 'idle') {
  const line = $('status');
  line.textContent = text;
  line.title = text;
  line.dataset.state = state;
}

export function log(text, stream = 'out', fresh = false) {
  const box = $('log');
  if (fresh) box.textContent = '';
  box.textContent += `${text}\n`;
  box.scrollTop = box.scrollHeight;
  box.dataset.stream = stream;
}
