// Types for `import { loadCoreNode } from 'facewarp'` (Node): the wasm core's bindings.
import type * as Core from './pkg/facewarp_core.js';

export type FacewarpCore = typeof Core & { memory: WebAssembly.Memory };

/** The wasm core in Node: the generated bindings (Warper, Recipe, Morph, GifEncoder,
 * methodList, filterList, …) with the module instantiated. `fresh`: a new instance with
 * its own memory. Throws `WASM_NOT_BUILT` if the wasm is missing. */
export declare function loadCoreNode(opts?: { fresh?: boolean }): Promise<FacewarpCore>;
