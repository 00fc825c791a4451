import { defineConfig } from 'vite';

// Step 1 of the single-file widget: the render worker as one ES module, to be embedded as text.
export default defineConfig({
  root: 'web',
  publicDir: false,
  build: {
    outDir: '../dist/.worker-inline',
    emptyOutDir: true,
    target: 'es2022',
    lib: { entry: 'src/worker/widget.worker.ts', formats: ['es'], fileName: () => 'widget.worker.js' },
  },
});
