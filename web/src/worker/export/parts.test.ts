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
