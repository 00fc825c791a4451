// The page's side of the render worker: a promise per request, in order, and
// latest-wins rendering (while a drag streams poses, stale ones are dropped, never queued).
import type { ExportJob, ExportResult, FrameResult, MeshInfo, Request, Response, WarpConfig, WireError } from './protocol.ts';

export class RenderError extends Error {
  constructor(readonly wire: WireError) {
    super(wire.message);
  }
  get code(): string {
    return this.wire.code;
  }
}

type Pending = { resolve: (r: Response) => void; progress?: (p: number) => void };
type WithoutId<T> = T extends unknown ? Omit<T, 'id'> : never;

export class RenderClient {
  private worker: Worker;
  private nextId = 1;
  private pending = new Map<number, Pending>();
  private renderBusy = false;
  private queued: { positions: Float64Array; preview: boolean; resolve: (f: FrameResult | null) => void; reject: (e: unknown) => void } | null = null;

  constructor() {
    this.worker = new Worker(new URL('./render.worker.ts', import.meta.url), { type: 'module' });
    this.worker.onmessage = (ev: MessageEvent<Response>) => {
      const p = this.pending.get(ev.data.id);
      if ('progress' in ev.data) {
        p?.progress?.(ev.data.progress);
        return;
      }
      this.pending.delete(ev.data.id);
      p?.resolve(ev.data);
    };
  }

  private call(req: WithoutId<Request>, transfer: Transferable[] = [], progress?: (p: number) => void, id = this.nextId++): Promise<Extract<Response, { ok: true }>> {
    return new Promise((resolve) => {
      this.pending.set(id, { resolve, progress });
      this.worker.postMessage({ ...req, id }, transfer);
    }).then((r) => {
      const res = r as Response;
      if ('progress' in res) throw new Error('unexpected progress message');
      if (!res.ok) throw new RenderError(res.error);
      return res;
    });
  }

  /**
   * Export the animation in the worker. Resolves to null if cancelled. `cancel()` on the
   * returned handle stops it between two frames.
   */
  exportAnimation(job: ExportJob, progress: (p: number) => void): { done: Promise<ExportResult | null>; cancel: () => void } {
    const id = this.nextId++;
    const done = this.call({ type: 'export', job }, [], progress, id).then((r) => (r.cancelled ? null : r.exported!));
    return { done, cancel: () => void this.call({ type: 'cancel', target: id }) };
  }

  async setPhoto(width: number, height: number, rgba: Uint8ClampedArray): Promise<void> {
    const copy = new Uint8Array(rgba).buffer;
    await this.call({ type: 'photo', width, height, rgba: copy }, [copy]);
  }

  async configure(config: WarpConfig): Promise<MeshInfo> {
    const res = await this.call({ type: 'config', config });
    return (res as { mesh: MeshInfo }).mesh;
  }

  /** Render now (in order with other calls); for animation frames. */
  async render(positions: Float64Array, preview = false): Promise<FrameResult> {
    const res = await this.call({ type: 'render', positions, preview });
    return (res as { frame: FrameResult }).frame;
  }

  /**
   * Render the latest pose: if one is in flight, this replaces whatever was waiting
   * behind it (that caller gets null).
   */
  renderLatest(positions: Float64Array, preview: boolean): Promise<FrameResult | null> {
    return new Promise((resolve, reject) => {
      if (this.queued) this.queued.resolve(null);
      this.queued = { positions, preview, resolve, reject };
      this.pump();
    });
  }

  private pump(): void {
    if (this.renderBusy || !this.queued) return;
    const job = this.queued;
    this.queued = null;
    this.renderBusy = true;
    this.render(job.positions, job.preview)
      .then(job.resolve, job.reject)
      .finally(() => {
        this.renderBusy = false;
        this.pump();
      });
  }
}
