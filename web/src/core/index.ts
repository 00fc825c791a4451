// The browser's door to the wasm core: the only TypeScript module that imports the
// generated package. Everything else imports from here.
import init, { GifEncoder, Recipe, Warper, gifDelay, methodNames, type RenderInfo } from './pkg/facewarp_core.js';
import wasmUrl from './pkg/facewarp_core_bg.wasm?url';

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

let ready: Promise<void> | null = null;

/** Load and instantiate the wasm module once; `url` overrides where the .wasm file lives. */
export function loadCore(url: string | URL = wasmUrl): Promise<void> {
  ready ??= init({ module_or_path: url }).then(
    () => undefined,
    (e: unknown) => {
      ready = null;
      const err = new Error(`the warp engine (WebAssembly) could not be loaded: ${e instanceof Error ? e.message : String(e)}`) as CoreError;
      err.code = 'WASM_LOAD_FAILED';
      throw err;
    },
  );
  return ready;
}
