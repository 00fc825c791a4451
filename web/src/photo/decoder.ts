// The page's side of decoding: `decodePhoto` is `loadPhoto` run in a worker of its own
// (photo/decode.worker.ts), started on the first photo and kept; where the page cannot
// start it (no module workers, a policy that refuses it), the photo is decoded here as
// before. Errors arrive with their codes, as `loadPhoto` throws them.
import { FacewarpError, type ErrorCode } from '../errors.ts';
import { DEFAULT_WORKING_SIZE, loadPhoto, type LoadedPhoto } from './decode.ts';
import type { DecodeReply, DecodeRequest } from './decode.worker.ts';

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
export function decodePhoto(file: Blob, name: string, workingSize = DEFAULT_WORKING_SIZE): Promise<LoadedPhoto> {
  if (inPage) return loadPhoto(file, name, workingSize);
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
