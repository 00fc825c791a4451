// The widget's render worker, emitted beside the widget module by the build (the bundler
// finds it by the `new Worker(new URL(…, import.meta.url))` below and writes the built
// file's URL there; `Worker` here is `AnyOriginWorker`).
//
// A page may load the widget from another origin (a CDN, a static host of its own), or be
// a sandboxed frame with no origin of its own: a worker cannot be started from another
// origin's URL (the browser throws a SecurityError), so there it starts from a blob: URL of
// the page's own that imports the worker's module from where it lies (worker-start.ts).
// That import is fetched in CORS mode, as the widget's own module was (a module script from
// another origin needs the same headers); inside, the worker's assets (the .wasm) still
// resolve beside it. The page's Content-Security-Policy must then allow `worker-src blob:
// <that origin>` (a module worker's imports are worker requests).
import { FacewarpError } from '../errors.ts';
import { blobWorker, opaqueOrigin } from './worker-start.ts';

/** What stops a worker started through a blob: URL importing `url`, said if it fails
 * before it answers (render client). */
function blobHint(url: URL): string {
  return opaqueOrigin()
    ? `this page has no origin of its own (a sandboxed iframe without allow-same-origin), so the widget's files count as another site's: the site serving ${url.origin} must send CORS headers (Access-Control-Allow-Origin) for them, and the page's Content-Security-Policy, if it has one, must allow blob: workers`
    : `the widget was loaded from another site (${url.origin}), so its worker starts from a blob: URL importing the worker's file from there: this page's Content-Security-Policy must allow both (worker-src blob: ${url.origin}), and that site must send CORS headers for the file`;
}

/** A module worker started from `url` where this page may start one, else through a blob:
 * URL importing it (above). Errors say in the project's words what stopped it. */
function AnyOriginWorker(url: URL, options: WorkerOptions): Worker & { cannotStart?: string } {
  const here = url.origin === self.origin;
  try {
    if (here) return new Worker(url, options);
    return Object.assign(blobWorker(url.href), { cannotStart: blobHint(url) });
  } catch (e) {
    const why = e instanceof Error ? e.message : String(e);
    throw new FacewarpError('WORKER_FAILED', `the widget's render worker could not be started: ${here ? `from ${url.href}` : blobHint(url)} (${why})`);
  }
}

export function createWorker(): Worker {
  // (Called with `new` so the bundler sees `new Worker(new URL(…))`; a constructor
  // function returning an object gives that object.)
  const Worker = AnyOriginWorker as unknown as new (url: URL, options: WorkerOptions) => Worker;
  return new Worker(new URL('../worker/widget.worker.ts', import.meta.url), { type: 'module' });
}
