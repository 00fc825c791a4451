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

/** Load and instantiate the wasm module once. A URL is fetched here, so that a file that is
 * not there (a host that answers 404, or a web page in its place) is said as such, not as
 * the engine's "expected magic word" (the widget's .wasm left behind by a host's build). */
export function loadCore(source: WasmSource): Promise<void> {
  ready ??= (async () => {
    let input: WasmSource | Response = source instanceof Uint8Array ? source.slice().buffer : source;
    const url = typeof source === 'string' || source instanceof URL ? new URL(source, self.location.href).href : null;
    if (url) {
      const res = await fetch(url).catch((e: unknown) => {
        throw new Error(`${url} could not be fetched (${e instanceof Error ? e.message : String(e)}: offline, blocked by this page's Content-Security-Policy (connect-src), or on another site that sends no CORS headers)`);
      });
      if (!res.ok) throw new Error(`${url} answered HTTP ${res.status}: the .wasm is not there (FaceWarpConfig.wasmUrl or the wasm-url attribute names where it is)`);
      input = res;
      // A web page where the .wasm should be (a host's fallback page for a missing file), or
      // the .wasm sent as if it were one (its bytes then tell).
      if (/^text\/html/i.test(res.headers.get('Content-Type') ?? '')) {
        const bytes = await res.arrayBuffer();
        const magic = new Uint8Array(bytes, 0, Math.min(4, bytes.byteLength));
        if (magic.join() !== '0,97,115,109') throw new Error(`${url} answered with a web page, not the .wasm: the file is not there (FaceWarpConfig.wasmUrl or the wasm-url attribute names where it is)`);
        input = bytes;
      }
    }
    try {
      return await init({ module_or_path: input });
    } catch (e) {
      const why = e instanceof Error ? e.message : String(e);
      throw new Error(/magic word/.test(why) ? `${url ?? 'the file given'} is not the engine's .wasm: it does not start as WebAssembly does (a web page or another file in its place?)` : why);
    }
  })().then(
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
