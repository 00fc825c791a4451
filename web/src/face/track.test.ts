// The tracker's crop: held while a still face's landmarks only jitter, following a face that moves.
import { describe, expect, it } from 'vitest';
import { BOX_HOLD, followBox, type Box } from './track.ts';

const box = (x: number, y: number, side: number): Box => ({ x, y, width: side, height: side * 1.1 });

describe('followBox', () => {
  const here = box(100, 80, 200);
  it('keeps the crop while the face only jitters in it (under the hold, in centre and size)', () => {
    for (const [dx, dy, ds] of [[1, -1, 0], [-2, 3, 2], [0, 0, -4], [4, 0, 0]]) {
      expect(followBox(here, box(100 + dx - ds / 2, 80 + dy, 200 + ds))).toBe(here);
    }
  });
  it('follows a face that moved or came nearer, to exactly where its landmarks put it', () => {
    for (const next of [box(100 + 0.05 * 200, 80, 200), box(100, 80 - 10, 200), box(90, 75, 220), box(105, 83, 185)]) {
      expect(followBox(here, next)).toEqual(next);
    }
  });
  it('a hold of 0 follows every frame (the way the tracker was before)', () => {
    const next = box(100.5, 80, 200);
    expect(followBox(here, next, 0)).toEqual(next);
    expect(BOX_HOLD).toBeGreaterThan(0);
  });
});
