import { strFromU8, unzipSync } from 'fflate';
import { describe, expect, it } from 'vitest';
import { framesSink } from './export/frames.ts';
import { partRange } from './export/layout.js';
import type { Frame, SinkInput } from './export/sink.ts';
import { joinedDirectory, joinZips, readDirectory } from './zip-join.ts';

const W = 8, H = 6;
const input = (over: Partial<SinkInput> = {}): SinkInput => ({
  name: 'face', made: Date.UTC(2026, 11, 23, 12, 30, 10), dither: 'none', fps: 20, loopMode: 'loop', loopCount: 0, frameCount: 23, playbackOrder: [],
  image: { width: W, height: H, rgba: new Uint8Array(W * H * 4) }, ...over,
});
/** A stand-in for a PNG of frame k: bytes of a length and content of its own. */
const fakePng = (rgba: Uint8Array) => {
  const k = rgba[0];
  return Promise.resolve(Uint8Array.from({ length: 50 + ((k * 37) % 200) }, (_, i) => (i * 7 + k) & 255));
};
const frame = (k: number) => ({ rgba: () => new Uint8Array(W * H * 4).fill(k), addToGif: () => {}, followInGif: () => {} }) as unknown as Frame;

/** A zip of frames [from, to) of 23, as the part `index` of `of` (or the whole). */
async function zipOf(from: number, to: number, part?: { first: boolean; last: boolean }): Promise<Blob> {
  const sink = framesSink(input({ part }), fakePng);
  for (let k = from; k < to; k++) await sink.add(frame(k), k, k);
  const [file] = await sink.finish();
  return file.bytes as Blob;
}

describe('zips of frames made in parts, joined', () => {
  it('are byte for byte the zip one worker writes, for any number of parts', async () => {
    const whole = new Uint8Array(await (await zipOf(0, 23)).arrayBuffer());
    for (const of of [1, 2, 3, 7]) {
      const parts = await Promise.all(Array.from({ length: of }, (_, i) => {
        const [from, to] = partRange(23, i, of);
        return zipOf(from, to, { first: i === 0, last: i === of - 1 });
      }));
      // Only the last part has the manifest.
      for (const p of parts.slice(0, -1)) expect(Object.keys(unzipSync(new Uint8Array(await p.arrayBuffer())))).not.toContain('frames.json');
      const joined = new Uint8Array(await (await joinZips(parts)).arrayBuffer());
      expect(joined.length, `${of} parts`).toBe(whole.length);
      expect(Buffer.from(joined).equals(Buffer.from(whole)), `${of} parts`).toBe(true);
    }
    // And it reads back: every frame, its bytes, the manifest.
    const files = unzipSync(whole);
    expect(Object.keys(files)).toHaveLength(24);
    expect(files['frame-0017.png']).toEqual(await fakePng(new Uint8Array([17])));
    expect(JSON.parse(strFromU8(files['frames.json']))).toEqual({ frames: 23, width: W, height: H, pattern: 'frame-NNNN.png' });
  });

  it('past 4 GiB the records and the end take their ZIP64 form, and read back at the right offsets', async () => {
    // Two parts' records as if each part's entries took 5 GiB: the second part's entries
    // start past 4 GiB. (Only the directory is built: no 10 GiB of data.)
    const dir = await readDirectory(await zipOf(0, 5, { first: true, last: false }));
    const body = 5 * 2 ** 30;
    const tail = joinedDirectory([{ ...dir, body }, { ...dir, body }]);
    const bytes = new Uint8Array(tail.reduce((s, t) => s + t.length, 0));
    tail.reduce((o, t) => (bytes.set(t, o), o + t.length), 0);
    // A zip whose first 10 GiB are not there: reads past them come from `bytes`.
    const at = 2 * body;
    const fake = {
      size: at + bytes.length,
      slice: (a: number, b = at + bytes.length) => {
        if (a < at) throw new Error(`read inside the missing entries at ${a}`);
        return new Blob([bytes.slice(a - at, b - at)]);
      },
    } as unknown as Blob;
    const back = await readDirectory(fake);
    expect(back.body).toBe(at);
    expect(back.entries.map((e) => e.offset)).toEqual([...dir.entries.map((e) => e.offset), ...dir.entries.map((e) => e.offset + body)]);
    expect(back.entries.map((e) => [e.size, e.compressed])).toEqual([...dir.entries, ...dir.entries].map((e) => [e.size, e.compressed]));
    // The first part's records stay in their plain form; the second's carry the ZIP64 extra.
    const d = new DataView(bytes.buffer);
    expect(d.getUint32(42, true)).toBe(dir.entries[0].offset);
    const second = tail[dir.entries.length];
    expect(new DataView(second.buffer).getUint32(42, true)).toBe(0xffffffff);
    expect(new DataView(second.buffer).getUint16(30, true)).toBe(28);
    // The end: a ZIP64 end record, its locator, then the end record with its fields all ones.
    const end = tail[tail.length - 1];
    expect(end.length).toBe(98);
    const e = new DataView(end.buffer);
    expect(e.getUint32(0, true)).toBe(0x06064b50);
    expect(e.getUint32(56, true)).toBe(0x07064b50);
    expect(e.getUint32(76, true)).toBe(0x06054b50);
    expect(e.getUint32(76 + 16, true)).toBe(0xffffffff);
  });

  it('a part that is not a zip says so, with its code', async () => {
    await expect(joinZips([await zipOf(0, 3), new Blob([new Uint8Array(40)])])).rejects.toMatchObject({ code: 'WORKER_ERROR', message: expect.stringContaining('no end record') });
  });
});
