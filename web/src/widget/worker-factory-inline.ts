// Single-file build: the worker's code travels inside the module and starts from a blob:
// URL (allowed by `worker-src blob:`; data: URLs are not); from a page with an opaque
// origin, through a classic worker importing that blob (worker-start.ts).
import code from '../worker/pkg-worker-inline.js';
import { blobWorker, opaqueOrigin } from './worker-start.ts';

export function createWorker(): Worker {
  const url = URL.createObjectURL(new Blob([code], { type: 'text/javascript' }));
  return opaqueOrigin() ? blobWorker(url) : new Worker(url, { type: 'module' });
}
