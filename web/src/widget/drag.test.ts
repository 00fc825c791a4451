import { describe, expect, it } from 'vitest';
import { spacedPoints } from './drag.ts';

// The sample's moving points, roughly: a face's brows, eyes and mouth in a 512² frame.
const face: Array<[number, number]> = [
  [190, 120], [205, 116], [220, 118], [250, 118], [265, 116], [280, 120],
  [200, 140], [270, 140], [215, 160], [225, 158], [235, 158], [245, 158], [255, 160],
  [222, 166], [235, 168], [248, 166], [235, 176], [205, 172], [265, 172],
];
const pose = Float64Array.from(face.flat());
const moving = face.map((_, i) => i);
const travel = face.map((_, i) => (i % 5) + 1);

describe('spacedPoints', () => {
  it('keeps every point where the face is shown large', () => {
    expect(spacedPoints(pose, moving, travel, 4, 16)).toEqual(moving);
  });

  it('of two points that would overlap, keeps the one that travels further', () => {
    const two = Float64Array.from([100, 100, 104, 100]);
    expect(spacedPoints(two, [0, 1], [2, 5], 1, 10)).toEqual([1]);
    expect(spacedPoints(two, [0, 1], [5, 2], 1, 10)).toEqual([0]);
    // Only the points given as moving count, in their order.
    expect(spacedPoints(two, [1, 0], [5, 2], 1, 10)).toEqual([1]);
  });

  it('shown small, no two kept dots closer than the gap, and every dropped one beside a kept one', () => {
    for (const width of [120, 200, 300, 400]) {
      const scale = width / 512;
      const gap = Math.round(Math.min(10, Math.max(5, width / 36))) + 6;
      const kept = spacedPoints(pose, moving, travel, scale, gap);
      const d = (a: number, b: number) => Math.hypot(pose[2 * a] - pose[2 * b], pose[2 * a + 1] - pose[2 * b + 1]) * scale;
      for (const a of kept) for (const b of kept) if (a !== b) expect(d(a, b)).toBeGreaterThanOrEqual(gap);
      for (const i of moving) if (!kept.includes(i)) expect(kept.some((k) => d(i, k) < gap)).toBe(true);
      expect(kept.length).toBeGreaterThan(0);
      expect(kept).toEqual([...kept].sort((a, b) => a - b));
    }
    // Fewer the smaller it is shown.
    const n = (w: number) => spacedPoints(pose, moving, travel, w / 512, Math.round(Math.min(10, Math.max(5, w / 36))) + 6).length;
    expect(n(120)).toBeLessThan(n(200));
    expect(n(200)).toBeLessThan(n(400));
  });
});
