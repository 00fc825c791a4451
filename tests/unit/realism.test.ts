// How real the faces look, measured on the photo with the Find-face anchor layout and each
// named expression at 100 %: the paper's RBF form stays local (the moving parts of the face
// change, nothing else). (Past 400 lines: every block measures the same two faces, their
// Find-face layouts and the same pixel helpers, which load once per file; split, each part
// would decode and lay out the faces again.)
import { readFileSync } from 'node:fs';
import { PNG } from 'pngjs';
import { describe, expect, it } from 'vitest';
import { loadCoreNode } from '../../web/src/core/node.js';
import { emptyDoc, placeAnchors, type Pair, type RecipeDoc } from '../../web/src/editor/document.ts';
import { landmarksToAnchors } from '../../web/src/face/anchors.ts';
import { EXPRESSIONS, expressionPose } from '../../web/src/face/presets.ts';

const core = await loadCoreNode();
const fixture = (n: string) => new URL(`../fixtures/${n}`, import.meta.url);
const photo = PNG.sync.read(readFileSync(fixture('astronaut.png')));
const LM: Pair[] = JSON.parse(readFileSync(fixture('astronaut-landmarks.json'), 'utf8'));
const NAMED = Object.entries(EXPRESSIONS).filter(([, e]) => e.group === 'expression').map(([k]) => k);

/** The Find-face recipe for the astronaut, posed with one expression. */
function posed(expression: string, method: string): RecipeDoc {
  const doc = placeAnchors(emptyDoc(512, 512, 'astronaut'), landmarksToAnchors(LM, 512, 512), false);
  const neutral = doc.anchors.map((a) => [a.x, a.y] as Pair);
  const pose = expressionPose(doc.anchors, neutral, [{ expression, intensity: 1 }]);
  return { ...doc, method, keyframes: [{ name: 'neutral' }, { name: expression, positions: pose }] };
}

/** The same face at another size and place (a small face of a group photo, say). */
function smallFace(scale: number, at: Pair): Pair[] {
  return LM.map(([x, y]) => [at[0] + (x - 223) * scale, at[1] + (y - 128) * scale]);
}

/** The astronaut's face with the mouth closed: the inner lips on their meeting line, the
 * lower lip a little up (a face that does not smile with its teeth). */
function closedMouth(): Pair[] {
  const out = LM.map((p) => [p[0], p[1]] as Pair);
  for (const [a, b] of [[61, 67], [62, 66], [63, 65]]) {
    const mid = (LM[a][1] + LM[b][1]) / 2;
    out[a] = [LM[a][0], mid];
    out[b] = [LM[b][0], mid];
  }
  for (const i of [55, 56, 57, 58, 59]) out[i] = [LM[i][0], LM[i][1] - 0.4 * (LM[66][1] - LM[62][1])];
  return out;
}

/** Marie Curie's face, cut from the Solvay photo and upscaled ×3 (tests/fixtures/README.md). */
function curiePhoto(): PNG {
  const im = PNG.sync.read(readFileSync(fixture('solvay1927.png')));
  const [cx, cy, R, S] = [486, 258, 75, 3];
  const N = 2 * R * S;
  const out = new PNG({ width: N, height: N });
  const at = (x: number, y: number, c: number) => im.data[(Math.min(im.height - 1, Math.max(0, y)) * im.width + Math.min(im.width - 1, Math.max(0, x))) * 4 + c];
  for (let y = 0; y < N; y++) for (let x = 0; x < N; x++) {
    const sx = cx - R + (x + 0.5) / S - 0.5, sy = cy - R + (y + 0.5) / S - 0.5;
    const x0 = Math.floor(sx), y0 = Math.floor(sy), fx = sx - x0, fy = sy - y0;
    for (let c = 0; c < 4; c++) out.data[(y * N + x) * 4 + c] = Math.round((at(x0, y0, c) * (1 - fx) + at(x0 + 1, y0, c) * fx) * (1 - fy) + (at(x0, y0 + 1, c) * (1 - fx) + at(x0 + 1, y0 + 1, c) * fx) * fy);
  }
  return out;
}
const CURIE: Pair[] = JSON.parse(readFileSync(fixture('solvay-curie-landmarks.json'), 'utf8'));

function render(doc: RecipeDoc) {
  const r = core.Recipe.parse(JSON.stringify(doc));
  const w = r.createWarper(new Uint8Array(photo.data));
  const info = w.render(r.positionsAt(1));
  const out = { pixels: new Uint8Array(w.output()), foldPixels: info.foldPixels, affineFrom: info.affineFrom };
  info.free();
  w.free();
  r.free();
  return out;
}

const changed = (a: Uint8Array) => {
  let n = 0;
  for (let i = 0; i < a.length; i += 4) if (a[i] !== photo.data[i] || a[i + 1] !== photo.data[i + 1] || a[i + 2] !== photo.data[i + 2]) n++;
  return n;
};

describe('rbf-paper', () => {
  it.each(NAMED)('%s: its affine part comes from the still anchors, so only the face changes, as with rbf', (expression) => {
    const paper = render(posed(expression, 'rbf-paper'));
    const rbf = render(posed(expression, 'rbf'));
    expect(paper.affineFrom).toMatch(/anchors that hold still/);
    expect(rbf.affineFrom).toBe('');
    // Far under the 99 % of the frame the first version moved.
    expect(changed(paper.pixels) / (512 * 512)).toBeLessThan(0.12);
    let worst = 0;
    for (let i = 0; i < paper.pixels.length; i++) worst = Math.max(worst, Math.abs(paper.pixels[i] - rbf.pixels[i]));
    expect(worst).toBeLessThanOrEqual(1);
    expect(paper.foldPixels).toBe(rbf.foldPixels);
  });
});

describe('rbf renders the map it fitted', () => {
  const cases: [string, Pair[], number][] = [['the astronaut', LM, 512], ['a face of a group photo (inter-ocular ≈ 30 px)', smallFace(0.65, [300, 260]), 512]];
  for (const [face, lm, side] of cases) {
    it.each(NAMED)(`${face}, %s: within 0.05 px of the exact map at every pixel the Gaussians reach`, (expression) => {
      const doc = placeAnchors(emptyDoc(side, side, 'face'), landmarksToAnchors(lm, side, side), false);
      const neutral = doc.anchors.map((a) => [a.x, a.y] as Pair);
      const pose = expressionPose(doc.anchors, neutral, [{ expression, intensity: 1 }]);
      const r = core.Recipe.parse(JSON.stringify({ ...doc, method: 'rbf', keyframes: [{ name: 'neutral' }, { name: expression, positions: pose }] }));
      const w = r.createWarper(new Uint8Array(side * side * 4));
      const err = w.rbfMapError(r.positionsAt(1));
      w.free();
      r.free();
      expect(err).toBeLessThan(0.05);
    });
  }
});

describe('rbf stays local, and smooth at the mouth', () => {
  // Winks are the lids' job (their folds are redrawn piecewise, whose triangles reach past
  // the lids' small sigmas; so is a big smile's squint): here the expressions that move
  // brows, mouth and jaw. Measured on this layout: 0–0.5 % of changed pixels lie beyond 3
  // sigma of every moved anchor (2.1–2.8 % on a big smile, whose squinting lids are redrawn)
  // (0.3–2.2 % before the Gaussians were tapered to zero at 3 sigma, 12–36 % before still
  // anchors were narrowed and sigma went by region); the smallest Jacobian determinant
  // around the mouth 0.11–0.65 (−0.45 on a big smile before, with 26 folded pixels).
  const faceOnly = NAMED.filter((k) => !k.startsWith('wink'));
  const curie = curiePhoto();
  it.each(faceOnly)('%s on Marie Curie: the motion stays within 3 sigma of the moved anchors', (expression) => {
    const doc = placeAnchors(emptyDoc(450, 450, 'curie'), landmarksToAnchors(CURIE, 450, 450), false);
    const src = doc.anchors.map((a) => [a.x, a.y] as Pair);
    const pose = expressionPose(doc.anchors, src, [{ expression, intensity: 1 }]);
    const r = core.Recipe.parse(JSON.stringify({ ...doc, method: 'rbf', keyframes: [{}, { positions: pose }] }));
    const w = r.createWarper(new Uint8Array(curie.data));
    const info = w.render(r.positionsAt(1));
    const redrawn = info.piecewiseTriangles;
    info.free();
    const out = w.output();
    const sig = w.sigmas();
    const moved = src.map((_, i) => i).filter((i) => pose[i][0] !== src[i][0] || pose[i][1] !== src[i][1]);
    let changedPx = 0, far = 0;
    for (let y = 0; y < 450; y++) for (let x = 0; x < 450; x++) {
      const k = (y * 450 + x) * 4;
      if (out[k] === curie.data[k] && out[k + 1] === curie.data[k + 1] && out[k + 2] === curie.data[k + 2]) continue;
      changedPx++;
      if (moved.every((i) => Math.hypot(x - pose[i][0], y - pose[i][1]) > 3 * sig[i])) far++;
    }
    expect(changedPx).toBeGreaterThan(3000);
    // Where RBF folds (lids squeezed by a big smile's cheeks) the folds are redrawn by the
    // piecewise map, seamlessly, on triangles reaching past the lids' small sigmas.
    expect(far / changedPx).toBeLessThan(redrawn > 0 ? 0.05 : 0.01);
    w.free();
    r.free();
  });
  it.each(faceOnly)('%s: no fold, the motion stays near the moved anchors, no dimple at the mouth', (expression) => {
    const doc = posed(expression, 'rbf');
    const r = core.Recipe.parse(JSON.stringify(doc));
    const w = r.createWarper(new Uint8Array(photo.data));
    const d = r.positionsAt(1);
    const info = w.render(d);
    expect(info.foldPixels).toBe(0);
    const out = w.output();
    const sig = w.sigmas();
    const pose = doc.keyframes[1].positions!;
    const moved = doc.anchors.map((_, i) => i).filter((i) => pose[i][0] !== doc.anchors[i].x || pose[i][1] !== doc.anchors[i].y);
    let changedPx = 0;
    let far = 0;
    for (let y = 0; y < 512; y++) for (let x = 0; x < 512; x++) {
      const k = (y * 512 + x) * 4;
      if (out[k] === photo.data[k] && out[k + 1] === photo.data[k + 1] && out[k + 2] === photo.data[k + 2]) continue;
      changedPx++;
      if (moved.every((i) => Math.hypot(x - pose[i][0], y - pose[i][1]) > 3 * sig[i])) far++;
    }
    expect(far / changedPx).toBeLessThan(info.piecewiseTriangles > 0 ? 0.05 : 0.01);
    const mouth = pose.filter((_, i) => (doc.anchors[i].landmark ?? -1) >= 48);
    const box = [Math.min(...mouth.map((p) => p[0])) - 8, Math.max(...mouth.map((p) => p[0])) + 8, Math.min(...mouth.map((p) => p[1])) - 8, Math.max(...mouth.map((p) => p[1])) + 8];
    let minDet = Infinity;
    for (let y = Math.floor(box[2]); y < box[3]; y++) for (let x = Math.floor(box[0]); x < box[1]; x++) {
      const q = w.mapPoint(d, x, y)!, qx = w.mapPoint(d, x + 1, y)!, qy = w.mapPoint(d, x, y + 1)!;
      minDet = Math.min(minDet, (qx[0] - q[0]) * (qy[1] - q[1]) - (qy[0] - q[0]) * (qx[1] - q[1]));
    }
    expect(minDet).toBeGreaterThan(0);
    info.free();
    w.free();
    r.free();
  });

  it('sigma goes by region of the face: widest at the mouth corners, narrowest at the eyes; a recipe-wide or own sigma wins', () => {
    const doc = posed('happy', 'rbf');
    const sigmaOf = (d: RecipeDoc) => {
      const r = core.Recipe.parse(JSON.stringify(d));
      const w = r.createWarper(new Uint8Array(photo.data));
      const s = Array.from(w.sigmas() as Float64Array);
      w.free();
      r.free();
      return s;
    };
    const s = sigmaOf(doc);
    const at = (lm: number) => s[doc.anchors.findIndex((a) => a.landmark === lm)];
    expect(at(48)).toBeGreaterThan(at(19));
    expect(at(19)).toBeGreaterThan(at(37));
    expect(at(54)).toBeCloseTo(at(48), 6);
    expect(sigmaOf({ ...doc, sigma: 6 }).slice(0, doc.anchors.length).every((v) => v === 6)).toBe(true);
    const own = structuredClone(doc);
    own.anchors[doc.anchors.findIndex((a) => a.landmark === 48)].sigma = 2.5;
    const so = sigmaOf(own);
    expect(so[doc.anchors.findIndex((a) => a.landmark === 48)]).toBe(2.5);
  });
});

describe('smooth has no creases', () => {
  it.each(['big-smile', 'surprise', 'happy'])('%s: the derivative is continuous across the moving triangles\' edges (piecewise jumps there); anchors land; still triangles stay', (expression) => {
    const maps = Object.fromEntries(['piecewise', 'smooth'].map((m) => {
      const doc = posed(expression, m);
      const r = core.Recipe.parse(JSON.stringify(doc));
      const w = r.createWarper(new Uint8Array(photo.data));
      return [m, { doc, r, w, d: r.positionsAt(1) }];
    }));
    const { doc, w, d } = maps.smooth;
    const pose = doc.keyframes[1].positions!;
    // Every anchor lands where it was sent.
    for (let i = 0; i < doc.anchors.length; i += 3) {
      const q = w.mapPoint(d, pose[i][0], pose[i][1])!;
      expect(Math.hypot(q[0] - doc.anchors[i].x, q[1] - doc.anchors[i].y)).toBeLessThan(1e-6);
    }
    // Across each edge between two moving anchors: the slope just left and right of its
    // midpoint, along the edge's normal.
    const tris = Array.from(maps.piecewise.w.triangles() as Uint32Array);
    const all = Array.from(maps.piecewise.w.allSources() as Float64Array);
    const nUser = doc.anchors.length;
    const dstOf = (i: number): Pair => (i < nUser ? pose[i] : [all[2 * i], all[2 * i + 1]]);
    const moving = (i: number) => i < nUser && (pose[i][0] !== doc.anchors[i].x || pose[i][1] !== doc.anchors[i].y);
    const edges = new Set<string>();
    for (let t = 0; t < tris.length; t += 3) for (let k = 0; k < 3; k++) {
      const [a, b] = [tris[t + k], tris[t + ((k + 1) % 3)]];
      if (moving(a) && moving(b)) edges.add(`${Math.min(a, b)},${Math.max(a, b)}`);
    }
    const jump = (m: 'piecewise' | 'smooth', a: Pair, b: Pair, h: number, e: number) => {
      const { w: wm, d: dm } = maps[m];
      const mid: Pair = [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2];
      const len = Math.hypot(b[0] - a[0], b[1] - a[1]);
      const n: Pair = [-(b[1] - a[1]) / len, (b[0] - a[0]) / len];
      const at = (s: number) => wm.mapPoint(dm, mid[0] + n[0] * s, mid[1] + n[1] * s)!;
      const slope = (s0: number, s1: number) => { const p = at(s0), q = at(s1); return [(q[0] - p[0]) / (s1 - s0), (q[1] - p[1]) / (s1 - s0)]; };
      const [l, r] = [slope(-h, -e), slope(e, h)];
      return Math.hypot(l[0] - r[0], l[1] - r[1]);
    };
    // Slopes over a short stretch each side of the edge: a crease keeps its jump however
    // short the stretch; a smooth map's slopes differ only by its curvature over it (which
    // can be strong in a sliver: the inner-lip corner sits 1 px from the outer one).
    const jumps = { piecewise: [] as number[], smooth: [] as number[] };
    const fine = { piecewise: [] as number[], smooth: [] as number[] };
    for (const key of edges) {
      const [a, b] = key.split(',').map(Number);
      for (const m of ['piecewise', 'smooth'] as const) {
        jumps[m].push(jump(m, dstOf(a), dstOf(b), 0.04, 0.002));
        fine[m].push(jump(m, dstOf(a), dstOf(b), 2e-4, 1e-6));
      }
    }
    expect(edges.size).toBeGreaterThan(20);
    const mean = (v: number[]) => v.reduce((s, x) => s + x, 0) / v.length;
    expect(mean(jumps.piecewise)).toBeGreaterThan(0.05);
    // At a pixel's scale smooth bends far less across edges than piecewise creases…
    expect(mean(jumps.smooth)).toBeLessThan(mean(jumps.piecewise) / 5);
    // …and at the edge itself there is no jump at all (piecewise keeps its).
    expect(Math.max(...fine.smooth)).toBeLessThan(0.02);
    expect(mean(fine.piecewise)).toBeGreaterThan(0.05);
    // The photo where no anchor of a triangle moves: pixels far from the face are the photo's.
    const info = w.render(d);
    expect(info.foldedTriangles.length).toBe(0);
    info.free();
    const out = w.output();
    for (const [x, y] of [[20, 20], [480, 300], [256, 480], [60, 400]]) {
      const k = (y * 512 + x) * 4;
      expect([out[k], out[k + 1], out[k + 2]]).toEqual([photo.data[k], photo.data[k + 1], photo.data[k + 2]]);
    }
    for (const m of Object.values(maps)) { m.w.free(); m.r.free(); }
  });
});

describe('closing eyes, and expressions combined', () => {
  const pose2 = (lm: Pair[], side: number, mix: { expression: string; intensity: number }[], method: string) => {
    const doc = placeAnchors(emptyDoc(side, side, 'face'), landmarksToAnchors(lm, side, side), false);
    const pose = expressionPose(doc.anchors, doc.anchors.map((a) => [a.x, a.y] as Pair), mix);
    return { ...doc, method, keyframes: [{ name: 'neutral' }, { name: 'mix', positions: pose }] } as RecipeDoc;
  };
  const folds = (doc: RecipeDoc) => {
    const r = core.Recipe.parse(JSON.stringify(doc));
    const side = doc.image.width;
    const w = r.createWarper(new Uint8Array(side * side * 4));
    try {
      const info = w.render(r.positionsAt(1));
      const n = info.foldPixels + info.foldedTriangles.length;
      info.free();
      return n;
    } finally {
      w.free();
      r.free();
    }
  };
  // Marie Curie from the Solvay photo (a 450² crop, tests/fixtures/README.md): another face,
  // old, in black and white, with a closed mouth, as Find face placed its landmarks.
  const faces: [string, Pair[], number][] = [['the astronaut', LM, 512], ['a group-photo-sized face', smallFace(0.65, [300, 260]), 512], ['a closed mouth', closedMouth(), 512], ['Marie Curie', CURIE, 450]];

  for (const [face, lm, side] of faces) {
    it.each(['piecewise', 'smooth', 'rbf'])(`${face}: a wink closes the lid without folding the photo and is never refused (%s)`, (method) => {
      for (const wink of ['wink-left', 'wink-right']) {
        const doc = pose2(lm, side, [{ expression: wink, intensity: 1 }], method);
        // The upper lid comes down to just above the lower one (at least 0.75 px).
        const at = (l: number) => doc.keyframes[1].positions![doc.anchors.findIndex((a) => a.landmark === l)];
        const [up, low] = wink === 'wink-left' ? [at(44), at(46)] : [at(37), at(41)];
        expect(low[1] - up[1]).toBeGreaterThanOrEqual(0.7);
        expect(folds(doc)).toBe(0);
      }
    });
  }

  it('no named expression, nor any pair of them, folds at 100 % on either face with piecewise, smooth or rbf', () => {
    const bad: string[] = [];
    for (const [face, lm, side] of faces) for (let i = 0; i < NAMED.length; i++) for (let j = i; j < NAMED.length; j++) {
      const mix = i === j ? [{ expression: NAMED[i], intensity: 1 }] : [{ expression: NAMED[i], intensity: 1 }, { expression: NAMED[j], intensity: 1 }];
      for (const method of ['piecewise', 'smooth', 'rbf']) {
        const n = folds(pose2(lm, side, mix, method));
        if (n > 0) bad.push(`${face} ${method} ${mix.map((m) => m.expression).join('+')}: ${n}`);
      }
    }
    expect(bad).toEqual([]);
  });
});

describe('a dropping jaw', () => {
  it.each(['surprise', 'fear', 'au26'])('%s: the neck compresses evenly under the chin (no V pushed into the collar), and the collar below holds still', (expression) => {
    const doc = posed(expression, 'piecewise');
    const r = core.Recipe.parse(JSON.stringify(doc));
    const w = r.createWarper(new Uint8Array(photo.data));
    const d = r.positionsAt(1);
    const at = (l: number) => doc.anchors[doc.anchors.findIndex((a) => a.landmark === l)];
    const eye = (from: number) => [0, 1].map((c) => LM.slice(from, from + 6).reduce((t, p) => t + p[c], 0) / 6);
    const [er, el] = [eye(36), eye(42)];
    const iod = Math.hypot(el[0] - er[0], el[1] - er[1]);
    const chin = at(8);
    // Across the neck a fifth of an eye distance below the chin: the vertical map's slope
    // changes gradually from jaw point 6 to 10 (a V is one sharp change under the chin).
    const y = chin.y + 0.2 * iod;
    const xs: number[] = [];
    for (let x = at(6).x; x <= at(10).x; x += 2) xs.push(x);
    const v = xs.map((x) => w.mapPoint(d, x, y)![1] - y);
    let worst = 0;
    for (let i = 1; i + 1 < v.length; i++) worst = Math.max(worst, Math.abs(v[i + 1] - 2 * v[i] + v[i - 1]));
    // Measured: 0.44 px (0.81 with one still point under the chin every other jaw point).
    expect(worst).toBeLessThan(0.55);
    // The collar, 0.7 eye distances below the chin: exactly still.
    for (const x of [at(7).x, chin.x, at(9).x]) {
      const q = w.mapPoint(d, x, chin.y + 0.7 * iod)!;
      expect(Math.hypot(q[0] - x, q[1] - (chin.y + 0.7 * iod))).toBeLessThan(1e-9);
    }
    w.free();
    r.free();
  });
});

describe('an opening mouth', () => {
  const faces: [string, PNG, Pair[]][] = [
    ['the astronaut (teeth showing)', photo, LM],
    ['Marie Curie (mouth closed)', curiePhoto(), CURIE],
  ];
  for (const [face, img, lm] of faces) {
    it.each(['piecewise', 'smooth', 'rbf'])(`${face}: a jaw drop opens a dark gap between the lips, the upper teeth keep their size (%s)`, (method) => {
      const side = img.width;
      const doc = placeAnchors(emptyDoc(side, side, 'f'), landmarksToAnchors(lm, side, side), false);
      const src = doc.anchors.map((a) => [a.x, a.y] as Pair);
      const pose = expressionPose(doc.anchors, src, [{ expression: 'surprise', intensity: 1 }]);
      const r = core.Recipe.parse(JSON.stringify({ ...doc, method, keyframes: [{}, { positions: pose }] }));
      const w = r.createWarper(new Uint8Array(img.data));
      w.render(r.positionsAt(1)).free();
      const out = w.output();
      const luma = (d: Uint8Array | Buffer, x: number, y: number) => {
        const i = (Math.round(y) * side + Math.round(x)) * 4;
        return 0.299 * d[i] + 0.587 * d[i + 1] + 0.114 * d[i + 2];
      };
      const i62 = doc.anchors.findIndex((a) => a.landmark === 62), i66 = doc.anchors.findIndex((a) => a.landmark === 66);
      const [up, low] = [pose[i62], pose[i66]];
      const [sUp, sLow] = [src[i62], src[i66]];
      const opened = low[1] - up[1] - (sLow[1] - sUp[1]);
      expect(opened).toBeGreaterThan(4);
      // Down the middle of the mouth: most of what opened is the dark inside of a mouth.
      let dark = 0;
      for (let y = Math.ceil(up[1]); y <= Math.floor(low[1]); y++) if (luma(out, up[0], y) < 40) dark++;
      expect(dark).toBeGreaterThan(0.6 * opened);
      // Just under the upper lip, the upper teeth (or lip) as they were, moved with the lip,
      // not stretched into the gap: the first rows match the source's first rows.
      const rows = Math.max(1, Math.floor((sLow[1] - sUp[1]) / 2) - 1);
      let diff = 0;
      for (let k = 1; k <= rows; k++) diff += Math.abs(luma(out, up[0], up[1] + k) - luma(img.data, sUp[0], sUp[1] + k));
      expect(diff / rows).toBeLessThan(30);
      w.free();
      r.free();
    });
  }

  it('a mouth that does not open wider is left to the warp (no dark paint on a smile)', () => {
    const doc = posed('happy', 'piecewise');
    const r = core.Recipe.parse(JSON.stringify(doc));
    const w = r.createWarper(new Uint8Array(photo.data));
    w.render(r.positionsAt(1)).free();
    const out = w.output();
    let darkOut = 0, darkIn = 0;
    for (let y = 120; y < 190; y++) for (let x = 180; x < 290; x++) {
      const i = (y * 512 + x) * 4;
      if (out[i] + out[i + 1] + out[i + 2] < 90) darkOut++;
      if (photo.data[i] + photo.data[i + 1] + photo.data[i + 2] < 90) darkIn++;
    }
    expect(darkOut).toBeLessThanOrEqual(darkIn + 20);
    w.free();
    r.free();
  });
});

describe('Sad on a smiling photo', () => {
  it('relaxes the smile: the corners come down past the middle of the mouth and the lips cover much of the teeth', () => {
    const doc = posed('sad', 'piecewise');
    const pose = doc.keyframes[1].positions!;
    const at = (l: number, p: Pair[]) => p[doc.anchors.findIndex((a) => a.landmark === l)];
    const src = doc.anchors.map((a) => [a.x, a.y] as Pair);
    const mid = (p: Pair[]) => (at(62, p)[1] + at(66, p)[1]) / 2;
    // The photo smiles: its corners sit above the middle of the mouth; Sad puts them below.
    expect(at(48, src)[1]).toBeLessThan(mid(src) - 1);
    expect(at(48, pose)[1]).toBeGreaterThan(mid(pose) + 2);
    expect(at(54, pose)[1]).toBeGreaterThan(mid(pose) + 2);
    // Teeth: bright pixels in the mouth, before and after.
    const r = core.Recipe.parse(JSON.stringify(doc));
    const w = r.createWarper(new Uint8Array(photo.data));
    w.render(r.positionsAt(1)).free();
    const out = w.output();
    const bright = (d: Uint8Array | Buffer) => {
      let n = 0;
      for (let y = 135; y < 160; y++) for (let x = 195; x < 255; x++) {
        const i = (y * 512 + x) * 4;
        if (d[i] + d[i + 1] + d[i + 2] > 600) n++;
      }
      return n;
    };
    // Measured: 352 bright pixels in the photo, 259 after (the lips close 55 % of the way).
    expect(bright(out)).toBeLessThan(0.8 * bright(photo.data));
    w.free();
    r.free();
  });
});

describe('an RBF wink', () => {
  it.each([['the astronaut', 'astronaut.png', LM], ['Marie Curie', null, CURIE]] as const)('%s: the lids are drawn as piecewise draws them, with no seam where the two maps meet', (_face, file, lm) => {
    const img = file ? PNG.sync.read(readFileSync(fixture(file))) : curiePhoto();
    const side = img.width;
    const doc = placeAnchors(emptyDoc(side, side, 'f'), landmarksToAnchors(lm as Pair[], side, side), false);
    const src = doc.anchors.map((a) => [a.x, a.y] as Pair);
    const iod = Math.hypot(lm[36][0] - lm[45][0], lm[36][1] - lm[45][1]);
    for (const wink of ['wink-left', 'wink-right']) {
      const pose = expressionPose(doc.anchors, src, [{ expression: wink, intensity: 1 }]);
      const frame = (method: string) => {
        const r = core.Recipe.parse(JSON.stringify({ ...doc, method, keyframes: [{}, { positions: pose }] }));
        const w = r.createWarper(new Uint8Array(img.data));
        const info = w.render(r.positionsAt(1));
        const out = { px: new Uint8Array(w.output()), folds: info.foldPixels, redrawn: info.piecewiseTriangles };
        info.free();
        w.free();
        r.free();
        return out;
      };
      const [pw, rbf] = [frame('piecewise'), frame('rbf')];
      expect(rbf.folds).toBe(0);
      expect(rbf.redrawn).toBeGreaterThan(0);
      // Around the closing eye (its landmarks' box and 0.3 eye distances more): measured
      // 0–0.11 levels mean, 52 at most; 0.9–2.8 mean and up to 148 (a white wedge at the
      // lid's corner, a seam across it) when only the triangles holding folds were redrawn.
      const eye = (wink === 'wink-left' ? lm.slice(42, 48) : lm.slice(36, 42)) as Pair[];
      const [x0, x1] = [Math.min(...eye.map((p) => p[0])) - 0.3 * iod, Math.max(...eye.map((p) => p[0])) + 0.3 * iod];
      const [y0, y1] = [Math.min(...eye.map((p) => p[1])) - 0.3 * iod, Math.max(...eye.map((p) => p[1])) + 0.3 * iod];
      let sum = 0, n = 0, worst = 0;
      for (let y = Math.floor(y0); y < y1; y++) for (let x = Math.floor(x0); x < x1; x++) {
        const i = (y * side + x) * 4;
        const d = (Math.abs(pw.px[i] - rbf.px[i]) + Math.abs(pw.px[i + 1] - rbf.px[i + 1]) + Math.abs(pw.px[i + 2] - rbf.px[i + 2])) / 3;
        sum += d;
        n++;
        worst = Math.max(worst, d);
      }
      expect(sum / n, wink).toBeLessThan(0.5);
      expect(worst, wink).toBeLessThan(64);
    }
  });
});
