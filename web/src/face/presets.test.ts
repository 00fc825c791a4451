import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCoreNode } from '../core/node.js';
import { emptyDoc, type Pair, type RecipeDoc } from '../editor/document.ts';
import { landmarksToAnchors } from './anchors.ts';
import { ACTION_UNITS, EXPRESSIONS, MIRROR, applyBlend, blend, expressionPose, faceFrame, fromFace, toFace } from './presets.ts';

// The astronaut's 68 landmarks as face-api found them (nose tip 30 at about (223, 128)).
const LM: Pair[] = JSON.parse(readFileSync(new URL('../../../tests/fixtures/astronaut-landmarks.json', import.meta.url), 'utf8'));
const lmMap = (pts: Pair[]) => new Map(pts.map((p, i) => [i, p] as [number, Pair]));

/** The same face turned by `deg` about `c`, scaled by `s`, shifted by `t`. */
function transform(pts: Pair[], deg: number, s: number, t: Pair, c: Pair = [256, 256]): Pair[] {
  const a = (deg * Math.PI) / 180;
  return pts.map(([x, y]) => {
    const dx = x - c[0], dy = y - c[1];
    return [c[0] + s * (dx * Math.cos(a) - dy * Math.sin(a)) + t[0], c[1] + s * (dx * Math.sin(a) + dy * Math.cos(a)) + t[1]];
  });
}

describe('face frame', () => {
  it('puts the eyes at (∓0.5, 0) and round-trips points', () => {
    const f = faceFrame(lmMap(LM));
    expect(f.iod).toBeGreaterThan(35);
    expect(f.iod).toBeLessThan(55);
    const eye = (from: number) => toFace(f, [LM.slice(from, from + 6).reduce((s, p) => s + p[0], 0) / 6, LM.slice(from, from + 6).reduce((s, p) => s + p[1], 0) / 6]);
    expect(eye(36)[0]).toBeCloseTo(-0.5, 6);
    expect(eye(42)[0]).toBeCloseTo(0.5, 6);
    expect(eye(36)[1]).toBeCloseTo(0, 6);
    // The chin is below the eyes (v grows down the face).
    expect(toFace(f, LM[8])[1]).toBeGreaterThan(1);
    const p: Pair = [201.3, 144.7];
    const back = fromFace(f, toFace(f, p));
    expect(back[0]).toBeCloseTo(p[0], 9);
    expect(back[1]).toBeCloseTo(p[1], 9);
  });

  it('normalises away rotation, scale and position', () => {
    const moved = transform(LM, 25, 1.7, [40, -30]);
    const a = faceFrame(lmMap(LM));
    const b = faceFrame(lmMap(moved));
    expect(b.iod / a.iod).toBeCloseTo(1.7, 6);
    for (const i of [8, 30, 48, 54]) {
      expect(toFace(b, moved[i])[0]).toBeCloseTo(toFace(a, LM[i])[0], 6);
      expect(toFace(b, moved[i])[1]).toBeCloseTo(toFace(a, LM[i])[1], 6);
    }
  });

  it('measures a face the photo cuts through its eyes from the landmarks it holds: the mean face fitted to them', () => {
    const CURIE: Pair[] = JSON.parse(readFileSync(new URL('../../../tests/fixtures/solvay-curie-landmarks.json', import.meta.url), 'utf8'));
    for (const face of [LM, CURIE, transform(LM, 20, 0.5, [30, -40])]) {
      const whole = faceFrame(lmMap(face));
      const [cx, cy] = whole.origin;
      // Cut at the top through the eyes (a close selfie), at the side through the nose
      // bridge (a face at the photo's edge), and the eyes' one point missing.
      const cuts: Array<(p: Pair, i: number) => boolean> = [
        (p) => (p[0] - cx) * whole.v[0] + (p[1] - cy) * whole.v[1] > 0.02 * whole.iod,
        (p) => (p[0] - cx) * whole.u[0] + (p[1] - cy) * whole.u[1] > -0.05 * whole.iod,
        (_, i) => i !== 40,
      ];
      for (const keep of cuts) {
        const m = new Map([...lmMap(face)].filter(([i, p]) => keep(p, i)));
        expect([...m.keys()].filter((i) => i >= 36 && i < 48).length).toBeLessThan(12);
        const f = faceFrame(m);
        expect(Math.hypot(f.origin[0] - cx, f.origin[1] - cy) / whole.iod).toBeLessThan(0.15);
        expect(Math.abs(f.iod / whole.iod - 1)).toBeLessThan(0.12);
        expect(Math.abs(Math.atan2(f.u[1], f.u[0]) - Math.atan2(whole.u[1], whole.u[0])) * (180 / Math.PI)).toBeLessThan(6);
      }
    }
  });

  it('says so when too little of the face is in the photo to measure it', () => {
    // The inner lips alone (8 landmarks in a strip of the mouth), one eye, five points.
    for (const keep of [(i: number) => i >= 60, (i: number) => i >= 42 && i < 48, (i: number) => i < 5]) {
      const m = new Map([...lmMap(LM)].filter(([i]) => keep(i)));
      expect(() => faceFrame(m)).toThrow(new RegExp(`too little of the face is in the photo to measure it \\(${m.size} of its 68 landmarks\\)`));
    }
  });
});

describe('mirroring', () => {
  it('is an involution that swaps the two sides of the iBUG layout', () => {
    for (let i = 0; i < 68; i++) expect(MIRROR[MIRROR[i]]).toBe(i);
    expect(MIRROR[0]).toBe(16);
    expect(MIRROR[36]).toBe(45);
    expect(MIRROR[48]).toBe(54);
    expect(MIRROR[30]).toBe(30);
    // On the real face, mirror partners sit on opposite sides of the midline.
    const f = faceFrame(lmMap(LM));
    for (let i = 0; i < 68; i++) if (MIRROR[i] !== i) expect(Math.sign(toFace(f, LM[i])[0])).toBe(-Math.sign(toFace(f, LM[MIRROR[i]])[0]));
  });

  it('applies a unit table to both sides with du negated, and to one side on request', () => {
    const both = blend([{ expression: 'happy', intensity: 1 }]);
    const [lu, lv] = both.moves.get(48)!;
    const [ru, rv] = both.moves.get(54)!;
    expect(ru).toBeCloseTo(-lu, 12);
    expect(rv).toBeCloseTo(lv, 12);
    expect(lu).toBeLessThan(0); // outwards
    expect(lv).toBeLessThan(0); // up
    const left = blend([{ expression: 'wink-left', intensity: 1 }]);
    expect(left.toward.has(44)).toBe(true); // their left upper lid (image right)
    expect(left.toward.has(37)).toBe(false);
    const right = blend([{ expression: 'wink-right', intensity: 1 }]);
    expect(right.toward.has(37)).toBe(true);
    expect(right.toward.has(44)).toBe(false);
  });
});

describe('blending', () => {
  it('is linear in intensity and additive across expressions', () => {
    const full = blend([{ expression: 'surprise', intensity: 1 }]);
    const half = blend([{ expression: 'surprise', intensity: 0.5 }]);
    for (const [id, m] of full.moves) {
      expect(half.moves.get(id)![0]).toBeCloseTo(m[0] / 2, 12);
      expect(half.moves.get(id)![1]).toBeCloseTo(m[1] / 2, 12);
    }
    const a = blend([{ expression: 'happy', intensity: 0.7 }]);
    const b = blend([{ expression: 'surprise', intensity: 0.4 }]);
    const ab = blend([{ expression: 'happy', intensity: 0.7 }, { expression: 'surprise', intensity: 0.4 }]);
    for (const id of new Set([...a.moves.keys(), ...b.moves.keys()])) {
      const sum = [(a.moves.get(id)?.[0] ?? 0) + (b.moves.get(id)?.[0] ?? 0), (a.moves.get(id)?.[1] ?? 0) + (b.moves.get(id)?.[1] ?? 0)];
      expect(ab.moves.get(id)![0]).toBeCloseTo(sum[0], 12);
      expect(ab.moves.get(id)![1]).toBeCloseTo(sum[1], 12);
    }
    expect(blend([{ expression: 'happy', intensity: 0 }]).moves.size).toBe(0);
    // Up to 150 %, linear; past it, clamped. A lid closes no further than shut.
    const strong = blend([{ expression: 'surprise', intensity: 1.5 }]);
    for (const [id, m] of full.moves) expect(strong.moves.get(id)![1]).toBeCloseTo(m[1] * 1.5, 12);
    const past = blend([{ expression: 'surprise', intensity: 3 }]);
    for (const [id, m] of strong.moves) expect(past.moves.get(id)![1]).toBeCloseTo(m[1], 12);
    expect(blend([{ expression: 'wink-left', intensity: 1.5 }]).toward.get(44)![1]).toBe(1);
    expect(() => blend([{ expression: 'smirk', intensity: 1 }])).toThrow(/smirk/);
  });

  it('composes the EMFACS combinations from the listed action units', () => {
    const units = (e: string) => Object.keys(EXPRESSIONS[e].units).map(Number).sort((x, y) => x - y);
    expect(units('happy')).toEqual([6, 12]);
    expect(units('sad')).toEqual([1, 4, 15]);
    expect(units('surprise')).toEqual([1, 2, 5, 26]);
    expect(units('fear')).toEqual([1, 2, 4, 5, 7, 20, 26]);
    expect(units('anger')).toEqual([4, 5, 7, 23]);
    expect(units('disgust')).toEqual([9, 15]);
    for (const au of ['1', '2', '4', '5', '6', '7', '9', '12', '15', '20', '23', '26', '45']) expect(ACTION_UNITS[au]).toBeDefined();
  });

  it('moves the same way on a turned, scaled face (in its own frame)', () => {
    const moved = transform(LM, -30, 2, [100, 50]);
    const mix = [{ expression: 'surprise', intensity: 1 }];
    const a = applyBlend(blend(mix), lmMap(LM), lmMap(LM));
    const b = applyBlend(blend(mix), lmMap(moved), lmMap(moved));
    const fa = faceFrame(lmMap(LM));
    const fb = faceFrame(lmMap(moved));
    for (const i of [8, 19, 24, 57]) {
      expect(toFace(fb, b.get(i)!)[0]).toBeCloseTo(toFace(fa, a.get(i)!)[0], 6);
      expect(toFace(fb, b.get(i)!)[1]).toBeCloseTo(toFace(fa, a.get(i)!)[1], 6);
    }
  });

  it('closes a blink without the lids crossing, even combined with a cheek raise', () => {
    const q = applyBlend(blend([{ expression: 'wink-right', intensity: 1 }, { expression: 'happy', intensity: 1 }]), lmMap(LM), lmMap(LM));
    const f = faceFrame(lmMap(LM));
    for (const [up, low] of [[37, 41], [38, 40]]) {
      const gapBefore = toFace(f, LM[low])[1] - toFace(f, LM[up])[1];
      const gapAfter = toFace(f, q.get(low)!)[1] - toFace(f, q.get(up)!)[1];
      expect(gapAfter).toBeGreaterThan(0);
      expect(gapAfter).toBeLessThan(gapBefore * 0.3);
    }
    // The other eye stays open.
    expect(q.get(44)![1]).toBeCloseTo(LM[44][1], 6);
  });
});

describe('anchors from landmarks', () => {
  const anchors = landmarksToAnchors(LM, 512, 512);

  it('places the moving landmarks and still points around the face, with mirror pairs', () => {
    const onLandmarks = anchors.filter((a) => a.landmark !== undefined);
    expect(onLandmarks.length).toBeGreaterThanOrEqual(58);
    const nose = anchors.find((a) => a.landmark === 30)!;
    expect(Math.hypot(nose.x - 223, nose.y - 128)).toBeLessThan(4);
    const still = anchors.filter((a) => a.landmark === undefined);
    expect(still.length).toBeGreaterThanOrEqual(12);
    // Hairline points are above the brows; ring points are outside the jaw.
    const browTop = Math.min(...LM.slice(17, 27).map((p) => p[1]));
    expect(still.filter((a) => a.label!.startsWith('hairline')).every((a) => a.y < browTop - 30)).toBe(true);
    for (const a of anchors) if (a.mirror !== undefined) expect(anchors[a.mirror].mirror).toBe(anchors.indexOf(a));
    // No two anchors closer than 1 px.
    for (let i = 0; i < anchors.length; i++) for (let j = i + 1; j < anchors.length; j++) expect(Math.hypot(anchors[i].x - anchors[j].x, anchors[i].y - anchors[j].y)).toBeGreaterThanOrEqual(1);
  });

  it('leaves out still points that would fall outside a cropped photo', () => {
    const crop = LM.map(([x, y]) => [x - 150, y - 60] as Pair);
    const a = landmarksToAnchors(crop, 140, 140);
    for (const p of a) {
      expect(p.x).toBeGreaterThanOrEqual(1);
      expect(p.y).toBeGreaterThanOrEqual(1);
      expect(p.x).toBeLessThanOrEqual(138);
      expect(p.y).toBeLessThanOrEqual(138);
    }
  });

  it('happy pulls both lip corners up and outwards; surprise raises the brows and drops the jaw', () => {
    const pose = anchors.map((a) => [a.x, a.y] as Pair);
    const at = (p: Pair[], lm: number) => p[anchors.findIndex((a) => a.landmark === lm)];
    const happy = expressionPose(anchors, pose, [{ expression: 'happy', intensity: 1 }]);
    expect(at(happy, 48)[0]).toBeLessThan(at(pose, 48)[0] - 2);
    expect(at(happy, 48)[1]).toBeLessThan(at(pose, 48)[1] - 2);
    expect(at(happy, 54)[0]).toBeGreaterThan(at(pose, 54)[0] + 2);
    expect(at(happy, 54)[1]).toBeLessThan(at(pose, 54)[1] - 2);
    const s = expressionPose(anchors, pose, [{ expression: 'surprise', intensity: 1 }]);
    for (const b of [19, 24]) expect(at(s, b)[1]).toBeLessThan(at(pose, b)[1] - 2);
    expect(at(s, 8)[1]).toBeGreaterThan(at(pose, 8)[1] + 6);
    // Still points do not move.
    anchors.forEach((a, i) => {
      if (a.landmark === undefined) expect(s[i]).toEqual(pose[i]);
    });
    // Hand edits in the base pose are kept for anchors the expression does not move.
    const edited = pose.map((p) => [...p] as Pair);
    const nose = anchors.findIndex((a) => a.landmark === 30);
    edited[nose] = [edited[nose][0] + 3, edited[nose][1]];
    expect(expressionPose(anchors, edited, [{ expression: 'happy', intensity: 1 }])[nose]).toEqual(edited[nose]);
  });
});

describe('action units on their own', () => {
  it('are offered on both sides, and on one side where that matters', () => {
    expect(EXPRESSIONS['au12'].units).toEqual({ 12: 1 });
    expect(EXPRESSIONS['au12-left'].side).toBe('left');
    expect(EXPRESSIONS['au26-left']).toBeUndefined();
    // A one-sided smile: their left lip corner (54, image right) moves, their right (48) does not.
    const b = blend([{ expression: 'au12-left', intensity: 1 }]);
    expect(b.moves.get(54)![1]).toBeLessThan(0);
    expect(b.moves.has(48)).toBe(false);
    // The same unit from a named expression and on its own moves the same.
    const alone = blend([{ expression: 'au26', intensity: 1 }]);
    const surprise = blend([{ expression: 'surprise', intensity: 1 }]);
    expect(surprise.moves.get(8)![1]).toBeCloseTo(alone.moves.get(8)![1], 12);
  });
});

describe('presets in every export size', () => {
  let core: Awaited<ReturnType<typeof loadCoreNode>>;
  beforeAll(async () => {
    core = await loadCoreNode();
  });

  it('every expression and unit, at full and 1.5 intensity, on 1024² and 2048² photos, draws in the 256 and 512 px exports', () => {
    // A closed lid sits 0.75 px above the lower one on the photo (keepFaceShape); a quarter or
    // an eighth of that size would put them under the engine's 0.5 px without the core's nudge.
    const failures: string[] = [];
    let nudged = 0;
    for (const side of [1024, 2048]) {
      const lm = LM.map(([x, y]) => [((x + 0.5) * side) / 512 - 0.5, ((y + 0.5) * side) / 512 - 0.5] as Pair);
      const base = { ...emptyDoc(side, side, 'p.png'), anchors: landmarksToAnchors(lm, side, side) };
      const neutral = base.anchors.map((a) => [a.x, a.y] as Pair);
      for (const expression of Object.keys(EXPRESSIONS)) for (const intensity of [1, 1.5]) {
        const pose = expressionPose(base.anchors, neutral, [{ expression, intensity }]);
        const doc: RecipeDoc = { ...base, method: 'rbf', keyframes: [base.keyframes[0], { ...base.keyframes[1], positions: pose }] };
        for (const exportSide of [256, 512]) {
          const r = core.Recipe.parse(JSON.stringify(doc)).scaledTo(exportSide, exportSide);
          const w = r.createWarper(new Uint8Array(exportSide * exportSide * 4));
          try {
            for (const t of [0.5, 1]) w.render(r.positionsAt(t)).free();
            const s = exportSide / side;
            const plain = pose.map(([x, y]) => [(x + 0.5) * s - 0.5, (y + 0.5) * s - 0.5]);
            const at = r.keyframePositions(1)!;
            plain.forEach(([x, y], i) => {
              const d = Math.hypot(at[2 * i] - x, at[2 * i + 1] - y);
              if (d > 1e-9) nudged++;
              if (d > 0.5) failures.push(`${expression} ×${intensity} on ${side}² at ${exportSide}: anchor ${i} moved ${d.toFixed(3)} px`);
            });
          } catch (err) {
            failures.push(`${expression} ×${intensity} on ${side}² at ${exportSide}: ${(err as Error).message}`);
          } finally {
            w.free();
            r.free();
          }
        }
      }
    }
    expect(failures).toEqual([]);
    // Some lids and lips did need it (what this test is about).
    expect(nudged).toBeGreaterThan(0);
  });
});
