import { fileURLToPath } from 'node:url';
import { defineConfig } from 'vite';
import { offline } from './scripts/vite-offline.mjs';
import { preloadEngine } from './scripts/vite-preload.mjs';

const here = (p: string) => fileURLToPath(new URL(p, import.meta.url));

// The strict policy the widget must work under (and the app does too): `vite preview`
// serves the build with it, and the end-to-end tests check both pages against it.
export const STRICT_CSP = "default-src 'self'; script-src 'self' 'wasm-unsafe-eval'; worker-src 'self' blob:";

// The app lives in web/; public/ holds the sample photo and its recipe, served as-is.
export default defineConfig({
  root: 'web',
  // Relative URLs in the build: the app works from any folder of a site, not only its root.
  base: './',
  publicDir: '../public',
  build: {
    outDir: '../dist',
    emptyOutDir: true,
    target: 'es2022',
    // The face model chunk (face-api with tfjs, ~1.3 MB) is large by nature and loaded only
    // when someone presses Find face.
    chunkSizeWarningLimit: 1400,
    rollupOptions: {
      // The app's boot script is an entry of its own, so the page can name it first
      // (scripts/vite-preload.mjs).
      input: { main: here('./web/index.html'), embed: here('./web/embed.html'), boot: here('./web/src/app/boot.ts') },
    },
  },
  worker: { format: 'es' },
  // The dev server pre-bundles the packages the app loads lazily (in its workers, on Find
  // face or an export) at start: found later, they make it re-bundle and reload the page
  // mid-session.
  optimizeDeps: { include: ['@vladmandic/face-api', 'mediabunny', 'fflate'] },
  // dist/sw.js: the app opens and works offline (web/src/offline/sw.js).
  // The boot script first, and the engine's wasm asked for beside the scripts (scripts/vite-preload.mjs).
  plugins: [offline({ publicDir: here('./public'), source: here('./web/src/offline/sw.js') }), preloadEngine()],
  server: {
    host: '127.0.0.1',
    port: 5173,
    strictPort: true,
  },
  preview: {
    host: '127.0.0.1',
    port: 4173,
    strictPort: true,
    headers: { 'Content-Security-Policy': STRICT_CSP },
    // No CORS headers: the tests use this server as "another site" whose photos may not be read.
    cors: false,
  },
});
