// The page's side of Find face: sends the photo's pixels to the face worker, reports its
// progress, and cancels by ending the worker (a detection cannot be interrupted inside).
import { FacewarpError } from '../errors.ts';
import type { DetectedFace, Retry } from './detect.ts';
import type { DetectReply, DetectRequest } from './detect.worker.ts';

export interface FindJob {
  done: Promise<DetectedFace[] | null>;
  cancel(): void;
}

let worker: Worker | null = null;
let nextId = 1;

/** Where the model files are served: `face/` beside the page. */
export function modelBase(): string {
  return new URL('face/', document.baseURI).href;
}

/** Look for faces in `photo`; `done` is null if cancelled. The model loads once per worker. */
export function findFaces(photo: { width: number; height: number; data: Uint8ClampedArray }, onProgress: (done: number, total: number) => void, onRetry: (r: Retry) => void = () => {}): FindJob {
  worker ??= new Worker(new URL('./detect.worker.ts', import.meta.url), { type: 'module' });
  const w = worker;
  const id = nextId++;
  let settle: (v: DetectedFace[] | null) => void = () => {};
  let fail: (e: unknown) => void = () => {};
  const done = new Promise<DetectedFace[] | null>((resolve, reject) => {
    settle = resolve;
    fail = reject;
  });
  const stop = () => {
    w.removeEventListener('message', onMessage);
    w.removeEventListener('error', onError);
  };
  const onMessage = (ev: MessageEvent<DetectReply>) => {
    const m = ev.data;
    if (m.id !== id) return;
    if ('progress' in m) onProgress(m.progress.done, m.progress.total);
    else if ('retry' in m) onRetry(m.retry);
    else {
      stop();
      if ('faces' in m) settle(m.faces);
      else if ('error' in m) fail(new FacewarpError('ERROR', m.error));
    }
  };
  const onError = (ev: ErrorEvent) => {
    stop();
    worker = null;
    fail(new FacewarpError('WORKER_FAILED', `the face model could not run (${ev.message || 'its worker did not start'})`));
  };
  w.addEventListener('message', onMessage);
  w.addEventListener('error', onError);
  const rgba = new Uint8Array(photo.data).buffer;
  w.postMessage({ id, width: photo.width, height: photo.height, rgba, base: modelBase() } satisfies DetectRequest, [rgba]);
  return {
    done,
    cancel: () => {
      stop();
      w.terminate();
      if (worker === w) worker = null;
      settle(null);
    },
  };
}
