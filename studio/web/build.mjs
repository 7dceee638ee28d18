// Builds the studio's page into commonlang/studio/static: one bundle (Blockly,
// CodeMirror and the page's code), its HTML and CSS, and Blockly's media files, so
// the Python package serves everything itself, offline. `npm ci && npm run build`
// gives the same files from the same package-lock.json; tests/studio checks that
// the committed bundle is what these sources build.
import { build } from 'esbuild';
import { cpSync, mkdirSync, rmSync, copyFileSync, readdirSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const out = process.argv[2] || join(here, '..', '..', 'commonlang', 'studio', 'static');

rmSync(out, { recursive: true, force: true });
mkdirSync(out, { recursive: true });
await build({
  entryPoints: [join(here, 'src', 'main.js')],
  bundle: true, minify: true, format: 'iife', target: 'es2020', legalComments: 'eof',
  outfile: join(out, 'studio.js'), logLevel: 'warning', charset: 'utf8',
});
copyFileSync(join(here, 'src', 'index.html'), join(out, 'index.html'));
copyFileSync(join(here, 'src', 'studio.css'), join(out, 'studio.css'));
const media = join(here, 'node_modules', 'blockly', 'media');
mkdirSync(join(out, 'media'));
for (const name of readdirSync(media).sort()) {
  if (!name.endsWith('.mp3') && !name.endsWith('.wav') && !name.endsWith('.ogg')) {
    cpSync(join(media, name), join(out, 'media', name));
  }
}
