// Where the widget finds its .wasm: beside the module (the build copies it there), unless
// the host says otherwise (window.FaceWarpConfig = { wasmUrl } before loading the script,
// or the wasm-url attribute on the first <face-warp>).
//
// The built module names the file as `new URL("facewarp_core_bg.wasm", import.meta.url)`, a
// literal a host's bundler (Vite, webpack, Parcel) sees when it bundles the npm package, so
// it emits the .wasm beside its own output (measured: without it a Vite build of a page
// importing `facewarp/widget` left the .wasm out, and the widget failed to load it). Split
// here so that the widget's own build leaves it alone: in its library mode every asset a
// literal names is inlined as base64 (the 533 KB module would ride inside face-warp.js); the
// pieces join again when the build folds constants (scripts/copy-widget-wasm.mjs checks).

export function defaultWasm(): string | ArrayBuffer {
  return new URL('facewarp_core_bg' + '.wasm', import.meta.url).href;
}
