// The app's first render worker, started the moment the app's script starts: main.ts
// imports this module right after sample-files.ts, so the worker's thread, its script and
// its engine's wasm are on their way while the rest of the app is evaluated (measured,
// alternated fresh visits: the worker ready 285–302 ms after navigation against 311–317
// made in `main`; the first frame the same within the machine's spread).
// Bundled beside the app by Vite (its export code loads on export). Only the app imports
// this module: one the widget imports must not name the app's worker, or the widget's
// bundle would carry it.

const start = () => new Worker(new URL('../worker/render.worker.ts', import.meta.url), { type: 'module' });

let early: Worker | null = start();

// Then the page's thread is let go for a moment before the rest of the app is evaluated (one
// long task): the worker's start goes on meanwhile instead of after it. Measured, 14 fresh
// visits to each build alternated, left alone while they boot: the worker ready 180 → 138 ms
// after the app's script started, the first frame 308 → 247 ms after it (584 → 543 ms after
// navigation, in a slow hour).
await new Promise((go) => setTimeout(go, 0));

/** A render worker: the one started early the first time, a new one after that (the pool's
 * other workers, a restart after a crash). */
export function appWorker(): Worker {
  const w = early ?? start();
  early = null;
  return w;
}
