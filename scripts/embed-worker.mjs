// Step 2 of the single-file widget: wrap the bundled worker as a JS string module.
import { readFileSync, writeFileSync } from 'node:fs';
const code = readFileSync(new URL('../dist/.worker-inline/widget.worker.js', import.meta.url), 'utf8');
writeFileSync(new URL('../web/src/worker/pkg-worker-inline.js', import.meta.url), `export default ${JSON.stringify(code)};\n`);
