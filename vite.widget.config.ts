import { defineConfig } from 'vite';

// The widget as an ES module with its worker and .wasm beside it: dist/widget/face-warp.js,
// face-warp.worker.js and facewarp_core_bg.wasm. Every asset resolves relative to the
// module (base './'), so the three files work from any folder of a host's site.
// `FaceWarpConfig.wasmUrl` or `wasm-url` moves the .wasm.
export default defineConfig({
  root: 'web',
  publicDir: false,
  base: './',
  build: {
    outDir: '../dist/widget',
    emptyOutDir: true,
    target: 'es2022',
    assetsInlineLimit: 0,
    lib: { entry: 'src/widget/index.ts', formats: ['es'], fileName: () => 'face-warp.js' },
  },
  worker: { format: 'es', rollupOptions: { output: { entryFileNames: 'face-warp.worker.js' } } },
});
