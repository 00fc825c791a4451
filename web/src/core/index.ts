// The browser's door to the wasm core: the only TypeScript module that imports the
// generated package. Everything else imports from here.
import init, { GifEncoder, Recipe, Warper, gifDelay, methodNames, type RenderInfo } from './pkg/facewarp_core.js';

export { GifEncoder, Recipe, Warper, gifDelay, methodNames };
export type { RenderInfo };

/** An error thrown by the core: a JS Error with a stable `code` (and `field` for recipes). */
export interface CoreError extends Error {
  code: string;
  field?: string;
}

export function isCoreError(e: unknown): e is CoreError {
  return e instanceof Error && typeof (e as Partial<CoreError>).code === 'string';
}

/** Where the .wasm comes from: its URL, or its bytes (single-file builds carry them inline). */
export type WasmSource = string | URL | ArrayBuffer | Uint8Array;

let ready: Promise<void> | null = null;
let memory: WebAssembly.Memory | null = null;

/** Bytes of the module's memory (0 before it loaded). */
export function wasmMemoryBytes(): number {
  return memory?.buffer.byteLength ?? 0;
}

/** Load and instantiate the wasm module once. */
export function loadCore(source: WasmSource): Promise<void> {
  ready ??= init({ module_or_path: source instanceof Uint8Array ? source.slice().buffer : source }).then(
    (exports) => {
      memory = exports.memory;
    },
    (e: unknown) => {
      ready = null;
      const why = e instanceof Error ? e.message : String(e);
      const err = new Error(`the warp engine (WebAssembly) could not be loaded: ${why}`) as CoreError;
      err.code = 'WASM_LOAD_FAILED';
      throw err;
    },
  );
  return ready;
}
