// The app's first moments, in a script of its own that the built page names first (an
// `async` module, run the moment it arrives: scripts/vite-preload.mjs), before the rest of
// the app's code has come and been evaluated: the sample's files asked for and read, the
// engine fetched and compiled, the first render worker started. It imports nothing, so
// nothing holds it back: when it imported small modules the other pages' scripts share
// (each then a chunk of its own), it waited for them, behind the page's first style and
// layout, and ran at 227 ms after navigation where it had arrived at 75 (a trace of a fresh
// visit). The app (main.ts) imports it first, so it is the same module and runs once; on
// the dev server it simply runs first. What fails here is said by the app: `sample-files.ts`
// asks again for a file whose request failed, and a failed compile reaches `loadCore`, whose
// message says the engine could not be loaded (the workers are given the URL instead).
// Measured, fresh visits in ABBA order: see docs/PERFORMANCE.md ("the boot script").

/** The sample's recipe, beside the page (public/samples/). */
const SAMPLE_RECIPE = 'samples/astronaut.recipe.json';
/** The photo the sample recipe names (its `image.src`), beside it. */
export const SAMPLE_PHOTO = 'astronaut.png';

/** A file of this site as it came: its HTTP status, and its body (null: it did not come,
 * the status says why). */
export interface FileRead<T> {
  status: number;
  body: T | null;
}

/** `url` fetched once, its body read by `as` (a Blob, or text) as it comes. */
export async function readOnce<T>(url: URL, as: (r: Response) => Promise<T>, get: (u: URL) => Promise<Response> = fetch): Promise<FileRead<T>> {
  const r = await get(url);
  return { status: r.status, body: r.ok ? await as(r) : null };
}

/** Where the sample's files are: beside the page, wherever the app is served from. */
export function sampleUrls(): { recipe: URL; photo: URL } {
  const recipe = new URL(SAMPLE_RECIPE, document.baseURI);
  return { recipe, photo: new URL(SAMPLE_PHOTO, recipe) };
}

const urls = sampleUrls();
/** The sample's files, asked for now (taken once, by `sample-files.ts`). */
export const earlySample = {
  recipe: readOnce(urls.recipe, (r) => r.text()),
  photo: readOnce(urls.photo, (r) => r.blob()),
};
earlySample.recipe.catch(() => {});
earlySample.photo.catch(() => {});

/** The engine's wasm, as the build emits it (hashed, beside this script): the file
 * `core/wasm-url.ts` names for the other pages, named here without importing it (it is
 * shared with them, so it would come as a chunk this script waited for). */
const wasmUrl = new URL('../core/pkg/facewarp_core_bg.wasm', import.meta.url).href;

/** The engine compiled from `url` (streamed as it downloads when the server says it is
 * wasm): what the page instantiates and hands its render workers, so the engine is compiled
 * once, not once per thread (on two cores, the page's compile and the worker's competed at
 * start-up). */
async function compileEngine(url: string): Promise<WebAssembly.Module> {
  const res = await fetch(url);
  if (!res.ok) throw new Error(`could not fetch ${url} (HTTP ${res.status})`);
  const streamed = typeof WebAssembly.compileStreaming === 'function' && res.headers.get('Content-Type')?.startsWith('application/wasm');
  return streamed ? WebAssembly.compileStreaming(res) : WebAssembly.compile(await res.arrayBuffer());
}

/** The engine: its URL and its compile, begun now (main.ts hands both to the workers). */
export const engine = { url: wasmUrl, compiled: compileEngine(wasmUrl) };
engine.compiled.catch(() => {});

// The app's first render worker, started now, so its thread, its script and its engine are
// on their way while the rest of the app comes and is evaluated (measured, alternated fresh
// visits: the worker ready 285–302 ms after navigation against 311–317 made in `main`).
// Bundled beside the app by Vite (its export code loads on export). Only the app imports
// this module: one the widget imports must not name the app's worker, or the widget's
// bundle would carry it.
const start = () => new Worker(new URL('../worker/render.worker.ts', import.meta.url), { type: 'module' });

let early: Worker | null = start();

/** A render worker: the one started early the first time, a new one after that (the pool's
 * other workers, a restart after a crash). */
export function appWorker(): Worker {
  const w = early ?? start();
  early = null;
  return w;
}

// Then the page's thread is let go for a moment before the rest of the app is evaluated (one
// long task): the worker's start goes on meanwhile instead of after it. Measured, 14 fresh
// visits to each build alternated, left alone while they boot: the worker ready 180 → 138 ms
// after the app's script started, the first frame 308 → 247 ms after it (584 → 543 ms after
// navigation, in a slow hour).
await new Promise((go) => setTimeout(go, 0));
