// The worker's message loop: one handler per request type (protocol.ts), answers typed by
// it, pixels and files transferred, errors sent as { code, message, field }. A trap in the
// engine (WebAssembly.RuntimeError: out of memory, or a bug) leaves the module in an
// unknown state, so the worker then refuses further work and the page starts a new one.
import { codeOf, FacewarpError, messageOf } from '../errors.ts';
import type { Answer, Kind, Reply, Request, WireError } from './protocol.ts';

/** What a long request can ask of the loop while it runs. */
export interface Job {
  /** Report progress in [0, 1]. */
  progress(p: number): void;
  /** Whether a `cancel` for this request arrived (answers true once). */
  cancelled(): boolean;
  /** Throws ENGINE_CRASHED if the engine trapped meanwhile. */
  checkEngine(): void;
  /** Let queued messages (a cancel, a preview) run. */
  yield(): Promise<void>;
}

export type Handlers = { [K in Kind]?: (req: Request<K>, job: Job) => Promise<Answer<K>> | Answer<K> };

let crashed = false;
let core: Promise<void> | null = null;

/** The engine a worker loads on `init` (core/index.ts's `loadCore` and memory): passed in by
 * the entries that draw, so a worker that only decodes photos carries none of it. */
export interface Engine {
  load(wasm: string | ArrayBuffer | WebAssembly.Module): Promise<void>;
  memoryBytes(): number;
}
let engine: Engine | null = null;
const cancelled = new Set<number>();

/** A message to ourselves, not `setTimeout(0)`: nested timers are clamped to 4 ms, which a
 * 300-frame export would spend 1.2 s waiting on. */
const wake = new MessageChannel();
const woken: (() => void)[] = [];
wake.port1.onmessage = () => woken.shift()?.();
const yieldToMessages = () => new Promise<void>((r) => {
  woken.push(r);
  wake.port2.postMessage(0);
});

function toWire(e: unknown): WireError {
  if (e instanceof WebAssembly.RuntimeError) {
    crashed = true;
    return { code: 'ENGINE_CRASHED', message: `the warp engine stopped (${e.message})` };
  }
  const field = (e as { field?: unknown } | null)?.field;
  return { code: codeOf(e) ?? 'WORKER_ERROR', message: messageOf(e), ...(typeof field === 'string' ? { field } : {}) };
}

/** Buffers an answer can hand over instead of copying. */
function transfers(value: unknown): Transferable[] {
  const v = value as { pixels?: ArrayBuffer; files?: { bytes: ArrayBuffer }[] } | null;
  return [v?.pixels, ...(v?.files?.map((f) => f.bytes) ?? [])].filter((b): b is ArrayBuffer => b instanceof ArrayBuffer);
}

/** Handlers every worker has: loading the engine, cancelling, stats, fault injection (a
 * photo's `decode` is `decode-handler.ts`, in the workers that decode). */
const base: Handlers = {
  init: async (req) => {
    if (!engine) throw new FacewarpError('WORKER_ERROR', 'this worker has no engine (it only decodes photos)');
    core ??= engine.load(req.wasm);
    await core;
    return null;
  },
  cancel: (req) => {
    cancelled.add(req.target);
    return null;
  },
  stats: () => ({ wasmBytes: engine?.memoryBytes() ?? 0 }),
  ping: () => null,
  'inject-close': () => {
    self.close();
    return new Promise<never>(() => {});
  },
  'inject-crash': () => {
    throw new WebAssembly.RuntimeError('injected fault');
  },
};

/** Answer requests with `handlers` (plus the base ones) on this worker's global scope, with
 * `opts.engine` loaded on `init` (none: a worker that only decodes). `opts.warmUp` runs once
 * the engine is loaded, after `init` is answered (before the next request). */
export function serve(handlers: Handlers, opts: { engine?: Engine; warmUp?: () => void } = {}): void {
  const all: Handlers = { ...base, ...handlers };
  engine = opts.engine ?? null;
  const warmUp = opts.warmUp;
  let warmed = !warmUp;
  const post = (reply: Reply, transfer: Transferable[] = []) => (self as unknown as Worker).postMessage(reply, transfer);
  self.onmessage = async (ev: MessageEvent<Request>) => {
    const req = ev.data;
    const job: Job = {
      progress: (p) => post({ id: req.id, progress: p }),
      cancelled: () => cancelled.delete(req.id),
      checkEngine: () => {
        if (crashed) throw new FacewarpError('ENGINE_CRASHED', 'the warp engine stopped during the export');
      },
      yield: yieldToMessages,
    };
    let reply: Reply;
    try {
      if (crashed) throw new FacewarpError('ENGINE_CRASHED', 'the warp engine stopped earlier; start a new worker');
      const handler = all[req.type] as ((r: Request, j: Job) => unknown) | undefined;
      if (!handler) throw new FacewarpError('WORKER_ERROR', `this worker does not handle "${req.type}" requests`);
      // (Decoding a photo needs no engine: it runs while the engine loads.)
      if (req.type !== 'init' && req.type !== 'cancel' && req.type !== 'ping' && req.type !== 'decode') {
        if (!core) throw new FacewarpError('NOT_INITIALISED', 'the worker was not initialised');
        await core;
      }
      const value = await handler(req, job);
      reply = { id: req.id, ok: true, value: value as Answer<Kind> };
      post(reply, transfers(value));
      if (req.type === 'init' && !warmed) {
        warmed = true;
        try {
          warmUp!();
        } catch {
          // Only a head start: the real work says what is wrong, if anything is.
        }
      }
    } catch (e) {
      post({ id: req.id, ok: false, error: toWire(e) });
    }
  };
}
