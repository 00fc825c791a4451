// Loads the wasm core in Node (CLI, Vitest). Node's fetch refuses file:// URLs, so the
// module bytes are read from disk and instantiated synchronously.
import { existsSync, readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';

const wasmUrl = new URL('./pkg/facewarp_core_bg.wasm', import.meta.url);

/**
 * The generated bindings plus `memory`, the module's WebAssembly.Memory.
 * @returns {Promise<typeof import('./pkg/facewarp_core.js') & { memory: WebAssembly.Memory }>}
 */
export async function loadCoreNode() {
  if (!existsSync(fileURLToPath(wasmUrl))) {
    const err = new Error('the wasm core is not built: run `npm run build:wasm` first');
    err.code = 'WASM_NOT_BUILT';
    throw err;
  }
  const core = await import('./pkg/facewarp_core.js');
  const exports = core.initSync({ module: readFileSync(wasmUrl) });
  return { ...core, memory: exports.memory };
}
