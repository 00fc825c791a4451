// The browser's door to the wasm core: the only TypeScript module that imports the
// generated package. Everything else imports from here.
import init, { GifEncoder, Recipe, Warper, filterList, gifDelay, methodList, scalePositions, type RenderInfo } from './pkg/facewarp_core.js';
import { FacewarpError } from '../errors.ts';
import type { FilterInfo, MethodInfo } from './methods.ts';

export { GifEncoder, Recipe, Warper, gifDelay, scalePositions };
export type { RenderInfo };
export type { FilterInfo, MethodInfo, MethodName } from './methods.ts';

/** Every warp method the core offers, in menu order (the core owns this list). */
export function methods(): MethodInfo[] {
  return methodList() as MethodInfo[];
}

/** The resampling filters, in menu order, the default marked (the core owns this list). */
export function filters(): FilterInfo[] {
  return filterList() as FilterInfo[];
}

/** Where the .wasm comes from: its URL, its bytes (single-file builds carry them inline), or
 * the module compiled already (by the page, handed to a worker; or to come). */
export type WasmSource = string | URL | ArrayBuffer | Uint8Array | WebAssembly.Module | Promise<WebAssembly.Module>;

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
      throw new FacewarpError('WASM_LOAD_FAILED', `the warp engine (WebAssembly) could not be loaded: ${why}`);
    },
  );
  return ready;
}
