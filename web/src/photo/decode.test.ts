import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { headerSize, readSize, sniff } from './decode.ts';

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

describe('photo size before decoding', () => {
  const be16 = (v: number) => [v >> 8, v & 255];
  /** A JPEG head: SOI, `app` bytes of APP1 segments, then a frame header of w×h. */
  function jpeg(app: number, w: number, h: number, sosFirst = false): Blob {
    const parts: number[][] = [[0xff, 0xd8]];
    for (let left = app; left > 0;) {
      const n = Math.min(left, 65533);
      parts.push([0xff, 0xe1, ...be16(n + 2), ...new Array(n).fill(0x41)]);
      left -= n;
    }
    if (sosFirst) parts.push([0xff, 0xda, 0, 2]);
    parts.push([0xff, 0xc0, 0, 17, 8, ...be16(h), ...be16(w), 3, 1, 0x22, 0, 2, 0x11, 1, 3, 0x11, 1]);
    return new Blob(parts.map((p) => new Uint8Array(p)));
  }
  const head = async (b: Blob) => new Uint8Array(await b.slice(0, 256 * 1024).arrayBuffer());

  it('finds a JPEG frame header after hundreds of KB of other segments', async () => {
    const b = jpeg(600 * 1024, 20000, 20000);
    expect(await readSize(b, await head(b), 'jpeg')).toEqual({ width: 20000, height: 20000 });
    const small = jpeg(10, 640, 480);
    expect(await readSize(small, await head(small), 'jpeg')).toEqual({ width: 640, height: 480 });
  });

  it('says it does not know when a JPEG gives no frame header before its scan', async () => {
    const b = jpeg(1000, 640, 480, true);
    expect(await readSize(b, await head(b), 'jpeg')).toBeNull();
  });

  it('finds an AVIF’s size in its meta box, even after the image data', async () => {
    const box = (type: string, body: number[]) => {
      const size = 8 + body.length;
      return [size >>> 24, (size >> 16) & 255, (size >> 8) & 255, size & 255, ...[...type].map((c) => c.charCodeAt(0)), ...body];
    };
    const u32 = (v: number) => [v >>> 24, (v >> 16) & 255, (v >> 8) & 255, v & 255];
    const ispe = (w: number, h: number) => box('ispe', [0, 0, 0, 0, ...u32(w), ...u32(h)]);
    const meta = box('meta', [0, 0, 0, 0, ...box('hdlr', new Array(24).fill(0)), ...box('iprp', box('ipco', [...ispe(320, 240), ...ispe(12000, 9000)]))]);
    const ftyp = box('ftyp', [...'avifmif1'].map((c) => c.charCodeAt(0)));
    const mdatBody = new Uint8Array(2 * 1024 * 1024);
    const mdatHead = new Uint8Array([...u32(8 + mdatBody.length), ...[...'mdat'].map((c) => c.charCodeAt(0))]);
    const b = new Blob([new Uint8Array(ftyp), mdatHead, mdatBody, new Uint8Array(meta)]);
    expect(await readSize(b, await head(b), 'avif')).toEqual({ width: 12000, height: 9000 });
  });
});
