// Loads the wasm core in Node (CLI, Vitest). Node's fetch refuses file:// URLs, so the
// module bytes are read from disk and instantiated synchronously.
import { existsSync, readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';

const wasmUrl = new URL('./pkg/facewarp_core_bg.wasm', import.meta.url);

let instances = 0;

/**
 * The generated bindings plus `memory`, the module's WebAssembly.Memory. `fresh`: a new
 * instance with its own memory (the benchmark measures each case's memory on its own);
 * otherwise the one shared instance.
 * @param {{ fresh?: boolean }} [opts]
 * @returns {Promise<typeof import('./pkg/facewarp_core.js') & { memory: WebAssembly.Memory }>}
 */
export async function loadCoreNode(opts = {}) {
  if (!existsSync(fileURLToPath(wasmUrl))) {
    const err = new Error('the wasm core is not built: run `npm run build:wasm` first');
    err.code = 'WASM_NOT_BUILT';
    throw err;
  }
  const core = await import(opts.fresh ? `./pkg/facewarp_core.js?instance=${++instances}` : './pkg/facewarp_core.js');
  const exports = core.initSync({ module: readFileSync(wasmUrl) });
  return { ...core, memory: exports.memory };
}
