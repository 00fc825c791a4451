import { defineConfig } from 'vite';

// The widget as an ES module with its .wasm and worker beside it:
// dist/widget/face-warp.js (+ assets/). `FaceWarpConfig.wasmUrl` or `wasm-url` moves the .wasm.
export default defineConfig({
  root: 'web',
  publicDir: false,
  build: {
    outDir: '../dist/widget',
    emptyOutDir: true,
    target: 'es2022',
    assetsInlineLimit: 0,
    lib: { entry: 'src/widget/index.ts', formats: ['es'], fileName: () => 'face-warp.js' },
  },
  worker: { format: 'es' },
});
