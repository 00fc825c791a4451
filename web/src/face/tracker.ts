// The page's side of following a face in camera frames: the newest frame wins. A frame goes
// to the face model's worker (a worker of its own, apart from Find face's) only when the last
// one has been answered; the frame sent then is the camera's newest, so nothing queues and
// the delay from the camera to its landmarks stays one model run.
import { FacewarpError } from '../errors.ts';
import type { DetectReply, DetectRequest } from './detect.worker.ts';
import { modelBase } from './finder.ts';
import type { Tracked } from './track.ts';

export interface TrackedFrame extends Tracked {
  /** When the camera frame was captured (performance.now() time). */
  capturedAt: number;
  /** The camera frame's size. */
  width: number;
  height: number;
}

export class LiveTracker {
  private worker: Worker | null = null;
  private busy = false;
  private wanted = false;
  private reset = true;
  private id = 1;
  private source: (() => { frame: Promise<ImageBitmap>; capturedAt: number } | null) | null = null;

  constructor(
    private readonly onFrame: (f: TrackedFrame) => void,
    private readonly onError: (e: FacewarpError) => void,
  ) {}

  /** A new camera frame is there: it is sent now if the model is free, else when it is. */
  offer(grab: () => { frame: Promise<ImageBitmap>; capturedAt: number } | null): void {
    this.source = grab;
    this.wanted = true;
    if (!this.busy) void this.next();
  }

  /** Look for the face anew (a new neutral, the camera restarted). */
  lose(): void {
    this.reset = true;
  }

  private async next(): Promise<void> {
    const grab = this.source;
    if (!grab || !this.wanted) return;
    this.wanted = false;
    const got = grab();
    if (!got) return;
    this.busy = true;
    let frame: ImageBitmap;
    try {
      frame = await got.frame;
    } catch {
      // The video had no frame to give (it is starting or stopping): wait for the next.
      this.busy = false;
      return;
    }
    if (!this.source) {
      frame.close();
      this.busy = false;
      return;
    }
    this.worker ??= this.start();
    const id = this.id++;
    const w = this.worker;
    const { width, height } = frame;
    const done = new Promise<Tracked | null>((resolve) => {
      const on = (ev: MessageEvent<DetectReply>) => {
        if (ev.data.id !== id) return;
        w.removeEventListener('message', on);
        if ('tracked' in ev.data) resolve(ev.data.tracked);
        else {
          if ('error' in ev.data) this.onError(new FacewarpError('ERROR', `the face could not be followed (${ev.data.error})`));
          resolve(null);
        }
      };
      w.addEventListener('message', on);
    });
    w.postMessage({ id, kind: 'track', frame, base: modelBase(), reset: this.reset } satisfies DetectRequest, [frame]);
    this.reset = false;
    const tracked = await done;
    this.busy = false;
    if (!this.source) return;
    if (tracked) this.onFrame({ ...tracked, capturedAt: got.capturedAt, width, height });
    if (this.wanted) void this.next();
  }

  private start(): Worker {
    const w = new Worker(new URL('./detect.worker.ts', import.meta.url), { type: 'module' });
    w.addEventListener('error', (ev) => {
      this.stop();
      this.onError(new FacewarpError('WORKER_FAILED', `the face model could not run (${ev.message || 'its worker did not start'})`));
    });
    return w;
  }

  /** Stop: no more frames are sent; the worker ends. */
  stop(): void {
    this.source = null;
    this.wanted = false;
    this.busy = false;
    this.worker?.terminate();
    this.worker = null;
    this.reset = true;
  }
}
