// The page's side of the render worker: a promise per request, in order, and
// latest-wins rendering (while a drag streams poses, stale ones are dropped, never queued).
// A watchdog notices a worker that stopped without a word (closed, or killed): work that
// hears nothing for `silenceMs` fails, and an idle worker is pinged every `idlePingMs`
// and must answer within `pingMs`. Either way every pending request fails with
// WORKER_FAILED and `onDead` is told, so the page can start a new worker.
import { FacewarpError } from '../errors.ts';
import type { LoadedPhoto } from '../photo/decode.ts';
import type { Answer, ExportJob, ExportResult, FrameResult, Kind, Payload, Pose, Reply } from './protocol.ts';

type Pending = { resolve: (r: Reply) => void; progress?: (p: number) => void; ping?: boolean; sentAt: number };

export interface Watchdog {
  /** How long work may go without any message from the worker (exports report progress
   * every frame; the slowest single frame takes well under a second). */
  silenceMs: number;
  /** How long the worker may be idle before it is pinged. */
  idlePingMs: number;
  /** How long an idle worker may take to answer a ping. */
  pingMs: number;
  /** Told once, when the worker is found dead. */
  onDead?: (e: FacewarpError) => void;
}

const WATCHDOG: Watchdog = { silenceMs: 10_000, idlePingMs: 3_000, pingMs: 2_000 };
const TICK_MS = 500;
/**
 * The newest wins: `draw` runs one job at a time; a job waiting behind the running one is
 * replaced by a newer one (its caller gets null), and the next goes the moment the running
 * one's answer is back, before its caller acts on it (the worker draws while the page paints).
 */
export function newestWins<J, R>(draw: (job: J) => Promise<R>): (job: J) => Promise<R | null> {
  let waiting: { job: J; resolve: (r: R | null) => void; reject: (e: unknown) => void } | null = null;
  let running = false;
  const pump = (): void => {
    const w = waiting;
    if (running || !w) return;
    waiting = null;
    running = true;
    const next = () => {
      running = false;
      pump();
    };
    draw(w.job).then((r) => {
      next();
      w.resolve(r);
    }, (e) => {
      next();
      w.reject(e);
    });
  };
  return (job) => new Promise((resolve, reject) => {
    waiting?.resolve(null);
    waiting = { job, resolve, reject };
    pump();
  });
}

/** What `postMessage` needs of a worker (a real one, or a test double). */
export interface WorkerLike {
  /** What stops this worker if it fails before it ever answers (a widget's worker started
   * through a blob: URL: the page's policy), said in that failure's message. */
  readonly cannotStart?: string;
  postMessage(message: unknown, transfer: Transferable[]): void;
  terminate(): void;
  onmessage: ((ev: MessageEvent) => void) | null;
  onerror: ((ev: ErrorEvent) => void) | null;
}

const failed = (message: string): Reply => ({ id: 0, ok: false, error: { code: 'WORKER_FAILED', message } });

/** The engine as the page compiled it (`compileEngine`, app/boot.ts), with its URL: a worker is handed the
 * compiled module (no compile of its own), or the URL where the module cannot be posted. */
export interface CompiledEngine {
  url: string;
  compiled: Promise<WebAssembly.Module>;
}

/** What a worker loads its engine from: the .wasm's URL or bytes, or the page's compiled one. */
export type EngineSource = string | ArrayBuffer | CompiledEngine;

/** Whether this browser can post a compiled module to a worker, once tried (by `postable`). */
let canPost: boolean | undefined;

/** Whether this browser can post compiled module `m` to a worker (tried once per page, on a
 * channel of its own: a browser that cannot throws there, not on the worker's message). */
function postable(m: WebAssembly.Module): boolean {
  if (canPost !== undefined) return canPost;
  if (typeof MessageChannel !== 'function') return (canPost = false);
  const c = new MessageChannel();
  try {
    c.port1.postMessage(m);
    canPost = true;
  } catch {
    canPost = false;
  } finally {
    c.port1.close();
    c.port2.close();
  }
  return canPost;
}

export class RenderClient {
  private nextId = 1;
  private pending = new Map<number, Pending>();
  /** Per session, its newest-wins queue of poses. */
  private latest = new Map<number, (job: { pose: Pose; preview: boolean }) => Promise<FrameResult | null>>();
  private ready: Promise<unknown>;
  private lastHeard = Date.now();
  /** Whether the worker ever answered. */
  private heard = false;
  private lastTick = Date.now();
  private timer: ReturnType<typeof setInterval> | undefined;
  private readonly watch: Watchdog;
  /** Found dead (or stopped): every call fails at once. */
  dead = false;
  /** Messages held back until `init` is sent (the page's compiled engine still to come), in
   * order; null once it is. */
  private held: Array<() => void> | null = null;

  /** `wasm`: the .wasm URL or bytes, or the page's compiled engine, handed to the worker once;
   * null: a worker that only decodes photos (app/decoder.ts), which needs no engine. */
  constructor(private readonly worker: WorkerLike, wasm: EngineSource | null, watch: Partial<Watchdog> | false = {}) {
    this.watch = { ...WATCHDOG, ...(watch || {}) };
    if (watch !== false) this.timer = setInterval(() => this.check(), TICK_MS);
    this.ready = wasm === null ? Promise.resolve() : typeof wasm === 'object' && 'compiled' in wasm ? this.initCompiled(wasm) : this.call('init', { wasm });
    // Whoever waits on `whenReady()` hears of a failure; nobody else needs to.
    this.ready.catch(() => {});
    this.worker.onerror = (ev) => {
      // A worker that fails to start (or dies) fails every pending call with a clear error.
      const hint = this.heard ? undefined : this.worker.cannotStart;
      this.failAll(hint ? `the render worker could not be started: ${hint}` : `the render worker stopped: ${ev.message || 'it could not be started'}`);
    };
    this.worker.onmessage = (ev: MessageEvent<Reply>) => {
      this.lastHeard = Date.now();
      this.heard = true;
      const p = this.pending.get(ev.data.id);
      if ('progress' in ev.data) {
        p?.progress?.(ev.data.progress);
        return;
      }
      this.pending.delete(ev.data.id);
      p?.resolve(ev.data);
    };
  }

  /** `init` with the page's compiled module once it is there (its URL if it failed to
   * compile, or cannot be posted here), every request made meanwhile held back and sent after
   * it, in order. */
  private initCompiled(engine: CompiledEngine): Promise<unknown> {
    this.held = [];
    const send = (wasm: string | WebAssembly.Module) => {
      const held = this.held ?? [];
      this.held = null;
      const sent = this.call('init', { wasm: typeof wasm === 'string' || postable(wasm) ? wasm : engine.url });
      for (const post of held) post();
      return sent;
    };
    return engine.compiled.then(send, () => send(engine.url));
  }

  private failAll(message: string): void {
    for (const p of this.pending.values()) p.resolve(failed(message));
    this.pending.clear();
  }

  /** The watchdog's look, twice a second. */
  private check(): void {
    const now = Date.now();
    // A late tick means this page was busy, not the worker: its answers may be waiting in
    // the queue. Start counting again.
    if (now - this.lastTick > 4 * TICK_MS) this.lastHeard = now;
    this.lastTick = now;
    if (this.dead) return;
    const waiting = [...this.pending.values()];
    const work = waiting.filter((p) => !p.ping);
    if (work.length) {
      if (now - this.lastHeard > this.watch.silenceMs) this.die('the render worker stopped answering');
      return;
    }
    if (waiting.length) {
      if (waiting.some((p) => now - p.sentAt > this.watch.pingMs) && now - this.lastHeard > this.watch.pingMs) this.die('the render worker stopped answering');
      return;
    }
    if (now - this.lastHeard > this.watch.idlePingMs) void this.call('ping', {}, [], undefined, this.nextId++, true).catch(() => {});
  }

  private die(message: string): void {
    if (this.dead) return;
    this.dead = true;
    clearInterval(this.timer);
    this.failAll(message);
    this.watch.onDead?.(new FacewarpError('WORKER_FAILED', message));
  }

  /** One request, typed by its kind: resolves to its answer, rejects with a FacewarpError. */
  call<K extends Kind>(type: K, payload: Payload<K>, transfer: Transferable[] = [], progress?: (p: number) => void, id = this.nextId++, ping = false): Promise<Answer<K>> {
    return new Promise<Reply>((resolve) => {
      if (this.dead) {
        resolve(failed('the render worker stopped'));
        return;
      }
      // Counting starts when the worker gets something to do.
      if (!this.pending.size) this.lastHeard = Date.now();
      this.pending.set(id, { resolve, progress, ping, sentAt: Date.now() });
      const post = () => this.worker.postMessage({ ...payload, type, id }, transfer);
      if (this.held) this.held.push(post);
      else post();
    }).then((res) => {
      if ('progress' in res) throw new FacewarpError('WORKER_ERROR', 'the render worker answered with progress only');
      if (!res.ok) throw new FacewarpError(res.error.code as FacewarpError['code'], res.error.message, res.error.field);
      return res.value as Answer<K>;
    });
  }

  /**
   * Export the animation in the worker. Resolves to null if cancelled. `cancel()` on the
   * returned handle stops it between two frames.
   */
  exportAnimation(job: ExportJob, progress: (p: number) => void, session = 0): { done: Promise<ExportResult | null>; cancel: () => void } {
    const id = this.nextId++;
    const done = this.call('export', { job, session }, [], progress, id);
    // A cancel that finds the worker gone has nothing left to stop.
    return { done, cancel: () => void this.call('cancel', { target: id }).catch(() => {}) };
  }

  /** `file` decoded in the worker to at most `workingSize` px on its long side, as
   * `loadPhoto` reads it (photo/decode.ts). */
  async loadPhoto(file: Blob, name: string, workingSize: number): Promise<LoadedPhoto> {
    const { photo, pixels } = await this.call('decode', { file, name, workingSize });
    return { ...photo, data: new Uint8ClampedArray(pixels) };
  }

  /** `loadPhoto`'s pixels as an ImageData (the widget's). */
  async decode(file: Blob, name: string, workingSize: number): Promise<ImageData> {
    const p = await this.loadPhoto(file, name, workingSize);
    return new ImageData(p.data, p.width, p.height);
  }

  /** Resolves once the worker has the wasm module (rejects if it could not load it). */
  whenReady(): Promise<unknown> {
    return this.ready;
  }

  async setPhoto(width: number, height: number, rgba: Uint8ClampedArray, session = 0): Promise<void> {
    const copy = new Uint8Array(rgba).buffer;
    await this.call('photo', { width, height, rgba: copy, session }, [copy]);
  }

  /** A morph recipe's second photo (null: none), copied to the worker. */
  async setPhoto2(photo: { width: number; height: number; data: Uint8ClampedArray | Uint8Array } | null, session = 0): Promise<void> {
    if (!photo) {
      await this.call('photo2', { photo: null, session });
      return;
    }
    const copy = new Uint8Array(photo.data).buffer;
    await this.call('photo2', { photo: { width: photo.width, height: photo.height, rgba: copy }, session }, [copy]);
  }

  /** Parse a recipe in the worker and set the session's warp up from it. */
  loadRecipe(recipe: string, method: string | null, session = 0, filter: string | null = null): Promise<Answer<'recipe'>> {
    return this.call('recipe', { recipe, method, filter, session });
  }

  /** Render now (in order with other calls); for animation frames. `into`: a frame buffer
   * to draw into (frame-buffers.ts), handed over to the worker. */
  render(pose: Pose, preview = false, session = 0, rows?: [number, number], into?: ArrayBuffer): Promise<FrameResult> {
    return this.call('render', { pose, preview, session, ...(rows ? { rows } : {}), ...(into ? { into } : {}) }, into ? [into] : []);
  }

  /** Bytes of the worker's WebAssembly memory (its high-water mark: wasm memory never shrinks). */
  async wasmBytes(): Promise<number> {
    return (await this.call('stats', {})).wasmBytes;
  }

  /** Tests only: make the worker behave as if its engine had trapped. */
  async injectCrash(): Promise<void> {
    await this.call('inject-crash', {}).catch(() => {});
  }

  /** Tests only: make the worker close itself without a word (nothing answers again). */
  injectClose(): void {
    // Sent as a ping would be: an idle worker that does not answer it is found dead soon.
    void this.call('inject-close', {}, [], undefined, this.nextId++, true).catch(() => {});
  }

  /** Stop the worker (after a crash, before starting a new one). */
  terminate(): void {
    this.dead = true;
    clearInterval(this.timer);
    this.worker.terminate();
    this.failAll('the render worker was stopped');
  }

  /** Forget a session's photo and settings (a widget removed from the page). */
  async close(session: number): Promise<void> {
    await this.call('close', { session });
  }

  /**
   * Render the latest pose: if one is in flight, this replaces whatever was waiting
   * behind it (that caller gets null).
   */
  renderLatest(pose: Pose, preview: boolean, session = 0): Promise<FrameResult | null> {
    let queue = this.latest.get(session);
    if (!queue) this.latest.set(session, (queue = newestWins(({ pose: p, preview: v }) => this.render(p, v, session))));
    return queue({ pose, preview });
  }
}
