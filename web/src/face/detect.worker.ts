// The face model's own worker: the model (about 1.3 MB of code, 1 MB of weights) loads and
// runs here, never on the page's thread, so the page scrolls and answers while it looks.
// Two jobs: Find face on a photo (`find`), and following a face through camera frames
// (`track`, one frame at a time: the page sends the next only when this one is answered).
// Cancel is the page ending this worker; the next job starts a new one.
import { detectFaces, type DetectedFace, type Retry } from './detect.ts';
import { FaceTracker, type Tracked } from './track.ts';

export type DetectRequest =
  | { id: number; kind?: 'find'; width: number; height: number; rgba: ArrayBuffer; base: string }
  | { id: number; kind: 'track'; frame: ImageBitmap; base: string; reset?: boolean };
export type DetectReply =
  | { id: number; progress: { done: number; total: number } }
  | { id: number; retry: Retry }
  | { id: number; faces: DetectedFace[] }
  | { id: number; tracked: Tracked }
  | { id: number; error: string };

let tracker: FaceTracker | null = null;

self.onmessage = async (ev: MessageEvent<DetectRequest>) => {
  const m = ev.data;
  const post = (r: DetectReply) => (self as unknown as Worker).postMessage(r);
  try {
    if (m.kind === 'track') {
      tracker ??= new FaceTracker(m.base);
      if (m.reset) tracker.reset();
      try {
        post({ id: m.id, tracked: await tracker.track(m.frame) });
      } finally {
        m.frame.close();
      }
      return;
    }
    const faces = await detectFaces({ width: m.width, height: m.height, data: new Uint8Array(m.rgba) }, m.base, (done, total) => post({ id: m.id, progress: { done, total } }), (retry) => post({ id: m.id, retry }));
    post({ id: m.id, faces });
  } catch (e) {
    post({ id: m.id, error: e instanceof Error ? e.message : String(e) });
  }
};
