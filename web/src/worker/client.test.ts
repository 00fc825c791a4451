import { afterEach, describe, expect, it, vi } from 'vitest';
import { RenderClient, type WorkerLike } from './client.ts';
import type { Reply, Request } from './protocol.ts';

/** A worker that answers only when the test says so. */
class FakeWorker implements WorkerLike {
  sent: Request[] = [];
  onmessage: ((ev: MessageEvent) => void) | null = null;
  onerror: ((ev: ErrorEvent) => void) | null = null;
  terminated = false;
  postMessage(message: unknown): void {
    this.sent.push(message as Request);
  }
  terminate(): void {
    this.terminated = true;
  }
  reply(r: Reply): void {
    this.onmessage?.({ data: r } as MessageEvent);
  }
  answer(type: string, value: unknown = null): Request {
    const req = this.sent.find((r) => r.type === type && !this.done.has(r.id))!;
    this.done.add(req.id);
    this.reply({ id: req.id, ok: true, value } as Reply);
    return req;
  }
  done = new Set<number>();
}

const tick = () => new Promise((r) => setTimeout(r, 0));
const frame = (tag: number) => ({ width: 1, height: 1, pixels: new ArrayBuffer(4), foldedTriangles: new Uint32Array(0), foldPixels: tag, condition: 1, illConditioned: false, preview: false });

describe('RenderClient', () => {
  it('hands the worker the page\'s compiled engine: requests made while it compiles follow init, in order', async () => {
    const w = new FakeWorker();
    let done!: (m: WebAssembly.Module) => void;
    const compiled = new Promise<WebAssembly.Module>((r) => (done = r));
    const c = new RenderClient(w, { url: 'x.wasm', compiled });
    const photo = c.setPhoto(1, 1, new Uint8ClampedArray(4));
    const recipe = c.loadRecipe('{}', null);
    await tick();
    // Nothing goes before the engine does.
    expect(w.sent).toHaveLength(0);
    // The smallest valid module (its magic number and version).
    const module = new WebAssembly.Module(new Uint8Array([0, 97, 115, 109, 1, 0, 0, 0]));
    done(module);
    await tick();
    expect(w.sent.map((r) => r.type)).toEqual(['init', 'photo', 'recipe']);
    expect((w.sent[0] as Extract<Request, { type: 'init' }>).wasm).toBe(module);
    w.answer('init');
    w.answer('photo');
    w.answer('recipe', { mesh: null });
    await expect(c.whenReady()).resolves.toBeNull();
    await photo;
    await recipe;
    // And later requests go at once.
    void c.wasmBytes();
    expect(w.sent.at(-1)!.type).toBe('stats');
  });

  it('gives the worker the URL when the page could not compile the engine, so the worker tries itself', async () => {
    const w = new FakeWorker();
    const compiled = Promise.reject(new Error('no wasm here'));
    compiled.catch(() => {});
    const c = new RenderClient(w, { url: 'x.wasm', compiled });
    const photo = c.setPhoto(1, 1, new Uint8ClampedArray(4));
    await tick();
    expect(w.sent.map((r) => r.type)).toEqual(['init', 'photo']);
    expect((w.sent[0] as Extract<Request, { type: 'init' }>).wasm).toBe('x.wasm');
    w.answer('init');
    w.answer('photo');
    await photo;
  });

  it('renders the latest pose: poses that arrive while one renders replace each other, never queue', async () => {
    const w = new FakeWorker();
    const c = new RenderClient(w, 'x.wasm');
    w.answer('init');
    const a = c.renderLatest({ positions: new Float64Array([1]) }, true);
    const b = c.renderLatest({ positions: new Float64Array([2]) }, true);
    const d = c.renderLatest({ positions: new Float64Array([3]) }, true);
    await tick();
    // Only the first is in flight; the second was replaced by the third.
    expect(w.sent.filter((r) => r.type === 'render')).toHaveLength(1);
    expect(await b).toBeNull();
    w.answer('render', frame(1));
    expect((await a)!.foldPixels).toBe(1);
    await tick();
    const renders = w.sent.filter((r) => r.type === 'render') as Extract<Request, { type: 'render' }>[];
    expect(renders.map((r) => ('positions' in r.pose ? r.pose.positions[0] : -1))).toEqual([1, 3]);
    w.answer('render', frame(3));
    expect((await d)!.foldPixels).toBe(3);
  });

  it('answers each request with its own reply, and an error reply as a FacewarpError with its code', async () => {
    const w = new FakeWorker();
    const c = new RenderClient(w, 'x.wasm');
    const r1 = c.loadRecipe('{}', null, 3);
    const r2 = c.wasmBytes();
    const recipeReq = w.sent.find((r) => r.type === 'recipe')!;
    expect(recipeReq).toMatchObject({ session: 3, recipe: '{}', method: null });
    w.answer('stats', { wasmBytes: 1234 });
    expect(await r2).toBe(1234);
    w.reply({ id: recipeReq.id, ok: false, error: { code: 'BAD_RECIPE', message: 'recipe field `format`: is required', field: 'format' } });
    await expect(r1).rejects.toMatchObject({ name: 'FacewarpError', code: 'BAD_RECIPE', field: 'format' });
  });

  it('reports export progress, and a worker that fails takes every pending request with it', async () => {
    const w = new FakeWorker();
    const c = new RenderClient(w, 'x.wasm');
    const seen: number[] = [];
    const job = c.exportAnimation({ kind: 'gif', recipe: '{}', size: 64, dither: 'none', name: 'x' }, (p) => seen.push(p));
    const req = w.sent.find((r) => r.type === 'export')!;
    w.reply({ id: req.id, progress: 0.5 });
    expect(seen).toEqual([0.5]);
    job.cancel();
    expect(w.sent.at(-1)).toMatchObject({ type: 'cancel', target: req.id });
    w.onerror?.({ message: '' } as ErrorEvent);
    await expect(job.done).rejects.toMatchObject({ code: 'WORKER_FAILED' });
    await expect(c.whenReady()).rejects.toMatchObject({ code: 'WORKER_FAILED' });
  });
});

describe('RenderClient watchdog', () => {
  afterEach(() => vi.useRealTimers());

  it('pings an idle worker and, when it does not answer, fails what waits and says the worker is dead', async () => {
    vi.useFakeTimers();
    const w = new FakeWorker();
    let dead: unknown = null;
    const c = new RenderClient(w, 'x.wasm', { onDead: (e) => (dead = e) });
    w.answer('init');
    await vi.advanceTimersByTimeAsync(3_600);
    expect(w.sent.filter((r) => r.type === 'ping')).toHaveLength(1);
    w.answer('ping');
    await vi.advanceTimersByTimeAsync(3_600);
    expect(w.sent.filter((r) => r.type === 'ping')).toHaveLength(2);
    // This one goes unanswered: the worker closed.
    await vi.advanceTimersByTimeAsync(2_600);
    expect(dead).toMatchObject({ code: 'WORKER_FAILED' });
    await expect(c.render({ t: 0 })).rejects.toMatchObject({ code: 'WORKER_FAILED' });
  });

  it('work that keeps reporting progress is alive however long it takes; silence is not', async () => {
    vi.useFakeTimers();
    const w = new FakeWorker();
    let dead = false;
    const c = new RenderClient(w, 'x.wasm', { onDead: () => (dead = true) });
    w.answer('init');
    const job = c.exportAnimation({ kind: 'gif', recipe: '{}', size: 64, dither: 'none', name: 'x' }, () => {});
    const outcome = job.done.catch((e: unknown) => e);
    const req = w.sent.find((r) => r.type === 'export')!;
    for (let s = 0; s < 30; s++) {
      await vi.advanceTimersByTimeAsync(1_000);
      w.reply({ id: req.id, progress: s / 30 });
    }
    expect(dead).toBe(false);
    expect(w.sent.some((r) => r.type === 'ping')).toBe(false);
    await vi.advanceTimersByTimeAsync(10_600);
    expect(dead).toBe(true);
    expect(await outcome).toMatchObject({ code: 'WORKER_FAILED' });
  });

  it('a page too busy to listen does not take the worker for dead', async () => {
    vi.useFakeTimers();
    const w = new FakeWorker();
    let dead = false;
    new RenderClient(w, 'x.wasm', { onDead: () => (dead = true) });
    // The main thread blocked for 12 s: one late tick, with the worker's answer still queued.
    vi.setSystemTime(Date.now() + 12_000);
    await vi.advanceTimersByTimeAsync(500);
    expect(dead).toBe(false);
    w.answer('init');
  });
});
