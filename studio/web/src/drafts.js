// Drafts: the text of every file with changes not yet saved, kept in the browser's
// storage as it is typed, so a reload, a crash or a closed tab loses nothing; the
// page offers a draft back when it opens its file. Storage belongs to the page's
// origin (host and port): a studio started on the same port finds its drafts.
const PREFIX = 'colc-studio:draft:';

function key(folder, name) { return `${PREFIX}${folder}\u0000${name}`; }

export function readDraft(folder, name) {
  try {
    const raw = localStorage.getItem(key(folder, name));
    const draft = raw ? JSON.parse(raw) : null;
    return draft && typeof draft.text === 'string' ? draft : null;
  } catch { return null; }
}

// `base` is the file's text the draft was made from: a draft equal to its file is none
export function keepDraft(folder, name, text, base) {
  try {
    if (text === base) localStorage.removeItem(key(folder, name));
    else localStorage.setItem(key(folder, name), JSON.stringify({ text, base, at: Date.now() }));
    return true;
  } catch { return false; }            // storage full or refused: the marker still says unsaved
}

export function dropDraft(folder, name) {
  try { localStorage.removeItem(key(folder, name)); } catch { /* nothing kept */ }
}

export function preference(name, fallback) {
  try { const v = localStorage.getItem(`colc-studio:${name}`); return v === null ? fallback : v; } catch { return fallback; }
}

export function setPreference(name, value) {
  try { localStorage.setItem(`colc-studio:${name}`, String(value)); } catch { /* not kept */ }
}
