import { beforeAll, describe, expect, it } from 'vitest';
import { loadCoreNode } from '../core/node.js';
import type { RenderClient } from '../worker/client.ts';
import type { FrameResult } from '../worker/protocol.ts';
import type { Photo } from './editor.ts';
import { balance, costCurve, RenderPool, type CostCurve } from './render-pool.ts';

describe('balancing the bands of a frame between render workers', () => {
  it('moves the cut toward the band that took longer, so both take about as long', () => {
    // 1024 rows, cut in the middle; the top band (the face) took 9 ms, the bottom 1 ms.
    const c = balance([0, 512, 1024], [9, 1]);
    expect(c[0]).toBe(0);
    expect(c[2]).toBe(1024);
    // Half of 10 ms falls 5/9 of the way down the top band.
    expect(c[1]).toBe(Math.round((5 / 9) * 512));
    // Equal times keep the cut.
    expect(balance([0, 300, 1024], [4, 4])).toEqual([0, 300, 1024]);
  });

  it('keeps every band at least 8 rows and in order, for any times', () => {
    for (const times of [[100, 0, 0], [0, 0, 100], [0.001, 50, 0.001], [3, 3, 3, 3]]) {
      const n = times.length;
      const cuts = Array.from({ length: n + 1 }, (_, i) => Math.round((i * 600) / n));
      const c = balance(cuts, times);
      expect(c.length).toBe(n + 1);
      for (let k = 1; k <= n; k++) expect(c[k] - c[k - 1]).toBeGreaterThanOrEqual(8);
      expect(c[n]).toBe(600);
    }
  });

  it('settles where a face\'s cost lies in a few rows, instead of swinging between two cuts', () => {
    // A 1024-row frame whose time is mostly rows 180–420 (a face's RBF support), plus 0.5 ms
    // each band spends whatever its rows (the fit): the bands' times as the workers measure them.
    const density = (y: number) => (y >= 180 && y < 420 ? 0.02 : 0.001);
    const timesOf = (cuts: number[]) => cuts.slice(1).map((end, k) => {
      let t = 0.5;
      for (let y = cuts[k]; y < end; y++) t += density(y);
      return t;
    });
    for (const n of [2, 3, 4]) {
      let cuts = Array.from({ length: n + 1 }, (_, i) => Math.round((i * 1024) / n));
      let earlier: CostCurve = [];
      const spread: number[] = [];
      for (let frame = 0; frame < 12; frame++) {
        const times = timesOf(cuts);
        spread.push(Math.max(...times) / Math.min(...times));
        const next = balance(cuts, times, earlier);
        earlier = costCurve(cuts, times);
        cuts = next;
      }
      // From the fifth frame on, no band takes more than 10 % longer than another.
      for (const s of spread.slice(4)) expect(s, `${n} bands: ${spread.map((x) => x.toFixed(2)).join(' ')}`).toBeLessThan(1.1);
    }
  });

  it('reads the frame before\'s points only where they agree with this frame\'s', () => {
    // The pose changed: the earlier curve put half the time above row 100, this frame
    // measured 0.2 there (its cut at 512 took 0.9 of the time above it): the earlier point
    // outside this frame's range is left out, and the cut is this frame's own estimate.
    const alone = balance([0, 512, 1024], [9, 1]);
    expect(balance([0, 512, 1024], [9, 1], [[0, 0], [100, 0.95], [1024, 1]])).toEqual(alone);
    // One that agrees moves it: half the time above row 200 (of the 0.9 above 512).
    expect(balance([0, 512, 1024], [9, 1], [[0, 0], [200, 0.5], [1024, 1]])[1]).toBe(200);
  });
});

describe('the render pool', () => {
  beforeAll(async () => {
    await loadCoreNode();
  });

  it('after a band came back whole (it folded), draws the frames whole on one worker while they fold, and bands from the first that does not', async () => {
    const side = 64;
    let folding = false;
    const calls: string[] = [];
    const fake = (i: number) => ({
      render: async (_pose: unknown, _preview: boolean, _session: number, rows?: [number, number], into?: ArrayBuffer): Promise<FrameResult> => {
        calls.push(`${i}:${rows ? 'band' : 'whole'}`);
        // Worker 0's band holds the fold: it draws the whole frame and sends it whole, its
        // folds repaired (no fold pixels left, triangles drawn piecewise).
        const whole = !rows || (i === 0 && folding);
        return { ...(whole ? {} : { rows }), width: side, height: side, pixels: into ?? new ArrayBuffer(side * side * 4), foldedTriangles: new Uint32Array(0), foldPixels: 0, piecewiseTriangles: whole && folding ? 3 : 0, condition: 1, illConditioned: false, secondPhotoFolds: 0, preview: false, renderMs: 6 };
      },
      setPhoto: async () => {},
      loadRecipe: async () => ({}),
      terminate: () => {},
    }) as unknown as RenderClient;
    let next = 0;
    const pool = new RenderPool(() => fake(next++), 2, 0);
    const photo: Photo = { name: 'p.png', width: side, height: side, data: new Uint8ClampedArray(side * side * 4) };
    await pool.setPhoto(photo);
    pool.start();
    const frame = async (method = 'rbf') => {
      calls.length = 0;
      await pool.render({ positions: new Float64Array(0) }, false, { method, morph: false });
      return calls.join(' ');
    };
    expect(await frame()).toBe('0:band 1:band');
    folding = true;
    expect(await frame()).toBe('0:band 1:band');
    // However long the drag keeps folding: whole frames, no band tried (each try cost a band and then the whole frame).
    for (let k = 0; k < 30; k++) expect(await frame(), `frame ${k} after the fold`).toBe('0:whole');
    folding = false;
    // The first frame that does not fold is still drawn whole (it is what tells); bands from the next.
    expect(await frame()).toBe('0:whole');
    expect(await frame()).toBe('0:band 1:band');
    expect(await frame()).toBe('0:band 1:band');
    // Another method's frames are banded whatever the last method's folds.
    folding = true;
    expect(await frame()).toBe('0:band 1:band');
    expect(await frame()).toBe('0:whole');
    folding = false;
    expect(await frame('smooth')).toBe('0:band 1:band');
  });
});
