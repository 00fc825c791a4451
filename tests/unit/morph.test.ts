// Two-photo morphing, as a person uses it from the command line and from a recipe: the ends
// are the two photos, the middle matches an independent reference (each photo warped to the
// mean shape by a piecewise-affine map written here, then blended), every method morphs
// without folding, and mistakes are said clearly.
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { GifReader } from 'omggif';
import { PNG } from 'pngjs';
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCoreNode } from '../../web/src/core/node.js';
import { emptyDoc, placeAnchors, type Pair } from '../../web/src/editor/document.ts';
import { landmarksToAnchors } from '../../web/src/face/anchors.ts';

const root = new URL('../../', import.meta.url).pathname;
const fx = (name: string) => join(root, 'tests', 'fixtures', name);
const tmp = mkdtempSync(join(tmpdir(), 'facewarp-morph-'));
const A = PNG.sync.read(readFileSync(fx('astronaut.png')));
const LM: Pair[] = JSON.parse(readFileSync(fx('astronaut-landmarks.json'), 'utf8'));
const W = 512;
const FACE = { x0: 170, x1: 340, y0: 70, y1: 260 };
let core: Awaited<ReturnType<typeof loadCoreNode>>;

function cli(...args: string[]) {
  const r = spawnSync(process.execPath, [join(root, 'cli', 'facewarp.js'), ...args], { encoding: 'utf8' });
  return { status: r.status, stdout: r.stdout, stderr: r.stderr };
}

// Photo B: the astronaut mirrored, shifted and darkened (another face for the warp: the
// eyes, nose and mouth sit elsewhere), with the same anchors placed on it in the same
// order: anchor i of B is anchor i's mirror partner of A, mirrored.
const SHIFT: Pair = [14, -9];
const B = new PNG({ width: W, height: W });
for (let y = 0; y < W; y++) for (let x = 0; x < W; x++) {
  const sx = Math.min(W - 1, Math.max(0, W - 1 - x + SHIFT[0]));
  const sy = Math.min(W - 1, Math.max(0, y - SHIFT[1]));
  for (let c = 0; c < 4; c++) B.data[(y * W + x) * 4 + c] = c === 3 ? 255 : Math.round(A.data[(sy * W + sx) * 4 + c] * 0.8 + 20 * (c === 2 ? 1 : 0));
}
const doc = placeAnchors(emptyDoc(W, W, 'a'), landmarksToAnchors(LM, W, W), false);
const aPts: Pair[] = doc.anchors.map((a) => [a.x, a.y]);
const bPts: Pair[] = doc.anchors.map((a, i) => {
  const p = doc.anchors[a.mirror ?? i];
  return [W - 1 - p.x + SHIFT[0], p.y + SHIFT[1]];
});
writeFileSync(join(tmp, 'a.png'), PNG.sync.write(A));
writeFileSync(join(tmp, 'b.png'), PNG.sync.write(B));
writeFileSync(join(tmp, 'a.json'), JSON.stringify(aPts));
writeFileSync(join(tmp, 'b.json'), JSON.stringify(bPts));
const morphArgs = (out: string, ...extra: string[]) => ['morph', '--image', join(tmp, 'a.png'), '--anchors', join(tmp, 'a.json'), '--image2', join(tmp, 'b.png'), '--anchors2', join(tmp, 'b.json'), '--out', out, '--quiet', ...extra];
const read = (f: string) => PNG.sync.read(readFileSync(f));

/** Bilinear, edge-clamped, at pixel-centre coordinates. */
function bilinear(img: PNG, x: number, y: number, c: number): number {
  const cx = Math.min(img.width - 1, Math.max(0, x));
  const cy = Math.min(img.height - 1, Math.max(0, y));
  const x0 = Math.floor(cx), y0 = Math.floor(cy);
  const x1 = Math.min(img.width - 1, x0 + 1), y1 = Math.min(img.height - 1, y0 + 1);
  const fx = cx - x0, fy = cy - y0;
  const at = (u: number, v: number) => img.data[(v * img.width + u) * 4 + c];
  return (at(x0, y0) * (1 - fx) + at(x1, y0) * fx) * (1 - fy) + (at(x0, y1) * (1 - fx) + at(x1, y1) * fx) * fy;
}

/** The reference: `img` warped from `src` to `dst` piecewise-affinely on the triangles
 * (index triples into src/dst), each output pixel mapped back by its barycentric
 * coordinates; pixels outside every triangle keep the photo. */
function pieceWarp(img: PNG, src: number[], dst: number[], tris: number[]): Float64Array {
  const out = new Float64Array(W * W * 4);
  for (let i = 0; i < W * W * 4; i++) out[i] = img.data[i];
  for (let t = 0; t < tris.length; t += 3) {
    const [i, j, k] = [tris[t], tris[t + 1], tris[t + 2]];
    const [ax, ay, bx, by, cx, cy] = [dst[2 * i], dst[2 * i + 1], dst[2 * j], dst[2 * j + 1], dst[2 * k], dst[2 * k + 1]];
    const det = (bx - ax) * (cy - ay) - (cx - ax) * (by - ay);
    if (Math.abs(det) < 1e-9) continue;
    for (let y = Math.max(0, Math.ceil(Math.min(ay, by, cy))); y <= Math.min(W - 1, Math.floor(Math.max(ay, by, cy))); y++) {
      for (let x = Math.max(0, Math.ceil(Math.min(ax, bx, cx))); x <= Math.min(W - 1, Math.floor(Math.max(ax, bx, cx))); x++) {
        const v = ((x - ax) * (cy - ay) - (cx - ax) * (y - ay)) / det;
        const w = ((bx - ax) * (y - ay) - (x - ax) * (by - ay)) / det;
        const u = 1 - v - w;
        if (u < -1e-9 || v < -1e-9 || w < -1e-9) continue;
        const sx = u * src[2 * i] + v * src[2 * j] + w * src[2 * k];
        const sy = u * src[2 * i + 1] + v * src[2 * j + 1] + w * src[2 * k + 1];
        for (let c = 0; c < 3; c++) out[(y * W + x) * 4 + c] = bilinear(img, sx, sy, c);
      }
    }
  }
  return out;
}

/** Mean absolute difference per channel inside the face box. */
function faceDiff(a: Uint8Array | Float64Array, b: Uint8Array | Float64Array): number {
  let sum = 0, n = 0;
  for (let y = FACE.y0; y < FACE.y1; y++) for (let x = FACE.x0; x < FACE.x1; x++) for (let c = 0; c < 3; c++) {
    sum += Math.abs(a[(y * W + x) * 4 + c] - b[(y * W + x) * 4 + c]);
    n++;
  }
  return sum / n;
}

beforeAll(async () => {
  core = await loadCoreNode();
});

describe('facewarp morph', () => {
  it('t = 0 gives photo A and t = 1 photo B, byte for byte', () => {
    for (const [t, want] of [['0', A], ['1', B]] as const) {
      const out = join(tmp, `end-${t}.png`);
      const r = cli(...morphArgs(out, '--t', t));
      expect(r.status, r.stderr).toBe(0);
      expect(Buffer.from(read(out).data).equals(Buffer.from(want.data)), `t = ${t}`).toBe(true);
    }
  });

  it('halfway matches both photos warped to the mean shape and blended (independent reference)', () => {
    const out = join(tmp, 'mid.png');
    const r = cli(...morphArgs(out, '--t', '0.5', '--filter', 'bilinear'));
    expect(r.status, r.stderr).toBe(0);
    const got = read(out).data;
    // The triangles (the core's Delaunay of each photo's own anchors and pins) are the only
    // thing taken from the core; the maps, the sampling and the blend are the reference's.
    const mesh = (pts: Pair[]) => {
      const w = new core.Warper(W, W, new Uint8Array(W * W * 4));
      w.setPinning(true, 0);
      w.setAnchors(new Float64Array(pts.flat()), new Float64Array(0));
      return { src: Array.from(w.allSources()), tris: Array.from(w.triangles()) };
    };
    const ma = mesh(aPts), mb = mesh(bPts);
    const n = aPts.length;
    const mean = aPts.flatMap((p, i) => [(p[0] + bPts[i][0]) / 2, (p[1] + bPts[i][1]) / 2]);
    const wa = pieceWarp(A, ma.src, [...mean, ...ma.src.slice(2 * n)], ma.tris);
    const wb = pieceWarp(B, mb.src, [...mean, ...mb.src.slice(2 * n)], mb.tris);
    const ref = wa.map((v, i) => (v + wb[i]) / 2);
    const d = faceDiff(got, ref);
    expect(d).toBeLessThanOrEqual(2);
    // And it is a morph: far from either photo alone.
    expect(faceDiff(got, A.data)).toBeGreaterThan(10);
    expect(faceDiff(got, B.data)).toBeGreaterThan(10);
  });

  it.each(['piecewise', 'smooth', 'rbf'])('%s morphs the Find-face layout without folding, every frame between the two photos', (method) => {
    const recipe = core.Recipe.parse(JSON.stringify({
      ...doc, method, keyframes: [{}, { duration: 1 }], animation: { frames: 5 },
      morph: { image: { width: W, height: W }, anchors: bPts },
    }));
    const m = recipe.createMorph(new Uint8Array(A.data), new Uint8Array(B.data), W, W);
    let last = -1;
    for (const t of recipe.frameTimes()) {
      const info = m.render(recipe.positionsAt(t), t);
      expect([t, info.foldedTriangles.length, info.foldPixels, info.secondPhotoFolds]).toEqual([t, 0, 0, 0]);
      // Each frame is further from A than the one before (within a level or two: the warps
      // of the two photos need not move apart evenly).
      const d = faceDiff(m.output(), A.data);
      expect(d).toBeGreaterThanOrEqual(last - 2);
      last = Math.max(last, d);
      info.free();
    }
    expect(faceDiff(m.output(), B.data)).toBe(0);
  });

  it('renders a morph recipe to a GIF from photo A to photo B, and the recipe it saved renders the same', () => {
    const gif = join(tmp, 'morph.gif');
    const saved = join(tmp, 'morph.recipe.json');
    const r = cli(...morphArgs(gif, '--seconds', '0.4', '--fps', '10', '--recipe-out', saved));
    expect(r.status, r.stderr).toBe(0);
    const reader = new GifReader(readFileSync(gif));
    expect(reader.numFrames()).toBe(5);
    const frame = (k: number) => {
      const px = new Uint8Array(W * W * 4);
      reader.decodeAndBlitFrameRGBA(k, px);
      return px;
    };
    // Palette colours (one palette for both photos, dithered): near each photo at its end,
    // far from the other.
    expect(faceDiff(frame(0), A.data)).toBeLessThan(8);
    expect(faceDiff(frame(4), B.data)).toBeLessThan(8);
    expect(faceDiff(frame(0), B.data)).toBeGreaterThan(30);
    expect(faceDiff(frame(4), A.data)).toBeGreaterThan(30);
    const recipe = JSON.parse(readFileSync(saved, 'utf8'));
    expect(recipe.morph.anchors.length).toBe(aPts.length);
    expect(recipe.morph.image.src).toBe('b.png');
    // The saved recipe names both photos beside it: `render` finds them.
    const png = join(tmp, 'from-recipe.png');
    const again = cli('render', saved, '--t', '1', '--out', png);
    expect(again.status, again.stderr).toBe(0);
    expect(Buffer.from(read(png).data).equals(Buffer.from(B.data))).toBe(true);
  });

  it('photo B at another size is scaled to A; another shape needs align face, which lays the faces on each other', () => {
    // B at 3/4 size, its anchors with it (pixel-centre rule).
    const small = new PNG({ width: 384, height: 384 });
    for (let y = 0; y < 384; y++) for (let x = 0; x < 384; x++) for (let c = 0; c < 4; c++) small.data[(y * 384 + x) * 4 + c] = Math.round(bilinear(B, (x + 0.5) / 0.75 - 0.5, (y + 0.5) / 0.75 - 0.5, c === 3 ? 0 : c)) * (c === 3 ? 0 : 1) + (c === 3 ? 255 : 0);
    writeFileSync(join(tmp, 'b-small.png'), PNG.sync.write(small));
    writeFileSync(join(tmp, 'b-small.json'), JSON.stringify(bPts.map(([x, y]) => [(x + 0.5) * 0.75 - 0.5, (y + 0.5) * 0.75 - 0.5])));
    const args = (out: string, ...extra: string[]) => ['morph', '--image', join(tmp, 'a.png'), '--anchors', join(tmp, 'a.json'), '--image2', join(tmp, 'b-small.png'), '--anchors2', join(tmp, 'b-small.json'), '--t', '1', '--out', out, '--quiet', ...extra];
    const out = join(tmp, 'scaled.png');
    expect(cli(...args(out)).status).toBe(0);
    expect(faceDiff(read(out).data, B.data)).toBeLessThan(6);
    // A wide photo B: refused under scale, named; under face, B's face lands on A's anchors.
    const wide = new PNG({ width: 700, height: W });
    for (let y = 0; y < W; y++) for (let x = 0; x < 700; x++) for (let c = 0; c < 4; c++) wide.data[(y * 700 + x) * 4 + c] = x >= 100 && x < 100 + W ? B.data[(y * W + x - 100) * 4 + c] : c === 3 ? 255 : 90;
    writeFileSync(join(tmp, 'b-wide.png'), PNG.sync.write(wide));
    writeFileSync(join(tmp, 'b-wide.json'), JSON.stringify(bPts.map(([x, y]) => [x + 100, y])));
    const wideArgs = (out: string, ...extra: string[]) => ['morph', '--image', join(tmp, 'a.png'), '--anchors', join(tmp, 'a.json'), '--image2', join(tmp, 'b-wide.png'), '--anchors2', join(tmp, 'b-wide.json'), '--out', out, '--quiet', ...extra];
    const refused = cli(...wideArgs(join(tmp, 'wide.png')));
    expect(refused.status).toBe(1);
    expect(refused.stderr).toMatch(/morph\.align.*700×512.*512×512.*"face"/);
    expect(refused.stderr).toContain('[BAD_RECIPE]');
    const aligned = join(tmp, 'aligned.png');
    const ok = cli(...wideArgs(aligned, '--align', 'face', '--t', '0'));
    expect(ok.status, ok.stderr).toBe(0);
    expect(Buffer.from(read(aligned).data).equals(Buffer.from(A.data))).toBe(true);
  });

  it('says clearly when the anchors do not match, and nothing is written', () => {
    writeFileSync(join(tmp, 'b-short.json'), JSON.stringify(bPts.slice(0, -3)));
    const out = join(tmp, 'never.png');
    const r = cli('morph', '--image', join(tmp, 'a.png'), '--anchors', join(tmp, 'a.json'), '--image2', join(tmp, 'b.png'), '--anchors2', join(tmp, 'b-short.json'), '--out', out);
    expect(r.status).toBe(1);
    expect(r.stderr).toMatch(new RegExp(`has ${aPts.length} points but .*b-short.json has ${aPts.length - 3}.*same anchors, in the same order.*\\[ANCHOR_COUNT_MISMATCH\\]`));
    expect(() => readFileSync(out)).toThrow();
    const missing = cli('morph', '--image', join(tmp, 'a.png'), '--anchors', join(tmp, 'a.json'), '--out', out);
    expect(missing.status).toBe(2);
    expect(missing.stderr).toContain('missing --image2');
  });
});
