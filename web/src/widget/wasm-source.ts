// Where the widget finds its .wasm: beside the module (the build copies it there), unless
// the host says otherwise (window.FaceWarpConfig = { wasmUrl } before loading the script,
// or the wasm-url attribute on the first <face-warp>).
const WASM_FILE = 'facewarp_core_bg.wasm';

export function defaultWasm(): string | ArrayBuffer {
  // A variable, not a literal: the bundler must not inline the file into the module.
  return new URL(WASM_FILE, import.meta.url).href;
}
