// Find face's own worker: the face model (about 1.3 MB of code, 1 MB of weights) loads and
// runs here, never on the page's thread, so the page scrolls and answers while it looks.
// Cancel is the page ending this worker; the next Find face starts a new one.
import { detectFaces, type DetectedFace, type Retry } from './detect.ts';

export type DetectRequest = { id: number; width: number; height: number; rgba: ArrayBuffer; base: string };
export type DetectReply =
  | { id: number; progress: { done: number; total: number } }
  | { id: number; retry: Retry }
  | { id: number; faces: DetectedFace[] }
  | { id: number; error: string };

self.onmessage = async (ev: MessageEvent<DetectRequest>) => {
  const { id, width, height, rgba, base } = ev.data;
  const post = (m: DetectReply) => (self as unknown as Worker).postMessage(m);
  try {
    const faces = await detectFaces({ width, height, data: new Uint8Array(rgba) }, base, (done, total) => post({ id, progress: { done, total } }), (retry) => post({ id, retry }));
    post({ id, faces });
  } catch (e) {
    post({ id, error: e instanceof Error ? e.message : String(e) });
  }
};
