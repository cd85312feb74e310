// Bundles the player/picker into one self-contained page: three.js (from node_modules), the morph
// reader and the app are inlined, so nothing is fetched at view time but the data files.
// usage: node build.mjs OUTPUT.html
import { readFileSync, writeFileSync, renameSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const output = process.argv[2];
if (!output) { console.error('usage: node build.mjs OUTPUT.html'); process.exit(2); }
const read = (...p) => readFileSync(join(here, ...p), 'utf8');
let three;
try {
  three = read('node_modules', 'three', 'build', 'three.min.js');
} catch {
  console.error('viewer/build.mjs: three.js is not installed (run npm ci in viewer/, or scripts/setup)');
  process.exit(1);
}
const morph = read('src', 'morph.js').replace(/^export /gm, '');
const app = read('src', 'app.js');
const guard = (code) => code.replaceAll('</script', '<\\/script');
const page = read('src', 'page.html')
  .replace('/*THREE*/', () => guard(three))
  .replace('/*APP*/', () => guard(morph + '\n' + app));
writeFileSync(output + '.tmp', page);
renameSync(output + '.tmp', output);
