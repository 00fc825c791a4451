// The CLI reads photos as the app does: a JPEG's EXIF orientation turns it upright (all
// eight), a recipe made for another shape of photo is refused unless --stretch, and the
// formats it cannot read say so with their name.
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import jpeg from 'jpeg-js';
import { PNG } from 'pngjs';
import { describe, expect, it } from 'vitest';

const root = new URL('../../', import.meta.url).pathname;
const tmp = mkdtempSync(join(tmpdir(), 'fw-cli-photo-'));
const cli = (...args: string[]) => {
  const r = spawnSync(process.execPath, [join(root, 'cli', 'facewarp.js'), ...args], { encoding: 'utf8' });
  return { status: r.status, stderr: r.stderr };
};

type Img = { width: number; height: number; data: Uint8Array };
const at = (im: Img, x: number, y: number) => im.data.subarray((y * im.width + x) * 4, (y * im.width + x) * 4 + 4);
/** `im` turned by a geometric operation: each output pixel (x, y) comes from `from(x, y)`. */
function op(im: Img, swap: boolean, from: (x: number, y: number) => [number, number]): Img {
  const [w, h] = swap ? [im.height, im.width] : [im.width, im.height];
  const out = new Uint8Array(w * h * 4);
  for (let y = 0; y < h; y++) for (let x = 0; x < w; x++) out.set(at(im, ...from(x, y)), (y * w + x) * 4);
  return { width: w, height: h, data: out };
}
const flipH = (im: Img) => op(im, false, (x, y) => [im.width - 1 - x, y]);
const flipV = (im: Img) => op(im, false, (x, y) => [x, im.height - 1 - y]);
const rotCW = (im: Img) => op(im, true, (x, y) => [y, im.height - 1 - x]);
const rotCCW = (im: Img) => op(im, true, (x, y) => [im.width - 1 - y, x]);
const transpose = (im: Img) => op(im, true, (x, y) => [y, x]);
/** How a camera stores an upright picture under each orientation (EXIF 2.32, tag 0x0112):
 * the stored pixels are what the viewer turns by the tag to show the upright picture. */
const stored: Record<number, (im: Img) => Img> = {
  1: (im) => im,
  2: flipH,
  3: (im) => flipH(flipV(im)),
  4: flipV,
  5: transpose,
  6: rotCCW,
  7: (im) => flipH(flipV(transpose(im))),
  8: rotCW,
};

/** A JPEG of `im` with an APP1 EXIF segment stating orientation `o` (big-endian TIFF). */
function orientedJpeg(im: Img, o: number): Buffer {
  const body = jpeg.encode({ width: im.width, height: im.height, data: Buffer.from(im.data) }, 95).data;
  const tiff = Buffer.from([0x4d, 0x4d, 0, 42, 0, 0, 0, 8, 0, 1, 0x01, 0x12, 0, 3, 0, 0, 0, 1, 0, o, 0, 0, 0, 0, 0, 0]);
  const payload = Buffer.concat([Buffer.from('Exif\0\0', 'latin1'), tiff]);
  const app1 = Buffer.concat([Buffer.from([0xff, 0xe1, (payload.length + 2) >> 8, (payload.length + 2) & 255]), payload]);
  return Buffer.concat([body.subarray(0, 2), app1, body.subarray(2)]);
}

// The upright picture: a 200×120 crop of the astronaut (not square, not symmetric).
const A = PNG.sync.read(readFileSync(join(root, 'tests', 'fixtures', 'astronaut.png')));
const upright: Img = { width: 200, height: 120, data: new Uint8Array(200 * 120 * 4) };
for (let y = 0; y < 120; y++) upright.data.set(A.data.subarray(((60 + y) * 512 + 150) * 4, ((60 + y) * 512 + 350) * 4), y * 200 * 4);
const recipe = JSON.stringify({ format: 'facewarp-recipe', version: 1, image: { width: 200, height: 120 }, anchors: [{ x: 100, y: 60 }], keyframes: [{}] });
writeFileSync(join(tmp, 'r.json'), recipe);

describe('the CLI reads photos as the app does', () => {
  it.each([1, 2, 3, 4, 5, 6, 7, 8])('EXIF orientation %i: the photo comes out upright', (o) => {
    const s = stored[o](upright);
    expect([s.width, s.height]).toEqual(o >= 5 ? [120, 200] : [200, 120]);
    writeFileSync(join(tmp, `o${o}.jpg`), orientedJpeg(s, o));
    const out = join(tmp, `o${o}.png`);
    const r = cli('render', join(tmp, 'r.json'), '--image', join(tmp, `o${o}.jpg`), '--out', out);
    expect(r.status, r.stderr).toBe(0);
    const png = PNG.sync.read(readFileSync(out));
    expect([png.width, png.height]).toEqual([200, 120]);
    let diff = 0;
    for (let i = 0; i < png.data.length; i += 4) diff += Math.abs(png.data[i] - upright.data[i]) + Math.abs(png.data[i + 1] - upright.data[i + 1]);
    // Within JPEG's loss of the upright picture (turned wrongly it is 40+ levels off).
    expect(diff / (png.data.length / 2)).toBeLessThan(4);
  });

  it('a recipe for a photo of another shape is refused, naming both sizes, unless --stretch', () => {
    const s = stored[6](upright);
    writeFileSync(join(tmp, 'raw6.jpg'), jpeg.encode({ width: s.width, height: s.height, data: Buffer.from(s.data) }, 95).data);
    // The same pixels without their orientation tag: 120×200, sideways for this recipe.
    const out = join(tmp, 'never.png');
    const r = cli('render', join(tmp, 'r.json'), '--image', join(tmp, 'raw6.jpg'), '--out', out);
    expect(r.status).toBe(1);
    expect(r.stderr).toMatch(/200×120 photo and this photo is 120×200.*--stretch.*\[ASPECT_MISMATCH\]/);
    expect(() => readFileSync(out)).toThrow();
    expect(cli('render', join(tmp, 'r.json'), '--image', join(tmp, 'raw6.jpg'), '--stretch', '--out', out).status).toBe(0);
    // 0.5 % off is the same shape (rounding when a photo was resized).
    writeFileSync(join(tmp, 'r2.json'), recipe.replace('"width":200', '"width":201'));
    expect(cli('render', join(tmp, 'r2.json'), '--image', join(tmp, 'o1.png'), '--out', join(tmp, 'ok.png')).status).toBe(0);
  });

  it.each([
    ['WebP', Buffer.concat([Buffer.from('RIFF'), Buffer.from([26, 0, 0, 0]), Buffer.from('WEBPVP8 '), Buffer.alloc(14)])],
    ['GIF', Buffer.concat([Buffer.from('GIF89a'), Buffer.alloc(20)])],
    ['AVIF', Buffer.concat([Buffer.from([0, 0, 0, 28]), Buffer.from('ftypavif'), Buffer.alloc(20)])],
  ])('%s is named and refused as a format the command line does not read', (name, bytes) => {
    writeFileSync(join(tmp, `x.${name}`), bytes);
    const r = cli('render', join(tmp, 'r.json'), '--image', join(tmp, `x.${name}`), '--out', join(tmp, 'x.png'));
    expect(r.status).toBe(1);
    expect(r.stderr).toContain(`is a${name === 'AVIF' ? 'n' : ''} ${name}`);
    expect(r.stderr).toContain('[UNSUPPORTED_FORMAT]');
  });
});

describe('video from the command line', () => {
  it('says video is the app’s, and what the command line writes instead', () => {
    for (const out of ['anim.mp4', 'anim.webm']) {
      const r = cli('render', join(tmp, 'r.json'), '--image', join(root, 'tests', 'fixtures', 'astronaut.png'), '--out', join(tmp, out));
      expect(r.status).toBe(2);
      expect(r.stderr).toMatch(/video is made by the app .*WebCodecs.*\.gif/);
    }
  });
});
