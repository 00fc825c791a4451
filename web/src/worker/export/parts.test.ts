import { describe, expect, it } from 'vitest';
import { FileParts } from './parts.ts';

describe('a file made in parts', () => {
  it('holds every part in order, in batches, whatever the count', async () => {
    const parts = new FileParts();
    const want: number[] = [];
    // 40 parts of 1 MB: two batches settle into the Blob on the way, the rest at the end.
    for (let k = 0; k < 40; k++) {
      const p = new Uint8Array(1 << 20).fill(k);
      parts.push(p);
      want.push(k);
    }
    parts.push(new Uint8Array(0));
    expect(parts.size).toBe(40 << 20);
    const blob = parts.finish('application/zip');
    expect(blob.type).toBe('application/zip');
    const bytes = new Uint8Array(await blob.arrayBuffer());
    expect(bytes.length).toBe(40 << 20);
    expect(want.every((k) => bytes[k << 20] === k && bytes[((k + 1) << 20) - 1] === k)).toBe(true);
  });
});

describe('a file a muxer writes at positions', () => {
  it('takes writes in order plus rewrites of its first megabyte, and refuses any other', async () => {
    const { PositionedFile } = await import('./parts.ts');
    const f = new PositionedFile();
    // A header with room left for an index, then 3 MB of data in 64 KB writes.
    f.write(new Uint8Array(32).fill(7), 0);
    for (let at = 1000; at < 1000 + (3 << 20); at += 1 << 16) f.write(new Uint8Array(1 << 16).fill((at >> 16) & 255), at);
    // The index written into the room at the end, and a size patched at byte 8.
    f.write(new Uint8Array(900).fill(9), 40);
    f.write(Uint8Array.of(1, 2, 3, 4), 8);
    expect(f.size).toBe(1000 + (3 << 20));
    const bytes = new Uint8Array(await f.finish('video/mp4').arrayBuffer());
    expect(bytes.length).toBe(1000 + (3 << 20));
    expect([bytes[0], bytes[8], bytes[11], bytes[12], bytes[40], bytes[939], bytes[940], bytes[1000]]).toEqual([7, 1, 4, 7, 9, 9, 0, 0]);
    expect(bytes[1000 + (2 << 20) + 5]).toBe((((1000 + (2 << 20)) >> 16) & 255));
    // Behind the head, only appending: a rewrite there is an error, not a broken file.
    expect(() => f.write(new Uint8Array(10), 2 << 20)).toThrow(/out of order/);
  });
});
