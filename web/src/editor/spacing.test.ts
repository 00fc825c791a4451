import { describe, expect, it } from 'vitest';
import type { Pair } from './document.ts';
import { readFileSync } from 'node:fs';
import { ANCHOR_GAP, SMALLEST_EXPORT_SIDE, anchorGap, keepApart } from './spacing.ts';

const dist = (a: Pair, b: Pair) => Math.hypot(a[0] - b[0], a[1] - b[1]);

describe('keepApart', () => {
  const still: Pair[] = [[10, 10], [20, 10], [15, 18]];

  it('leaves a move alone when nothing is near', () => {
    const moves = new Map<number, Pair>([[1, [30, 30]]]);
    expect(keepApart(moves, still, [], 100, 100).get(1)).toEqual([30, 30]);
  });

  it('pushes a moved anchor straight out from the one it comes near, to just past the minimum', () => {
    const got = keepApart(new Map([[1, [10.2, 10]]]), still, [], 100, 100).get(1)!;
    expect(got[1]).toBeCloseTo(10, 9);
    expect(got[0]).toBeCloseTo(10 + ANCHOR_GAP, 9);
    // Landing exactly on it: pushed towards the photo's centre.
    const on = keepApart(new Map([[1, [10, 10]]]), still, [], 100, 100).get(1)!;
    expect(dist(on, [10, 10])).toBeCloseTo(ANCHOR_GAP, 9);
    expect(on[0]).toBeGreaterThan(10);
    expect(on[1]).toBeGreaterThan(10);
  });

  it('keeps clear of pins and of other moved anchors (mirror partners meeting), and stays on the photo', () => {
    const pins: Pair[] = [[0, 0], [99, 0]];
    const corner = keepApart(new Map([[2, [0, 0]]]), still, pins, 100, 100).get(2)!;
    expect(dist(corner, [0, 0])).toBeGreaterThanOrEqual(0.5);
    expect(corner[0]).toBeGreaterThanOrEqual(0);
    expect(corner[1]).toBeGreaterThanOrEqual(0);
    const both = keepApart(new Map<number, Pair>([[0, [15, 12]], [1, [15.1, 12]]]), still, pins, 100, 100);
    expect(dist(both.get(0)!, both.get(1)!)).toBeGreaterThanOrEqual(0.5);
  });

  it('pushed from one neighbour onto another, it ends clear of both', () => {
    // Two anchors 1 px apart; a move between them.
    const pair: Pair[] = [[50, 50], [51, 50], [0, 0]];
    const got = keepApart(new Map([[2, [50.5, 50]]]), pair, [], 100, 100).get(2)!;
    expect(dist(got, pair[0])).toBeGreaterThan(0.5);
    expect(dist(got, pair[1])).toBeGreaterThan(0.5);
    expect(dist(got, [50.5, 50])).toBeLessThan(0.15);
  });
});

describe('keepApart with many anchors', () => {
  it('moves ten thousand anchors at once, each kept clear of the still ones it lands among', () => {
    // A 100×100 grid 2 px apart; every other anchor moved 2 px right, onto its still
    // neighbour's spot (a grid cell of its own for each: the search is local).
    const positions: Pair[] = [];
    for (let y = 0; y < 100; y++) for (let x = 0; x < 100; x++) positions.push([10 + 2 * x, 10 + 2 * y]);
    const moves = new Map<number, Pair>();
    positions.forEach(([x, y], i) => { if (i % 2 === 0) moves.set(i, [x + 2, y]); });
    const out = keepApart(moves, positions, [], 400, 400);
    let worst = Infinity;
    for (const [id, p] of out) for (const j of [id - 1, id + 1]) if (j >= 0 && j < positions.length) worst = Math.min(worst, dist(p, positions[j]));
    expect(worst).toBeGreaterThan(0.5);
    // Each stops right beside the spot it was taken to.
    for (const [id, p] of out) expect(dist(p, moves.get(id)!)).toBeLessThan(anchorGap(400, 400) + 0.01);
  });
});

describe('the gap kept', () => {
  it('is the core\'s minimum at the smallest export size, which is the Export size menu\'s smallest', () => {
    const html = readFileSync(new URL('../../index.html', import.meta.url), 'utf8');
    const menu = html.match(/<select id="gif-size">([\s\S]*?)<\/select>/)![1];
    const sides = [...menu.matchAll(/value="(\d+)"/g)].map((m) => Number(m[1])).filter((v) => v > 0);
    expect(Math.min(...sides)).toBe(SMALLEST_EXPORT_SIDE);
    expect(anchorGap(200, 100)).toBe(ANCHOR_GAP);
    expect(anchorGap(1024, 768) * (SMALLEST_EXPORT_SIDE / 1024)).toBeCloseTo(ANCHOR_GAP, 12);
  });
});
