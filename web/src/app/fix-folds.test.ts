import { describe, expect, it } from 'vitest';
import type { Pair } from '../editor/document.ts';
import { unfold } from './fix-folds.ts';

// A toy engine: the photo folds where an anchor moves past its neighbour (x order flips).
const neutral: Pair[] = [[10, 10], [20, 10], [30, 10], [40, 10]];
const folds = async (p: Pair[]) => {
  let n = 0;
  for (let i = 1; i < p.length; i++) if (p[i][0] <= p[i - 1][0]) n++;
  return n;
};

describe('Fix folds', () => {
  it('leaves a pose that does not fold alone', async () => {
    expect(await unfold(neutral, [[12, 10], [20, 14], [30, 10], [40, 10]], folds)).toBeNull();
  });

  it('pulls back only the anchor that moved too far for its place, in its own direction', async () => {
    // Anchor 0 moves 20 px right, past its neighbour 10 px away; anchors 2 and 3 move a
    // little (as most of an expression does) and must not change.
    const pose: Pair[] = [[30, 14], [20, 10], [30, 13], [41, 8]];
    const r = (await unfold(neutral, pose, folds))!;
    expect(await folds(r.positions)).toBe(0);
    expect(r.pulledBack).toEqual([0]);
    expect(r.positions.slice(1)).toEqual(pose.slice(1));
    // Still right and down, in the same proportion, and as far as it can go without folding.
    const [dx, dy] = [r.positions[0][0] - 10, r.positions[0][1] - 10];
    expect(dx / dy).toBeCloseTo(20 / 4, 5);
    expect(dx).toBeGreaterThan(9);
    expect(dx).toBeLessThan(10);
  });
});
