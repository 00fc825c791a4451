import { describe, expect, it } from 'vitest';
import { balance } from './render-pool.ts';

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
});
