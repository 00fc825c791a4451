import { describe, expect, it } from 'vitest';
import { addAnchor, emptyDoc, moveAnchors } from '../editor/document.ts';
import { estimateGif, estimateText } from './estimate.ts';

describe('GIF size estimate', () => {
  const photo = { width: 1000, height: 500 };
  let still = emptyDoc(1000, 500);
  for (const [x, y] of [[400, 200], [600, 200], [500, 300]]) still = addAnchor(still, x, y);
  const moving = moveAnchors(still, 'destination', new Map([[2, [530, 340]]]));

  it('scales to the export size and costs one full frame when nothing moves', () => {
    const e = estimateGif(still, photo, 512, 40, 'none');
    expect([e.width, e.height, e.frames]).toEqual([512, 256, 40]);
    expect(e.bytes).toBeCloseTo(512 * 256 * 0.7, 6);
  });

  it('grows with the area that moves and with the frame count; ordered dithering costs more', () => {
    const few = estimateGif(moving, photo, 512, 10, 'none').bytes;
    const many = estimateGif(moving, photo, 512, 40, 'none').bytes;
    expect(few).toBeGreaterThan(estimateGif(still, photo, 512, 10, 'none').bytes);
    expect(many).toBeGreaterThan(few);
    expect(estimateGif(moving, photo, 512, 40, 'ordered').bytes).toBeGreaterThan(many);
    // Frames past the first cost only the moving area (here a small part of the photo).
    expect(many).toBeLessThan(512 * 256 * 0.7 * 3);
  });

  it('reads as a person would say it', () => {
    expect(estimateText({ width: 512, height: 256, frames: 40, bytes: 1_234_567 })).toBe('512×256, 40 frames, about 1.2 MB');
    expect(estimateText({ width: 64, height: 64, frames: 2, bytes: 4_321 })).toBe('64×64, 2 frames, about 4 KB');
  });
});
