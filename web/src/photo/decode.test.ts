import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { headerSize, sniff } from './decode.ts';

const astronaut = new Uint8Array(readFileSync(new URL('../../../tests/fixtures/astronaut.png', import.meta.url)));

describe('photo sniffing', () => {
  it('recognises formats by their bytes', () => {
    expect(sniff(astronaut)).toBe('png');
    expect(sniff(new Uint8Array([0xff, 0xd8, 0xff, 0xe0]))).toBe('jpeg');
    expect(sniff(new TextEncoder().encode('GIF89a......'))).toBe('gif');
    expect(sniff(new TextEncoder().encode('RIFF\0\0\0\0WEBPVP8 '))).toBe('webp');
    expect(sniff(new TextEncoder().encode('\0\0\0\x1cftypavif'))).toBe('avif');
    expect(sniff(new TextEncoder().encode('\0\0\0\x18ftypheic'))).toBe('heic');
    expect(sniff(new TextEncoder().encode('  <svg xmlns="http://www.w3.org/2000/svg"><script/></svg>'))).toBe('svg');
    expect(sniff(new TextEncoder().encode('hello, not an image'))).toBe('unknown');
  });

  it('reads the size from headers, so absurd sizes are refused before decoding', () => {
    expect(headerSize(astronaut, 'png')).toEqual({ width: 512, height: 512 });
    const huge = astronaut.slice(0, 64);
    new DataView(huge.buffer).setUint32(16, 50000);
    new DataView(huge.buffer).setUint32(20, 50000);
    expect(headerSize(huge, 'png')).toEqual({ width: 50000, height: 50000 });
    // A baseline JPEG: SOI, APP0 (len 16), SOF0 with height 300, width 400.
    const jpg = new Uint8Array([0xff, 0xd8, 0xff, 0xe0, 0, 16, ...new Array(14).fill(0), 0xff, 0xc0, 0, 17, 8, 1, 44, 1, 144, 3, 0, 0, 0]);
    expect(headerSize(jpg, 'jpeg')).toEqual({ width: 400, height: 300 });
  });
});
