// The example page is built with the app, where the .wasm gets a hashed name: tell the
// widget where it is, as any host that moves the file would (before the widget loads).
import wasmUrl from './core/wasm-url.ts';

(globalThis as { FaceWarpConfig?: { wasmUrl?: string } }).FaceWarpConfig = { wasmUrl };
