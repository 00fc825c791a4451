// Single-file build: the worker's code travels inside the module and starts from a blob:
// URL (allowed by `worker-src blob:`; data: URLs are not).
import code from '../worker/pkg-worker-inline.js';

export function createWorker(): Worker {
  const url = URL.createObjectURL(new Blob([code], { type: 'text/javascript' }));
  return new Worker(url, { type: 'module' });
}
