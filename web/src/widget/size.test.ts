import { describe, expect, it } from 'vitest';
import { frameSize, GROW_AT, MIN_WIDTH, naturalOf, SHRINK_AT } from './size.ts';

const photo = { width: 1024, height: 768 };

describe('frameSize', () => {
  it('draws a widget shown smaller than its photo at its size on the screen, the photo’s shape kept', () => {
    expect(frameSize(photo, 150)).toEqual({ width: 150, height: 113 });
    expect(frameSize(photo, 299.2)).toEqual({ width: 300, height: 225 });
  });

  it('keeps the photo’s size when the screen needs most of it, or more', () => {
    expect(frameSize(photo, 1024 * SHRINK_AT + 1)).toBeNull();
    expect(frameSize(photo, 1024)).toBeNull();
    expect(frameSize(photo, 2400)).toBeNull();
  });

  it('changes nothing for a canvas not laid out', () => {
    expect(frameSize(photo, 0)).toBeNull();
    expect(frameSize(photo, Number.NaN)).toBeNull();
  });

  it('grows with the canvas past the slack, up to the photo’s size, and shrinks with it', () => {
    const now = { width: 200, height: 150 };
    expect(frameSize(photo, 200 * GROW_AT - 1, now)).toBeNull();
    expect(frameSize(photo, 200 * GROW_AT, now)).toEqual({ width: 240, height: 180 });
    expect(frameSize(photo, 5000, now)).toEqual(photo);
    // The last step to the photo's own size is taken however small.
    expect(frameSize(photo, 1024, { width: 1000, height: 750 })).toEqual(photo);
    expect(frameSize(photo, 200 * SHRINK_AT, now)).toEqual({ width: 150, height: 113 });
    expect(frameSize(photo, 190, now)).toBeNull();
  });

  it('draws no thumbnail narrower than MIN_WIDTH (a smaller photo at its own size)', () => {
    expect(frameSize(photo, 10)).toEqual({ width: MIN_WIDTH, height: 36 });
    expect(frameSize({ width: 40, height: 40 }, 10)).toBeNull();
  });
});

describe('naturalOf', () => {
  it('takes the header’s size, turned when the decoded photo is turned (EXIF), else the decoding’s', () => {
    const shape = { width: 1024, height: 683 };
    // Decoded smaller, the same way round.
    expect(naturalOf(shape, { width: 300, height: 200 })).toEqual(shape);
    // Turned by its orientation.
    expect(naturalOf(shape, { width: 200, height: 300 })).toEqual({ width: 683, height: 1024 });
    // No size in the header.
    expect(naturalOf(null, { width: 640, height: 480 })).toEqual({ width: 640, height: 480 });
  });
});
