import { fileURLToPath } from 'node:url';
import { defineConfig } from 'vite';

// The widget as one file: the worker and the .wasm travel inside it (dist/widget/face-warp.single.js).
const here = (p: string) => fileURLToPath(new URL(p, import.meta.url));

export default defineConfig({
  root: 'web',
  publicDir: false,
  resolve: {
    alias: [
      { find: /^\.\/worker-factory\.ts$/, replacement: here('./web/src/widget/worker-factory-inline.ts') },
      { find: /^\.\/wasm-source\.ts$/, replacement: here('./web/src/widget/wasm-source-inline.ts') },
    ],
  },
  build: {
    outDir: '../dist/widget',
    emptyOutDir: false,
    target: 'es2022',
    assetsInlineLimit: Number.MAX_SAFE_INTEGER,
    lib: { entry: 'src/widget/index.ts', formats: ['es'], fileName: () => 'face-warp.single.js' },
  },
  worker: { format: 'es' },
});
