// The page's side of decoding: `decodePhoto` is `loadPhoto` run in a worker of its own
// (worker/decode.worker.ts), started on the first big photo and kept; a photo of at most
// IN_PAGE_PIXELS (its header says) is decoded here, where it is quicker than starting a
// worker (the sample at start: 0.2 s sooner to the first frame) and blocks the page for
// well under a long task. Where the page cannot start the worker (no module workers, a
// policy that refuses it), every photo is decoded here. Errors arrive with their codes, as
// `loadPhoto` throws them.
import { codeOf } from '../errors.ts';
import { RenderClient } from '../worker/client.ts';
import { DEFAULT_WORKING_SIZE, loadPhoto, readHead, readSize, sniff, type LoadedPhoto } from '../photo/decode.ts';

/** Photos up to this many pixels are decoded on the page. Measured here (noise PNGs, the
 * worst case for a decoder): opening a 768² photo on the page made no task of 50 ms or more,
 * a 1024² one a task of 52–62 ms; 640² keeps a margin for slower machines. */
export const IN_PAGE_PIXELS = 640 * 640;

/** The start of `file` (read once, for `loadPhoto` too) if its header says it is small
 * enough to decode on the page; else null. */
async function smallHead(file: Blob): Promise<Uint8Array | null> {
  try {
    const head = await readHead(file);
    const size = await readSize(file, head, sniff(head));
    return size && size.width * size.height <= IN_PAGE_PIXELS ? head : null;
  } catch {
    return null; // Whoever decodes it says what is wrong.
  }
}

/** The decode worker (the render workers' protocol, no engine), started on the first big
 * photo and kept. */
let client: RenderClient | null = null;
/** The worker could not start here: decode on the page from now on. */
let inPage = typeof Worker === 'undefined' || typeof OffscreenCanvas === 'undefined';

function start(): RenderClient {
  const w = new Worker(new URL('../worker/decode.worker.ts', import.meta.url), { type: 'module' });
  // (A worker that does not load says so to the client, which fails what it had: those are
  // decoded here instead. No console error for it: the page copes.)
  w.addEventListener('error', (ev) => ev.preventDefault());
  return new RenderClient(w, null, false);
}

/** Decode `file` to RGBA with its long side at most `workingSize` px, off the page's thread. */
export async function decodePhoto(file: Blob, name: string, workingSize = DEFAULT_WORKING_SIZE): Promise<LoadedPhoto> {
  if (inPage) return loadPhoto(file, name, workingSize);
  const head = await smallHead(file);
  if (head) return loadPhoto(file, name, workingSize, head);
  try {
    client ??= start();
  } catch {
    inPage = true;
    return loadPhoto(file, name, workingSize);
  }
  try {
    return await client.loadPhoto(file, name, workingSize);
  } catch (e) {
    // The worker stopped or never started: decode here from now on. The photo's own faults
    // (not an image, too big, damaged) come with their codes, as `loadPhoto` throws them.
    if (codeOf(e) !== 'WORKER_FAILED') throw e;
    inPage = true;
    client?.terminate();
    client = null;
    return loadPhoto(file, name, workingSize);
  }
}
