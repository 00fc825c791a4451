// The page's side of the render worker: a promise per request, in order, and
// latest-wins rendering (while a drag streams poses, stale ones are dropped, never queued).
import type { ExportJob, ExportResult, FrameResult, MeshInfo, RecipeSummary, Request, Response, WarpConfig, WireError } from './protocol.ts';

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

type Job = { positions: Float64Array; preview: boolean; resolve: (f: FrameResult | null) => void; reject: (e: unknown) => void };

/** The app's worker: bundled beside the app by Vite. */
export function appWorker(): Worker {
  return new Worker(new URL('./render.worker.ts', import.meta.url), { type: 'module' });
}

export class RenderClient {
  private nextId = 1;
  private pending = new Map<number, Pending>();
  private busy = new Set<number>();
  private queued = new Map<number, Job>();
  private ready: Promise<unknown>;

  /** `wasm`: the .wasm URL or bytes, handed to the worker once. */
  constructor(private readonly worker: Worker, wasm: string | ArrayBuffer) {
    this.ready = this.call({ type: 'init', wasm });
    this.worker.onerror = (ev) => {
      // A worker that fails to start (or dies) fails every pending call with a clear error.
      const err: WireError = { code: 'WORKER_FAILED', message: `the render worker stopped: ${ev.message || 'it could not be started'}` };
      for (const p of this.pending.values()) p.resolve({ id: 0, ok: false, error: err });
      this.pending.clear();
    };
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
  exportAnimation(job: ExportJob, progress: (p: number) => void, session = 0): { done: Promise<ExportResult | null>; cancel: () => void } {
    const id = this.nextId++;
    const done = this.call({ type: 'export', job, session }, [], progress, id).then((r) => (r.cancelled ? null : r.exported!));
    return { done, cancel: () => void this.call({ type: 'cancel', target: id }) };
  }

  /** Resolves once the worker has the wasm module (rejects if it could not load it). */
  whenReady(): Promise<unknown> {
    return this.ready;
  }

  async setPhoto(width: number, height: number, rgba: Uint8ClampedArray, session = 0): Promise<void> {
    const copy = new Uint8Array(rgba).buffer;
    await this.call({ type: 'photo', width, height, rgba: copy, session }, [copy]);
  }

  async configure(config: WarpConfig, session = 0): Promise<MeshInfo> {
    const res = await this.call({ type: 'config', config, session });
    return (res as { mesh: MeshInfo }).mesh;
  }

  /** Render now (in order with other calls); for animation frames. */
  async render(positions: Float64Array, preview = false, session = 0): Promise<FrameResult> {
    const res = await this.call({ type: 'render', positions, preview, session });
    return (res as { frame: FrameResult }).frame;
  }

  /** Parse a recipe in the worker and set the session up from it. */
  async loadRecipe(recipe: string, method: string | null, session: number): Promise<RecipeSummary> {
    return (await this.call({ type: 'recipe', recipe, method, session })).recipe!;
  }

  /** Render the session's recipe at time t ∈ [0, 1]. */
  async renderAt(t: number, session: number): Promise<FrameResult> {
    return (await this.call({ type: 'render-t', t, session })).frame!;
  }

  /** Bytes of the worker's WebAssembly memory (its high-water mark: wasm memory never shrinks). */
  async wasmBytes(): Promise<number> {
    return (await this.call({ type: 'stats' })).wasmBytes ?? 0;
  }

  /** Tests only: make the worker behave as if its engine had trapped. */
  async injectCrash(): Promise<void> {
    await this.call({ type: 'inject-crash' }).catch(() => {});
  }

  /** Stop the worker (after a crash, before starting a new one). */
  terminate(): void {
    this.worker.terminate();
    const err: WireError = { code: 'WORKER_FAILED', message: 'the render worker was stopped' };
    for (const p of this.pending.values()) p.resolve({ id: 0, ok: false, error: err });
    this.pending.clear();
  }

  /** Forget a session's photo and settings (a widget removed from the page). */
  async close(session: number): Promise<void> {
    await this.call({ type: 'close', session });
  }

  /**
   * Render the latest pose: if one is in flight, this replaces whatever was waiting
   * behind it (that caller gets null).
   */
  renderLatest(positions: Float64Array, preview: boolean, session = 0): Promise<FrameResult | null> {
    return new Promise((resolve, reject) => {
      this.queued.get(session)?.resolve(null);
      this.queued.set(session, { positions, preview, resolve, reject });
      this.pump(session);
    });
  }

  private pump(session: number): void {
    const job = this.queued.get(session);
    if (this.busy.has(session) || !job) return;
    this.queued.delete(session);
    this.busy.add(session);
    this.render(job.positions, job.preview, session)
      .then(job.resolve, job.reject)
      .finally(() => {
        this.busy.delete(session);
        this.pump(session);
      });
  }
}
