// The page's side of decoding: `decodePhoto` is `loadPhoto` run in a worker of its own
// (photo/decode.worker.ts), started on the first big photo and kept; a photo of at most
// IN_PAGE_PIXELS (its header says) is decoded here, where it is quicker than starting a
// worker (the sample at start: 0.2 s sooner to the first frame) and blocks the page for
// well under a long task. Where the page cannot start the worker (no module workers, a
// policy that refuses it), every photo is decoded here. Errors arrive with their codes, as
// `loadPhoto` throws them.
import { FacewarpError, type ErrorCode } from '../errors.ts';
import { DEFAULT_WORKING_SIZE, loadPhoto, readHead, readSize, sniff, type LoadedPhoto } from './decode.ts';
import type { DecodeReply, DecodeRequest } from './decode.worker.ts';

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

let worker: Worker | null = null;
/** The worker could not start here: decode on the page from now on. */
let inPage = typeof Worker === 'undefined' || typeof OffscreenCanvas === 'undefined';
let nextId = 1;
const pending = new Map<number, { resolve(p: LoadedPhoto): void; reject(e: unknown): void; request: DecodeRequest }>();

function start(): Worker {
  const w = new Worker(new URL('./decode.worker.ts', import.meta.url), { type: 'module' });
  w.onmessage = (ev: MessageEvent<DecodeReply>) => {
    const m = ev.data;
    const job = pending.get(m.id);
    if (!job) return;
    pending.delete(m.id);
    if ('photo' in m) job.resolve(m.photo);
    else job.reject(new FacewarpError(m.error.code as ErrorCode, m.error.message));
  };
  // The worker did not load (or died): what it had is decoded here instead.
  w.onerror = (ev) => {
    ev.preventDefault();
    inPage = true;
    w.terminate();
    if (worker === w) worker = null;
    const jobs = [...pending.values()];
    pending.clear();
    for (const j of jobs) loadPhoto(j.request.file, j.request.name, j.request.workingSize).then(j.resolve, j.reject);
  };
  return w;
}

/** Decode `file` to RGBA with its long side at most `workingSize` px, off the page's thread. */
export async function decodePhoto(file: Blob, name: string, workingSize = DEFAULT_WORKING_SIZE): Promise<LoadedPhoto> {
  if (inPage) return loadPhoto(file, name, workingSize);
  const head = await smallHead(file);
  if (head) return loadPhoto(file, name, workingSize, head);
  try {
    worker ??= start();
  } catch {
    inPage = true;
    return loadPhoto(file, name, workingSize);
  }
  const request: DecodeRequest = { id: nextId++, file, name, workingSize };
  const w = worker;
  return new Promise<LoadedPhoto>((resolve, reject) => {
    pending.set(request.id, { resolve, reject, request });
    w.postMessage(request);
  });
}
