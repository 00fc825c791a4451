// The one render worker all widgets on a page share (a session each), and its
// replacement when it stops: a widget registers while it is on the page, and a new worker
// gets every registered widget's session again (`WidgetSession`: what a widget sent).
import { codeOf, FacewarpError } from '../errors.ts';
import { cacheBudget } from '../render/player.ts';
import { RenderClient } from '../worker/client.ts';
import type { RecipeSummary } from '../worker/protocol.ts';
import { defaultWasm } from './wasm-source.ts';
import { createWorker } from './worker-factory.ts';

export interface Engine {
  client: RenderClient;
  /** Whether its worker ever came up (one that never did is not restarted: it cannot start). */
  ready: boolean;
}

let shared: Engine | null = null;
/** The widgets on the page: a new worker gets each one's session again; each trims its
 * cached frames to its share of the page's budget when another joins. */
const live = new Set<{ resume(): void; trim(): void }>();
/** When the worker was last restarted (at most three a minute, then widgets fail). */
let restarts: number[] = [];

export function engine(wasmOverride: string | null): Engine {
  if (!shared) {
    const cfg = (globalThis as { FaceWarpConfig?: { wasmUrl?: string } }).FaceWarpConfig;
    const wasm = wasmOverride ?? cfg?.wasmUrl ?? defaultWasm();
    const resolved = typeof wasm === 'string' ? new URL(wasm, document.baseURI).href : wasm;
    // The wasm module is loaded once, in the one worker all widgets share; a worker that
    // stops (even without a word: the client's watchdog notices) is replaced.
    const e: Engine = { client: new RenderClient(createWorker(), resolved, { onDead: () => void restartEngine(e) }), ready: false };
    e.client.whenReady().then(() => (e.ready = true), () => {});
    shared = e;
  }
  return shared;
}

/** The shared worker stopped: start another, and every widget sends its session again.
 * False when it may not be restarted (it never started, or it keeps stopping). */
export function restartEngine(dead: Engine): boolean {
  if (shared !== dead) return true; // replaced already
  const now = Date.now();
  restarts = restarts.filter((t) => now - t < 60_000);
  if (!dead.ready || restarts.length >= 3) return false;
  restarts.push(now);
  dead.client.terminate();
  shared = null;
  for (const w of live) w.resume();
  return true;
}

const engineLost = (e: unknown) => codeOf(e) === 'WORKER_FAILED' || codeOf(e) === 'ENGINE_CRASHED';

/** The page's engine if it has started (widgets leaving the page close their sessions). */
export function currentEngine(): Engine | null {
  return shared;
}

/** A widget on the page (it gets its session again after a restart) or leaving it. */
export function register(w: { resume(): void; trim(): void }, on: boolean): void {
  if (on) live.add(w);
  else live.delete(w);
  if (on) for (const other of live) other.trim();
}

/** The page's frame cache (the app's budget: 1/32 of the device's memory, 64–256 MB), shared
 * by its widgets: each may cache its share (measured: with 16–32 MB each, twelve widgets of
 * the sample held 450–500 MB of JS heap on one page, twenty-four 798–961; sharing, 276–334
 * and 461–570). A widget always keeps the frames due next, whatever its share. */
const PAGE_BUDGET = cacheBudget();
export function frameShare(): number {
  return PAGE_BUDGET / Math.max(1, live.size);
}

/**
 * Run `job` on the page's current engine. If that engine is lost meanwhile, a new one is
 * started (or already was) and the error becomes ENGINE_RESTARTED: the widget then waits
 * for `resume()` instead of failing. A loss that cannot be recovered stays what it was.
 */
export async function withEngine<T>(wasmOverride: string | null, job: (client: RenderClient) => Promise<T>): Promise<T> {
  const eng = engine(wasmOverride);
  try {
    return await job(eng.client);
  } catch (e) {
    if (engineLost(e) && restartEngine(eng)) throw new FacewarpError('ENGINE_RESTARTED', 'the render worker was replaced');
    throw e;
  }
}

let sessions = 1;
/** A new session number, one per widget. */
export function nextSession(): number {
  return sessions++;
}

/** What a widget gives the page's worker for its session. */
export interface SessionContent {
  text: string;
  photo: ImageData;
  photo2: ImageData | null;
  method: string | null;
  filter: string | null;
}

/** One widget's session in the page's worker: what it sent last (sent again to a new worker
 * after a restart), and the last sending, which its renders wait for. */
export class WidgetSession {
  readonly id = nextSession();
  content: SessionContent | null = null;
  sent: Promise<unknown> = Promise.resolve();

  constructor(private readonly wasm: () => string | null) {}

  /** `content` (else what was sent last) to the current worker; resolves to the recipe's summary. */
  send(content = this.content!): Promise<RecipeSummary> {
    this.content = content;
    const { text, photo, photo2, method, filter } = content;
    const eng = engine(this.wasm());
    const sending = (async () => {
      await eng.client.whenReady();
      await eng.client.setPhoto(photo.width, photo.height, photo.data, this.id);
      await eng.client.setPhoto2(photo2, this.id);
      return (await eng.client.loadRecipe(text, method, this.id, filter)).summary;
    })();
    this.sent = sending;
    return sending;
  }
}
