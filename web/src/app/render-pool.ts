// The pool of render workers. Worker 0 (`first`) draws whatever cannot be split and does
// everything else (morphs, whose second photo only it holds; exports of one worker; the
// benchmark's hooks). The others start after the first frame, hold the photo and the
// recipe too, and each draws a band of a heavy frame's rows, put together here. What is
// drawn in bands, where the bands are cut (`balance`), and which exports the whole pool
// makes (`worker/pool-export.ts` runs them) are decided here and nowhere else. It knows
// nothing of the Editor: the session tells it the photo, the recipe and the method.
import { methods } from '../core/index.ts';
import type { RecipeDoc } from '../editor/document.ts';
import type { RenderClient } from '../worker/client.ts';
import { FrameBuffers } from '../worker/frame-buffers.ts';
import { exportInParts, type ExportHandle } from '../worker/pool-export.ts';
import { FULL_PREVIEW_PIXELS, type Answer, type ExportJob, type FrameResult, type Pose } from '../worker/protocol.ts';
import type { Photo } from './editor.ts';

/** Where a frame's time lies down its rows, as measured: [row, the share of the frame's time
 * spent above that row], rows increasing, from (first row, 0) to (end row, 1). */
export type CostCurve = Array<[row: number, share: number]>;

/** The cost curve one banded frame measured: a point at each of its cuts. */
export function costCurve(cuts: number[], times: number[]): CostCurve {
  const t = times.map((x) => Math.max(0.01, x));
  const total = t.reduce((a, b) => a + b, 0);
  let above = 0;
  return cuts.map((row, k) => {
    const point: [number, number] = [row, k === 0 ? 0 : k === cuts.length - 1 ? 1 : (above += t[k - 1]) / total];
    return point;
  });
}

/**
 * Cuts for the next frame's bands, so each band takes an equal share of the time: the cost
 * curve of the last frame (`cuts`, `times`) with the points of the frame before it (`earlier`)
 * between them, where they agree, read at 1/n, 2/n, …, and straight between points. No band
 * under 8 rows. With one frame's points alone (the time spread evenly within each band) a
 * face's frame, its cost in a few rows, swung between two cuts frame after frame (202 and 297
 * of 1024 rows, 3.0/3.9 and 4.9/1.9 ms, for RBF); with the frame before's, the cut lands
 * between, as a secant does. Exported for tests.
 */
export function balance(cuts: number[], times: number[], earlier: CostCurve = []): number[] {
  const n = times.length;
  const now = costCurve(cuts, times);
  // The earlier points inside this frame's rows that fit between this frame's own points.
  const points = [...now];
  for (const [row, share] of earlier) {
    const k = now.findIndex(([r]) => r >= row);
    if (k <= 0 || now[k][0] === row) continue;
    if (share >= now[k - 1][1] && share <= now[k][1]) points.push([row, share]);
  }
  points.sort((a, b) => a[0] - b[0]);
  const out = [cuts[0]];
  let j = 0;
  for (let k = 1; k < n; k++) {
    const want = k / n;
    while (j < points.length - 2 && points[j + 1][1] < want) j++;
    const [[r0, s0], [r1, s1]] = [points[j], points[j + 1]];
    out.push(Math.round(s1 > s0 ? r0 + ((want - s0) / (s1 - s0)) * (r1 - r0) : (r0 + r1) / 2));
  }
  out.push(cuts[n]);
  // At least 8 rows each, in order.
  for (let k = 1; k < n; k++) out[k] = Math.max(out[k], out[k - 1] + 8);
  for (let k = n - 1; k >= 1; k--) out[k] = Math.min(out[k], out[k + 1] - 8);
  return out;
}

/** The export kinds the pool makes side by side (each worker a run of the frames, the parts
 * put together in order): the same file as one worker's. */
const POOLED_KINDS: ReadonlySet<ExportJob['kind']> = new Set(['gif', 'frames', 'sprite']);

/** What a frame to draw is drawn under: the committed recipe's method, whether it is a morph. */
export interface FrameContext {
  method: string;
  morph: boolean;
  /** Draw it in bands whatever its weight, if its method can be (the benchmark's). */
  force?: boolean;
  /** Draw it on worker 0 alone whatever its weight (the benchmark's baseline). */
  alone?: boolean;
}

/** Whether the map of frame `f` folds somewhere (RBF: before its repair): a band of the
 * same pose would draw the whole frame after its band. */
function folds(f: FrameResult): boolean {
  return f.foldPixels > 0 || f.piecewiseTriangles > 0;
}

export class RenderPool {
  /** Worker 0. */
  first: RenderClient;
  /** The others (none until `start`). */
  private helpers: RenderClient[] = [];
  /** Whether the other workers have been started (after the first frame). */
  private started = false;
  /** The photo and recipe every worker holds (for workers that join later). */
  private photo: Photo | null = null;
  private recipeText: string | null = null;
  /** The engine's time for a whole frame, as the last frame measured it (ms). */
  private engineMs = 0;
  /** Where the bands of the last banded frame were cut (rows, worker 0's first). */
  private cuts: number[] | null = null;
  /** The cost curve the banded frame before measured (`balance`). */
  private earlier: CostCurve = [];
  /** Frames drawn in bands so far (the tests', the benchmark's). */
  bandedFrames = 0;
  /** Exports use the whole pool when they can (the benchmark compares with one worker). */
  exportInPool = true;
  /** Exports made by the pool so far (the tests'). */
  pooledExports = 0;
  /** The methods whose frames can be drawn in bands (the core's list, read once). */
  private bandMethods: Set<string> | null = null;
  /** Frame buffers the page is done with, drawn into again (frame-buffers.ts). */
  private readonly buffers = new FrameBuffers();
  /** The method whose frames are drawn whole by one worker since a band came back whole
   * (its frame folded), until one of them does not fold: a drag's next frames fold as a
   * rule, and a fold in bands costs its band and then the whole frame (measured in Node at
   * 1024², RBF, a lip dragged almost onto its neighbour: the band holding the fold 6.4 ms,
   * the frame drawn whole 4.1). (A fixed count of whole frames, then bands tried again, cost
   * that slow frame at every try while a drag kept folding, and whole frames for up to the
   * count after it had stopped.) */
  private folding: string | null = null;

  constructor(
    private readonly connect: () => RenderClient,
    /** Render workers in all (1: no pool). */
    private readonly size = 1,
    /** The engine time (ms) from which a frame is drawn in bands (0: every frame of a method
     * that can be; the tests'). Measured on two cores (`npm run bench -- --only pool`): a
     * band costs its share plus about 0.5 ms of its own (an RBF band its fit), and putting
     * the bands together about 1.2 ms more on the page, so a 2.6 ms frame took 3.8 in
     * bands, a 5.2 ms one 5.2, and a 5.7 ms RBF frame 3.9. */
    private readonly bandFromMs = 4,
  ) {
    this.first = connect();
  }

  /** Every worker: worker 0 first. */
  get all(): RenderClient[] {
    return [this.first, ...this.helpers];
  }

  private connectHelpers(): RenderClient[] {
    return Array.from({ length: Math.max(0, this.size - 1) }, () => this.connect());
  }

  /**
   * Start the other workers, once the first frame is up (at the start they would compile
   * their engines on the cores the first frame needs). Each gets the photo and the recipe
   * now; heavy frames are drawn in bands from then on.
   */
  start(): void {
    if (this.started || this.size < 2) return;
    this.started = true;
    this.helpers = this.connectHelpers();
    const p = this.photo;
    for (const h of this.helpers) {
      if (p) void h.setPhoto(p.width, p.height, p.data).catch(() => {});
      if (this.recipeText) void h.loadRecipe(this.recipeText, null).catch(() => {});
    }
  }

  /** Every worker stopped and new ones started (after a crash); they hold nothing yet. */
  restart(): void {
    for (const c of this.all) c.terminate();
    this.first = this.connect();
    this.helpers = this.started ? this.connectHelpers() : [];
    this.photo = null;
  }

  /** `p` to every worker (sent at once, in order with what follows). */
  setPhoto(p: Photo): Promise<void> {
    this.photo = p;
    this.cuts = null;
    this.earlier = [];
    return Promise.all(this.all.map((c) => c.setPhoto(p.width, p.height, p.data))).then(() => {});
  }

  /** The recipe `text` to every worker; resolves to worker 0's answer (its mesh). */
  loadRecipe(text: string): Promise<Answer<'recipe'>> {
    this.recipeText = text;
    return Promise.all(this.all.map((c) => c.loadRecipe(text, null))).then(([first]) => first);
  }

  /**
   * One frame at `pose`: each worker its band of rows, put together here, when that gains;
   * worker 0 alone draws what cannot be banded (an RBF or global frame, a morph, a half-size
   * preview of a photo past 1024²) and frames too light to gain.
   */
  async render(pose: Pose, preview: boolean, ctx: FrameContext): Promise<FrameResult> {
    const p = this.photo;
    if (this.folding !== null && this.folding !== ctx.method) this.folding = null;
    // While the method's frames fold (`folding`), one worker draws them whole.
    const whole = !p || this.cannotBand(p, preview, ctx) || (this.folding !== null && !ctx.force);
    if (!p || whole || !this.bandsGain(ctx)) {
      const half = preview && !!p && p.width * p.height > FULL_PREVIEW_PIXELS;
      const bytes = p ? (half ? Math.max(1, p.width >> 1) * Math.max(1, p.height >> 1) : p.width * p.height) * 4 : 0;
      const f = await this.first.render(pose, preview, 0, undefined, this.buffers.take(bytes));
      // (A half-size preview says nothing of a whole frame's time.)
      if (f.width === p?.width) this.engineMs = f.renderMs ?? 0;
      // The first frame that does not fold: bands again from the next.
      if (this.folding !== null && !folds(f)) this.folding = null;
      return f;
    }
    const n = this.all.length;
    const cuts = this.bandCuts(p.height, n);
    const bytes = p.width * p.height * 4;
    const parts = await Promise.all(this.all.map((c, i) => c.render(pose, preview, 0, [cuts[i], cuts[i + 1]], this.buffers.take(bytes))));
    const full = parts.find((f) => !f.rows);
    if (full) {
      // A band that folds draws the whole frame after its band (an RBF fold's repair): the
      // next frames, folding too as a rule, are drawn whole by one worker from the start,
      // until one does not fold.
      this.folding = ctx.method;
      for (const f of parts) if (f !== full) this.buffers.give(f.pixels);
      return full;
    }
    this.bandedFrames++;
    this.engineMs = parts.reduce((a, f) => a + (f.renderMs ?? 0), 0);
    // The next frame's bands, so each worker takes an equal share of the time (the moving
    // part of a face is a few rows of the frame: equal bands would leave one worker idle).
    const times = parts.map((f) => f.renderMs ?? 1);
    this.cuts = balance(cuts, times, this.earlier);
    this.earlier = costCurve(cuts, times);
    // Each band is in place in its worker's frame buffer: the other bands' rows are copied
    // into the buffer of the band with the most rows (the fewest bytes copied on the page's
    // thread: the face's band is a few rows, the rest of the frame the other's), and their
    // buffers are free again.
    const rowsOf = (f: FrameResult) => f.rows![1] - f.rows![0];
    const base = parts.reduce((a, f) => (rowsOf(f) > rowsOf(a) ? f : a));
    const pixels = new Uint8Array(base.pixels);
    for (const f of parts) {
      if (f === base) continue;
      const [lo, hi] = [f.rows![0] * p.width * 4, f.rows![1] * p.width * 4];
      pixels.set(new Uint8Array(f.pixels, lo, hi - lo), lo);
      this.buffers.give(f.pixels);
    }
    const folded = new Set<number>();
    for (const f of parts) for (const t of f.foldedTriangles) folded.add(t);
    return {
      width: p.width,
      height: p.height,
      pixels: pixels.buffer,
      foldedTriangles: Uint32Array.from(folded),
      foldPixels: parts.reduce((s, f) => s + f.foldPixels, 0),
      condition: Math.max(...parts.map((f) => f.condition)),
      illConditioned: parts.some((f) => f.illConditioned),
      secondPhotoFolds: 0,
      piecewiseTriangles: parts.reduce((s, f) => s + f.piecewiseTriangles, 0),
      preview: parts[0].preview,
      renderMs: Math.max(...parts.map((f) => f.renderMs ?? 0)),
    };
  }

  /** Whether a frame must be drawn whole, by one worker: no other workers, a half-size
   * preview, a morph, a photo too short to share, or the benchmark's baseline. */
  private cannotBand(p: Photo, preview: boolean, ctx: FrameContext): boolean {
    return !this.helpers.length || (preview && p.width * p.height > FULL_PREVIEW_PIXELS) || ctx.morph || p.height < 2 * this.all.length || !!ctx.alone;
  }

  /** Whether drawing a frame of `ctx`'s method in bands gains. Which methods' frames can be
   * drawn in bands is the core's (the local ones; global maps draw every pixel; an RBF band
   * that folds draws the whole frame, taken as it is in `render`). Measured (`npm run bench
   * -- --only pool`, two workers on two cores): heavy frames take 0.5–0.7 of one worker's
   * time in bands; light ones gain less than the messages and the putting together cost. */
  private bandsGain(ctx: FrameContext): boolean {
    const heavy = ctx.force || this.bandFromMs <= 0 || this.engineMs >= this.bandFromMs;
    this.bandMethods ??= new Set(methods().filter((m) => m.bands).map((m) => m.name));
    return heavy && this.bandMethods.has(ctx.method);
  }

  /** The bands' cuts for a frame `height` rows high over `n` workers: the last frame's,
   * balanced by its times, or equal bands. */
  private bandCuts(height: number, n: number): number[] {
    const c = this.cuts;
    if (c && c.length === n + 1 && c[n] === height) return c;
    return Array.from({ length: n + 1 }, (_, i) => Math.round((i * height) / n));
  }

  /**
   * Export the animation of `frames` frames. A GIF, a zip of PNG frames or sprite sheets of
   * a one-photo recipe are made by every worker side by side, each its runs of the frames
   * (of sheets), put together in order (the same files as one worker's); a video by worker
   * 0 (one encoder, one stream; docs/PERFORMANCE.md says why its frames are not rendered
   * elsewhere: the encoder is what takes the time), and a morph (only worker 0 holds its
   * second photo). Resolves to null if cancelled.
   */
  exportAnimation(job: ExportJob, frames: number, progress: (p: number) => void): ExportHandle {
    const all = this.all;
    const morph = !!(JSON.parse(job.recipe) as RecipeDoc).morph;
    if (this.exportInPool && all.length > 1 && POOLED_KINDS.has(job.kind) && !morph && frames >= 2 * all.length) {
      this.pooledExports++;
      return exportInParts(all, job, progress);
    }
    return this.first.exportAnimation(job, progress);
  }

  /** The benchmark's: the median time (ms, on the page's clock) of `n` frames of `pose`,
   * drawn by the pool (in bands) or by worker 0 alone, and the engine's part of it (the
   * slowest band's, for the pool), and how many of the `n` were put together from bands (a
   * band that had to draw the whole frame, an RBF frame that folds, gives a whole frame). */
  async timeFrames(pose: Pose, context: FrameContext, n: number, pooled: boolean): Promise<{ ms: number; engineMs: number; banded: number }> {
    const ts: number[] = [];
    const es: number[] = [];
    let banded = 0;
    for (let i = 0; i < n + 3; i++) {
      const before = this.bandedFrames;
      const t0 = performance.now();
      const f = await this.render(pose, false, { ...context, ...(pooled ? { force: true } : { alone: true }) });
      if (i >= 3) {
        ts.push(performance.now() - t0);
        es.push(f.renderMs ?? 0);
        banded += this.bandedFrames - before;
      }
      // As a drag's previews are (either way): the next frame is drawn into this one.
      this.recycle(f);
    }
    const med = (xs: number[]) => xs.sort((a, b) => a - b)[xs.length >> 1];
    return { ms: med(ts), engineMs: med(es), banded };
  }

  /** `f`'s pixels are no longer read on the page (a preview on the canvas): the next frame
   * is drawn into them. */
  recycle(f: FrameResult): void {
    this.buffers.give(f.pixels);
  }

  /** Each worker's wasm memory (bytes). */
  wasmBytes(): Promise<number[]> {
    return Promise.all(this.all.map((c) => c.wasmBytes()));
  }
}
