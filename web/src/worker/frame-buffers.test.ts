// The page's free frame buffers: handed back and taken again by size, and bounded.
import { describe, expect, it } from 'vitest';
import { FrameBuffers } from './frame-buffers.ts';

describe('FrameBuffers', () => {
  it('gives a buffer back only for its own size, once', () => {
    const b = new FrameBuffers();
    const buf = new ArrayBuffer(64);
    b.give(buf);
    expect(b.take(32)).toBeUndefined();
    expect(b.take(64)).toBe(buf);
    expect(b.take(64)).toBeUndefined();
  });

  it('keeps a few buffers of the newest two sizes only', () => {
    const b = new FrameBuffers();
    for (let i = 0; i < 10; i++) b.give(new ArrayBuffer(100));
    expect(b.bytes).toBe(300);
    b.give(new ArrayBuffer(200));
    b.give(new ArrayBuffer(400));
    // The oldest size (100) went when a third came.
    expect(b.take(100)).toBeUndefined();
    expect(b.bytes).toBe(600);
  });

  it('ignores what cannot be drawn into (nothing, or a buffer handed over elsewhere)', () => {
    const b = new FrameBuffers();
    const buf = new ArrayBuffer(16);
    structuredClone(buf, { transfer: [buf] });
    b.give(buf);
    b.give(undefined);
    expect(b.bytes).toBe(0);
  });
});
