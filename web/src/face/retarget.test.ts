import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCoreNode } from '../core/node.js';
import { positionsOf, type Pair } from '../editor/document.ts';
import { landmarksToAnchors } from './anchors.ts';
import { OneEuro, SMOOTHING } from './one-euro.ts';
import { performanceDoc, simplifyTrack, type TrackPose } from './performance.ts';
import { faceFrame, fromFace, toFace } from './presets.ts';
import { MODEL_SEES, STABLE, expressionDeltas, meanLandmarks, retargetPose } from './retarget.ts';
import { applyAffine, fitSimilarity } from './similarity.ts';

const LM: Pair[] = JSON.parse(readFileSync(new URL('../../../tests/fixtures/astronaut-landmarks.json', import.meta.url), 'utf8'));
const CURIE: Pair[] = JSON.parse(readFileSync(new URL('../../../tests/fixtures/solvay-curie-landmarks.json', import.meta.url), 'utf8'));
const lmMap = (pts: Pair[]) => new Map(pts.map((p, i) => [i, p] as [number, Pair]));

/** `pts` turned by `deg` about `c`, scaled by `s`, shifted by `t`. */
function transform(pts: Pair[], deg: number, s: number, t: Pair, c: Pair = [220, 130]): Pair[] {
  const a = (deg * Math.PI) / 180;
  return pts.map(([x, y]) => {
    const dx = x - c[0], dy = y - c[1];
    return [c[0] + s * (dx * Math.cos(a) - dy * Math.sin(a)) + t[0], c[1] + s * (dx * Math.sin(a) + dy * Math.cos(a)) + t[1]];
  });
}

/** A smile on `pts`: the mouth corners out and up by `k` face units (their own frame). */
function smile(pts: Pair[], k = 0.1): Pair[] {
  const f = faceFrame(lmMap(pts));
  return pts.map((p, i) => {
    if (i !== 48 && i !== 54) return p;
    const q = toFace(f, p);
    return fromFace(f, [q[0] + (i === 48 ? -k : k) * 0.6, q[1] - k]);
  });
}

describe('the performer, normalised', () => {
  it('reads no expression from the neutral itself, however the head is held', () => {
    for (const [deg, s, t] of [[0, 1, [0, 0]], [20, 1.6, [40, -25]], [-35, 0.6, [-80, 10]]] as [number, number, Pair][]) {
      const d = expressionDeltas(transform(LM, deg, s, t), LM, null);
      for (const p of d) expect(Math.hypot(p[0], p[1])).toBeLessThan(1e-9);
    }
  });

  it('reads a smile the same whatever the roll, scale and place of the head', () => {
    const want = expressionDeltas(smile(LM), LM, null);
    expect(want[54][0]).toBeCloseTo(0.06, 6);
    expect(want[54][1]).toBeCloseTo(-0.1, 6);
    expect(want[48][0]).toBeCloseTo(-0.06, 6);
    for (const [deg, s, t] of [[25, 1.7, [40, -30]], [-40, 0.5, [3, 90]]] as [number, number, Pair][]) {
      const d = expressionDeltas(transform(smile(LM), deg, s, t), LM, null);
      d.forEach((p, i) => {
        expect(p[0]).toBeCloseTo(want[i][0], 9);
        expect(p[1]).toBeCloseTo(want[i][1], 9);
      });
    }
  });

  it('subtracts the performer’s neutral: another face shape is not an expression', () => {
    // A performer whose face is shaped differently (a wider mouth, at rest), then smiling.
    const theirs = LM.map((p, i): Pair => (i >= 48 && i <= 67 ? [220 + (p[0] - 220) * 1.15, p[1] + 3] : p));
    const rest = expressionDeltas(theirs, theirs, null);
    expect(Math.max(...rest.map((p) => Math.hypot(p[0], p[1])))).toBeLessThan(1e-9);
    const d = expressionDeltas(transform(smile(theirs, 0.08), 10, 1.2, [5, 5]), theirs, null);
    expect(d[54][1]).toBeCloseTo(-0.08, 6);
    expect(Math.hypot(...d[8])).toBeLessThan(1e-9);
  });

  it('lets a small head turn through only a little, next to an expression', () => {
    // A head turned 10° about its vertical axis, with depth: the nose out front, the jaw's
    // sides behind (orthographic view; depths in eye distances).
    const f = faceFrame(lmMap(LM));
    const depth = (i: number) => (i === 27 ? 0.15 : i >= 28 && i <= 35 ? 0.35 + (i === 30 ? 0.2 : 0) : i <= 16 ? -0.35 + 0.3 * (1 - Math.abs(i - 8) / 8) : i >= 48 ? 0.15 : 0);
    const yaw = (deg: number) => LM.map((p, i): Pair => {
      const q = toFace(f, p);
      const a = (deg * Math.PI) / 180;
      return fromFace(f, [q[0] * Math.cos(a) + depth(i) * Math.sin(a), q[1]]);
    });
    const turned = expressionDeltas(yaw(10), LM, null);
    const worstMouth = Math.max(...[48, 54, 51, 57].map((i) => Math.hypot(...turned[i])));
    // Without the fit of the stable points (eye centres only) the turn reads far larger.
    const f0 = faceFrame(lmMap(yaw(10)));
    const naive = Math.max(...[48, 54, 51, 57].map((i) => Math.hypot(toFace(f0, yaw(10)[i])[0] - toFace(f, LM[i])[0], toFace(f0, yaw(10)[i])[1] - toFace(f, LM[i])[1])));
    expect(naive).toBeGreaterThan(0.02);
    // Against a modest smile (0.1): a fifth of it at most (what is left is the turn's
    // foreshortening of the eye line, read as a slightly nearer face).
    expect(worstMouth).toBeLessThan(0.02);
  });

  it('scales each part’s move by how much of it the face model sees (mouth corners most)', () => {
    const exact = expressionDeltas(transform(smile(LM), 12, 1.3, [4, 4]), LM, null);
    const read = expressionDeltas(transform(smile(LM), 12, 1.3, [4, 4]), LM);
    expect(read[54][1] / exact[54][1]).toBeCloseTo(1 / MODEL_SEES[54], 9);
    expect(MODEL_SEES[54]).toBeLessThan(0.5);
    // The eyelids (which the model hardly sees) are not blown up.
    expect(MODEL_SEES[37]).toBe(1);
  });

  it('averages a neutral over frames', () => {
    const a = transform(LM, 0, 1, [1, 0]);
    const b = transform(LM, 0, 1, [-1, 2]);
    const m = meanLandmarks([a, b]);
    expect(m[30][0]).toBeCloseTo(LM[30][0], 9);
    expect(m[30][1]).toBeCloseTo(LM[30][1] + 1, 9);
  });
});

describe('retargeting onto the photo', () => {
  const anchorsOn = (lm: Pair[]) => landmarksToAnchors(lm, 2000, 2000);

  it('moves the photo’s landmark anchors in its own face frame, by intensity, and nothing else', () => {
    // The photo: Marie Curie's face, turned and twice as large as the performer's.
    const photo = transform(CURIE, 30, 2, [300, 300]);
    const anchors = anchorsOn(photo);
    const deltas = expressionDeltas(smile(LM), LM, null);
    const f = faceFrame(lmMap(photo));
    const at = (k: number) => retargetPose(anchors, deltas, k);
    const corner = anchors.findIndex((a) => a.landmark === 54);
    for (const k of [0.5, 1, 1.5]) {
      const p = at(k);
      const moved = toFace(f, p[corner]);
      const was = toFace(f, [anchors[corner].x, anchors[corner].y]);
      // (The anchors sit at 0.01 px, so the photo's frame differs from the landmarks' a hair.)
      expect(moved[0] - was[0]).toBeCloseTo(0.06 * k, 3);
      expect(moved[1] - was[1]).toBeCloseTo(-0.1 * k, 3);
      // Still anchors (no landmark) and landmarks the smile does not move stay.
      anchors.forEach((a, i) => {
        if (a.landmark === 54 || a.landmark === 48) return;
        expect(Math.hypot(p[i][0] - a.x, p[i][1] - a.y)).toBeLessThan(1e-9);
      });
    }
    // In pixels: the photo's eye distance times the delta.
    const px = at(1)[corner];
    expect(Math.abs(Math.hypot(px[0] - anchors[corner].x, px[1] - anchors[corner].y) - f.iod * Math.hypot(0.06, 0.1))).toBeLessThan(0.02);
  });

  it('keeps lids from crossing when the performer’s blink goes further than the photo’s eye', () => {
    const anchors = anchorsOn(CURIE);
    const deltas: Pair[] = LM.map(() => [0, 0]);
    deltas[37] = deltas[38] = [0, 0.5];
    const p = retargetPose(anchors, deltas, 1);
    const i = (lm: number) => anchors.findIndex((a) => a.landmark === lm);
    expect(p[i(37)][1]).toBeLessThan(p[i(41)][1]);
    expect(p[i(38)][1]).toBeLessThan(p[i(40)][1]);
  });
});

describe('match a photo', () => {
  it('gives back the expression of a photo of the same face, wherever it sits in that photo', () => {
    const own = LM;
    const target = transform(smile(LM, 0.12), -15, 2.5, [100, 40]);
    const d = expressionDeltas(target, own, null);
    expect(d[54][1]).toBeCloseTo(-0.12, 6);
    expect(d[48][0]).toBeCloseTo(-0.072, 6);
    expect(Math.hypot(...d[30])).toBeLessThan(1e-9);
  });

  it('fits the stable points by a similarity (Procrustes), exactly when they match one', () => {
    const moved = transform(LM, 33, 0.7, [12, -4]);
    const m = fitSimilarity(LM, moved, STABLE);
    for (const i of STABLE) {
      const p = applyAffine(m, LM[i]);
      expect(p[0]).toBeCloseTo(moved[i][0], 9);
      expect(p[1]).toBeCloseTo(moved[i][1], 9);
    }
  });
});

describe('smoothing (One Euro)', () => {
  it('takes most of the jitter out of a still face and follows a move without much lag', () => {
    let seed = 3;
    const noise = () => ((seed = (seed * 16807) % 2147483647) / 2147483647 - 0.5) * 0.02;
    const f = new OneEuro(SMOOTHING.medium!);
    const raw: number[] = [];
    const out: number[] = [];
    for (let j = 0; j < 200; j++) {
      const v = noise();
      raw.push(v);
      out.push(f.filter([v], j / 30)[0]);
    }
    const sd = (xs: number[]) => {
      const m = xs.reduce((a, b) => a + b, 0) / xs.length;
      return Math.sqrt(xs.reduce((a, b) => a + (b - m) ** 2, 0) / xs.length);
    };
    expect(sd(out.slice(50))).toBeLessThan(0.35 * sd(raw.slice(50)));
    // A step of 0.1 (a quick smile): within a tenth of it after 0.15 s.
    const g = new OneEuro(SMOOTHING.medium!);
    let last = 0;
    for (let j = 0; j < 60; j++) last = g.filter([j < 30 ? 0 : 0.1], j / 30)[0];
    expect(last).toBeGreaterThan(0.09);
    let after5 = 0;
    const h = new OneEuro(SMOOTHING.medium!);
    for (let j = 0; j < 35; j++) after5 = h.filter([j < 30 ? 0 : 0.1], j / 30)[0];
    expect(after5).toBeGreaterThan(0.09);
  });
});

describe('a recorded performance', () => {
  let core: Awaited<ReturnType<typeof loadCoreNode>>;
  beforeAll(async () => {
    core = await loadCoreNode();
  });

  function wander(n: number, anchors: number): TrackPose[] {
    let seed = 11;
    const rnd = () => (seed = (seed * 16807) % 2147483647) / 2147483647;
    const pos: Pair[] = Array.from({ length: anchors }, (_, i) => [50 + 10 * i, 60 + 3 * i]);
    const vel: Pair[] = pos.map(() => [0, 0]);
    const out: TrackPose[] = [];
    for (let j = 0; j < n; j++) {
      pos.forEach((p, i) => {
        vel[i] = [0.9 * vel[i][0] + (rnd() - 0.5) * 0.6, 0.9 * vel[i][1] + (rnd() - 0.5) * 0.6];
        p[0] += vel[i][0];
        p[1] += vel[i][1];
      });
      out.push({ t: j / 25 + (rnd() - 0.5) * 0.004, positions: pos.map((p) => [p[0], p[1]]) });
    }
    return out;
  }

  it('drops only poses that the in-between of the kept ones gives back within 0.5 px', () => {
    const track = wander(300, 12);
    const kept = simplifyTrack(track, 0.5);
    expect(kept[0]).toBe(0);
    expect(kept.at(-1)).toBe(299);
    expect(kept.length).toBeLessThan(300);
    expect(kept.length).toBeGreaterThan(10);
    let worst = 0;
    for (let n = 1; n < kept.length; n++) {
      const [a, b] = [kept[n - 1], kept[n]];
      for (let j = a + 1; j < b; j++) {
        const s = (track[j].t - track[a].t) / (track[b].t - track[a].t);
        track[j].positions.forEach((p, i) => {
          const x = track[a].positions[i][0] + s * (track[b].positions[i][0] - track[a].positions[i][0]);
          const y = track[a].positions[i][1] + s * (track[b].positions[i][1] - track[a].positions[i][1]);
          worst = Math.max(worst, Math.hypot(p[0] - x, p[1] - y));
        });
      }
    }
    expect(worst).toBeLessThanOrEqual(0.5);
    // A straight move keeps its two ends.
    const line: TrackPose[] = Array.from({ length: 50 }, (_, j) => ({ t: j / 25, positions: [[j, 2 * j]] }));
    expect(simplifyTrack(line)).toEqual([0, 49]);
  });

  it('becomes a timeline the core plays back as it was recorded (within 0.5 px)', () => {
    const track = wander(200, 6);
    const doc = {
      format: 'facewarp-recipe' as const, version: 1 as const, image: { width: 400, height: 300 },
      anchors: track[0].positions.map(([x, y]) => ({ x: x - 3, y: y + 2 })),
      keyframes: [{ name: 'neutral', hold: 0.3 }, { positions: [], duration: 1 }],
      animation: { fps: 25, loop: 'ping-pong' as const },
    };
    doc.keyframes[1].positions = doc.anchors.map((a) => [a.x, a.y]) as never;
    const { doc: out, kept } = performanceDoc(doc, track);
    expect(out.keyframes.length).toBe(kept + 1);
    expect(out.animation?.loop).toBe('loop');
    const r = core.Recipe.parse(JSON.stringify(out));
    try {
      // The recording's times, shifted by the first keyframe's duration.
      const shift = out.keyframes[1].duration!; // one frame (1/25 s)
      let worst = 0;
      for (const p of track) {
        const at = r.positionsAt((p.t - track[0].t + shift) / r.duration);
        p.positions.forEach((q, i) => (worst = Math.max(worst, Math.hypot(q[0] - at[2 * i], q[1] - at[2 * i + 1]))));
      }
      expect(worst).toBeLessThan(0.52);
      expect(positionsOf(out, 1)[0][0]).toBeCloseTo(track[0].positions[0][0], 1);
    } finally {
      r.free();
    }
  });
});
