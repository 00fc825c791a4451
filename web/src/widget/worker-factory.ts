// The widget's render worker, emitted beside the widget module by the build (the bundler
// finds it by the `new Worker(new URL(…, import.meta.url))` below and writes the built
// file's URL there; `Worker` here is `AnyOriginWorker`).
//
// A page may load the widget from another origin (a CDN, a static host of its own): a
// worker cannot be started from another origin's URL (the browser throws a SecurityError),
// so there it starts from a blob: URL of the page's own, whose one line imports the worker's
// module from where it lies. That import is fetched in CORS mode, as the widget's own module
// was (a module script from another origin needs the same headers); inside, the worker's
// assets (the .wasm) still resolve beside it. The page's Content-Security-Policy must then
// allow `worker-src blob: <that origin>` (a module worker's imports are worker requests).
import { FacewarpError } from '../errors.ts';

/** A module worker started from `url` where this page may start one, else through a blob:
 * URL importing it (above). Errors say in the project's words what stopped it. */
class AnyOriginWorker extends Worker {
  /** Said if it fails before it answers (render client): the blob: URL needs the page's leave. */
  readonly cannotStart?: string;

  constructor(url: URL, options: WorkerOptions) {
    const here = url.origin === self.origin;
    const blobHint = `the widget was loaded from another site (${url.origin}), so its worker starts from a blob: URL importing the worker's file from there: this page's Content-Security-Policy must allow both (worker-src blob: ${url.origin}), and that site must send CORS headers for the file`;
    try {
      // (The blob is a line of text, one per worker started: not revoked, as the worker
      // fetches it after this constructor returns.)
      super(here ? url : URL.createObjectURL(new Blob([`import ${JSON.stringify(url.href)};\n`], { type: 'text/javascript' })), options);
    } catch (e) {
      const why = e instanceof Error ? e.message : String(e);
      throw new FacewarpError('WORKER_FAILED', `the widget's render worker could not be started: ${here ? `from ${url.href}` : blobHint} (${why})`);
    }
    if (!here) this.cannotStart = blobHint;
  }
}

export function createWorker(): Worker {
  const Worker = AnyOriginWorker;
  return new Worker(new URL('../worker/widget.worker.ts', import.meta.url), { type: 'module' });
}
