import { describe, expect, it } from 'vitest';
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
