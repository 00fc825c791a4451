// Expression presets from FACS action units (web/src/face/facs.json): normalise the face,
// mirror the one-sided tables, blend expressions with intensities, and turn the result
// into anchor positions. Pure functions, no DOM, unit-tested in presets.test.ts.

import facs from './facs.json' with { type: 'json' };
import type { AnchorDoc, Pair } from '../editor/document.ts';
import { fitFrame, MIN_FIT } from './mean-shape.ts';

type Move = [number, number];
interface UnitTable {
  name: string;
  moves: Record<string, Move>;
  toward?: Record<string, [number, number]>;
  /** A unit that pulls the mouth corners down first undoes a smile the photo already has
   * (its weight: how much of it); one that smiles or opens the mouth (negative) holds that
   * back in a blend. */
  relaxesSmile?: number;
}
export type Side = 'both' | 'left' | 'right';
export interface ExpressionDef {
  label: string;
  units: Record<string, number>;
  side?: Side;
  /** "expression" (the named EMFACS combinations) or "unit" (one action unit). */
  group: 'expression' | 'unit';
}

export const ACTION_UNITS = facs.actionUnits as unknown as Record<string, UnitTable>;

/** Action units that read differently on one side of the face get left and right versions
 * (a one-sided smile, a raised brow, a wink); the jaw and the nose act as one. */
const TWO_SIDED_ONLY = new Set(['9', '23', '26']);

/** Everything the Expression control offers: the named expressions from facs.json, then
 * each action unit on its own (both sides, and the person's left or right where it matters). */
export const EXPRESSIONS: Record<string, ExpressionDef> = (() => {
  const out: Record<string, ExpressionDef> = {};
  for (const [k, e] of Object.entries(facs.expressions as Record<string, Omit<ExpressionDef, 'group'>>)) out[k] = { ...e, group: 'expression' };
  for (const [au, t] of Object.entries(ACTION_UNITS)) {
    out[`au${au}`] = { label: `AU ${au} ${t.name.toLowerCase()}`, units: { [au]: 1 }, group: 'unit' };
    if (TWO_SIDED_ONLY.has(au)) continue;
    for (const side of ['left', 'right'] as const) out[`au${au}-${side}`] = { label: `AU ${au} ${t.name.toLowerCase()}, their ${side}`, units: { [au]: 1 }, side, group: 'unit' };
  }
  return out;
})();

/** iBUG 300-W left/right correspondence (index → its mirror; midline points map to themselves). */
export const MIRROR: number[] = (() => {
  const m = Array.from({ length: 68 }, (_, i) => i);
  const pair = (a: number, b: number) => ((m[a] = b), (m[b] = a));
  for (let j = 0; j <= 7; j++) pair(j, 16 - j);
  for (let j = 0; j < 5; j++) pair(17 + j, 26 - j);
  pair(31, 35), pair(32, 34);
  [[36, 45], [37, 44], [38, 43], [39, 42], [40, 47], [41, 46]].forEach(([a, b]) => pair(a, b));
  [[48, 54], [49, 53], [50, 52], [55, 59], [56, 58], [60, 64], [61, 63], [65, 67]].forEach(([a, b]) => pair(a, b));
  return m;
})();

/** The face-normalised frame: origin between the eye centres, unit = inter-ocular distance,
 * u from the person's right eye to their left, v down the face. */
export interface FaceFrame {
  origin: Pair;
  u: Pair;
  v: Pair;
  iod: number;
}

export const mean = (pts: Pair[]): Pair => [pts.reduce((s, p) => s + p[0], 0) / pts.length, pts.reduce((s, p) => s + p[1], 0) / pts.length];

/** The frame from landmark positions (index → position): from the twelve eye points 36–47,
 * or where the photo does not hold them all (a face cut by its edge: their anchors were
 * not placed), from the mean face fitted to the landmarks it does hold (`fitFrame`). */
export function faceFrame(lm: Map<number, Pair>): FaceFrame {
  const eyes = Array.from({ length: 12 }, (_, k) => lm.get(36 + k));
  if (eyes.some((p) => !p)) {
    const fitted = fitFrame(lm);
    if (!fitted) throw new Error(`too little of the face is in the photo to measure it (${lm.size} of its 68 landmarks): expressions need its eyes, or at least ${MIN_FIT} landmarks spread over the rest of the face`);
    return fitted;
  }
  const r = mean(eyes.slice(0, 6) as Pair[]);
  const l = mean(eyes.slice(6) as Pair[]);
  const iod = Math.hypot(l[0] - r[0], l[1] - r[1]);
  if (!(iod > 1)) throw new Error('the eye anchors are on top of each other: the face cannot be measured');
  const u: Pair = [(l[0] - r[0]) / iod, (l[1] - r[1]) / iod];
  return { origin: [(r[0] + l[0]) / 2, (r[1] + l[1]) / 2], u, v: [-u[1], u[0]], iod };
}

export function toFace(f: FaceFrame, p: Pair): Pair {
  const d: Pair = [p[0] - f.origin[0], p[1] - f.origin[1]];
  return [(d[0] * f.u[0] + d[1] * f.u[1]) / f.iod, (d[0] * f.v[0] + d[1] * f.v[1]) / f.iod];
}

export function fromFace(f: FaceFrame, q: Pair): Pair {
  return [f.origin[0] + f.iod * (q[0] * f.u[0] + q[1] * f.v[0]), f.origin[1] + f.iod * (q[0] * f.u[1] + q[1] * f.v[1])];
}

/** Landmark displacements (face units) and eyelid closures for a blend of expressions. */
export interface Blend {
  moves: Map<number, Move>;
  /** landmark → [target landmark, fraction of the way there] */
  toward: Map<number, [number, number]>;
  /** Mouth corner (48: the person's right, 54: left) → how much of the photo's own smile
   * is undone there (0–1). */
  relax?: Map<number, number>;
}

/** One action unit's table on the given side(s), scaled by `weight`, added into `out`.
 * The tables describe the person's right side; the left side is its mirror (du negated).
 * Midline points are moved once, whatever the side. */
export function addUnit(out: Blend, au: string, weight: number, side: Side = 'both'): void {
  const t = ACTION_UNITS[au];
  if (!t) throw new Error(`unknown action unit ${au}`);
  const add = (id: number, m: Move) => {
    const cur = out.moves.get(id) ?? [0, 0];
    out.moves.set(id, [cur[0] + m[0] * weight, cur[1] + m[1] * weight]);
  };
  for (const [k, m] of Object.entries(t.moves)) {
    const id = Number(k);
    const mid = MIRROR[id] === id;
    if (mid) add(id, m);
    else {
      if (side !== 'left') add(id, m);
      if (side !== 'right') add(MIRROR[id], [-m[0], m[1]]);
    }
  }
  if (t.relaxesSmile) {
    out.relax ??= new Map();
    for (const [corner, on] of [[48, side !== 'left'], [54, side !== 'right']] as [number, boolean][]) {
      if (on) out.relax.set(corner, (out.relax.get(corner) ?? 0) + t.relaxesSmile * weight);
    }
  }
  for (const [k, [target, frac]] of Object.entries(t.toward ?? {})) {
    const id = Number(k);
    const sets: [number, number][] = [];
    if (side !== 'left') sets.push([id, target]);
    if (side !== 'right') sets.push([MIRROR[id], MIRROR[target]]);
    for (const [a, b] of sets) out.toward.set(a, [b, Math.min(1, (out.toward.get(a)?.[1] ?? 0) + frac * weight)]);
  }
}

export interface MixEntry {
  expression: string;
  /** 0–1.5 (150 %: stronger than the tables' full expression) */
  intensity: number;
}

/** The blend of several expressions, each at its intensity (0–1.5). */
export const MAX_INTENSITY = 1.5;

export function blend(mix: MixEntry[]): Blend {
  const out: Blend = { moves: new Map(), toward: new Map() };
  for (const { expression, intensity } of mix) {
    const e = EXPRESSIONS[expression];
    if (!e) throw new Error(`unknown expression “${expression}”`);
    const k = Math.max(0, Math.min(MAX_INTENSITY, intensity));
    if (k === 0) continue;
    for (const [au, w] of Object.entries(e.units)) addUnit(out, au, w * k, e.side ?? 'both');
  }
  return out;
}

/** Upper/lower pairs that must not cross (eyelids, lips): the upper point stays this far
 * (face units) above the lower one, and at least `MIN_GAP_PX` pixels (on a small face of a
 * group photo 0.012 of the eye distance is under the half pixel the engine keeps anchors
 * apart by, and a wink would be refused). */
const KEEP_APART: [number, number][] = [[37, 41], [38, 40], [44, 46], [43, 47], [61, 67], [62, 66], [63, 65], [50, 58], [51, 57], [52, 56]];
const MIN_GAP = 0.012;
/** The inner lips, upper and lower; closer than CLOSED_LIPS (face units) they are a closed mouth's. */
const INNER_LIPS: [number, number][] = [[61, 67], [62, 66], [63, 65]];
const CLOSED_LIPS = 0.05;
const MIN_GAP_PX = 0.75;

/** How far relaxed lips close (the rest of the gap darkens into the seam between closed
 * lips, in the core): more folds the photo between them when Sad combines with Disgust,
 * and bends RBF's map past its fold at the mouth. */
const LIPS_CLOSE = 0.55;
/** A smile's height at a mouth corner up to which nothing is undone (face units). */
const RESTING_SMILE = 0.02;
/** One side of the mouth, from its corner: the corners (outer, inner), the lip points next
 * to it (moved half as far), and its inner-lip pairs (upper, lower, and the outer lip point
 * below each lower one), the middle pair shared by both sides. */
const MOUTH_SIDE: Record<number, { corners: number[]; near: number[]; pairs: [number, number, number, number][] }> = {
  48: { corners: [48, 60], near: [49, 59, 61, 67], pairs: [[61, 67, 58, 1], [62, 66, 57, 0.7]] },
  54: { corners: [54, 64], near: [53, 55, 63, 65], pairs: [[63, 65, 56, 1], [62, 66, 57, 0.7]] },
};

/**
 * Undo `w` of the smile the photo has at `corner` (in `q`, face units), before a unit pulls
 * that corner down: the corner comes down to the level of the middle of the mouth, and the
 * lips close over the teeth a smile showed (the lower lip comes up most of the way). A
 * sad face made from a smiling photo then reads as sad, not as a pained grin.
 */
function relaxSmile(q: Map<number, Pair>, neutral: Map<number, Pair>, f: FaceFrame, corner: number, w: number): void {
  const side = MOUTH_SIDE[corner];
  const n = (i: number) => (neutral.has(i) ? toFace(f, neutral.get(i)!) : null);
  const c = n(corner);
  const mid = [n(62), n(66)].every(Boolean) ? (n(62)![1] + n(66)![1]) / 2 : [n(51), n(57)].every(Boolean) ? (n(51)![1] + n(57)![1]) / 2 : null;
  if (!c || mid === null) return;
  const move = (i: number, dv: number) => {
    const p = q.get(i);
    if (p) q.set(i, [p[0], p[1] + dv]);
  };
  const down = w * Math.max(0, mid - c[1] - RESTING_SMILE);
  for (const i of side.corners) move(i, down);
  for (const i of side.near) move(i, down / 2);
}

/** After the units' moves: the lips on `corner`'s side close over the teeth (`w` of the
 * way; the lower lip comes up most of it, the lip below with it). */
function closeLips(q: Map<number, Pair>, corner: number, w: number): void {
  const move = (i: number, dv: number) => {
    const p = q.get(i);
    if (p) q.set(i, [p[0], p[1] + dv]);
  };
  for (const [up, low, below, share] of MOUTH_SIDE[corner].pairs) {
    const [a, b] = [q.get(up), q.get(low)];
    if (!a || !b) continue;
    const close = w * share * Math.max(0, b[1] - a[1] - CLOSED_LIPS / 2);
    move(up, 0.35 * close);
    move(low, -0.65 * close);
    move(below, -0.65 * close);
  }
}

/** Landmark positions after the blend: `base` is the pose before the expression (index →
 * position), `neutral` the landmarks' source positions (they fix the face frame and the
 * blink targets). Landmarks absent from `base` are ignored. */
export function applyBlend(b: Blend, base: Map<number, Pair>, neutral: Map<number, Pair>): Map<number, Pair> {
  const f = faceFrame(neutral);
  const q = new Map<number, Pair>();
  for (const [id, p] of base) q.set(id, toFace(f, p));
  for (const [id, [target, frac]] of b.toward) {
    const p = q.get(id);
    const t = q.get(target);
    if (p && t) q.set(id, [p[0] + (t[0] - p[0]) * frac, p[1] + (t[1] - p[1]) * frac]);
  }
  const relax = [...(b.relax ?? [])].map(([c, w]) => [c, Math.min(1, w)] as const).filter(([, w]) => w > 0);
  for (const [corner, w] of relax) relaxSmile(q, neutral, f, corner, w);
  for (const [id, m] of b.moves) {
    const p = q.get(id);
    if (p) q.set(id, [p[0] + m[0], p[1] + m[1]]);
  }
  for (const [corner, w] of relax) closeLips(q, corner, w * LIPS_CLOSE);
  keepFaceShape(q, neutral, f);
  const out = new Map<number, Pair>();
  for (const [id, p] of q) out.set(id, fromFace(f, p));
  return out;
}

/** What every moved face keeps (presets, the camera, a matched photo), on positions `q` in
 * face units: a closed mouth's inner lips move across together, and lids and lips never
 * cross (KEEP_APART). `neutral` holds the landmarks' source positions (pixels). */
export function keepFaceShape(q: Map<number, Pair>, neutral: Map<number, Pair>, f: FaceFrame): void {
  const gap = Math.max(MIN_GAP, MIN_GAP_PX / f.iod);
  // A closed mouth's inner lips (a hair apart) move across together: one sliding past the
  // other folds the sliver of photo between them.
  for (const [up, low] of INNER_LIPS) {
    const [a, c, na, nc] = [q.get(up), q.get(low), neutral.get(up), neutral.get(low)];
    if (!a || !c || !na || !nc || Math.hypot(na[0] - nc[0], na[1] - nc[1]) > CLOSED_LIPS * f.iod) continue;
    const [sa, sc] = [toFace(f, na), toFace(f, nc)];
    const shift = (a[0] - sa[0] + c[0] - sc[0]) / 2;
    q.set(up, [sa[0] + shift, a[1]]);
    q.set(low, [sc[0] + shift, c[1]]);
  }
  for (const [up, low] of KEEP_APART) {
    const a = q.get(up);
    const c = q.get(low);
    const [na, nc] = [neutral.get(up), neutral.get(low)];
    // Never further apart than the photo has them (a still pair stays still), and never
    // closer than the engine's half pixel.
    const own = na && nc ? toFace(f, nc)[1] - toFace(f, na)[1] : gap;
    const g = Math.max(Math.min(gap, own), MIN_GAP_PX / f.iod);
    if (a && c && a[1] > c[1] - g) {
      const mid = (a[1] + c[1]) / 2;
      q.set(up, [a[0], Math.min(a[1], mid - g / 2)]);
      q.set(low, [c[0], Math.max(c[1], mid + g / 2)]);
    }
  }
}

/** New positions for a pose: every anchor placed on a landmark moves by the blend, the
 * others stay where `pose` has them. Throws when the face cannot be measured. */
export function expressionPose(anchors: AnchorDoc[], pose: Pair[], mix: MixEntry[]): Pair[] {
  const base = new Map<number, Pair>();
  const neutral = new Map<number, Pair>();
  const index = new Map<number, number>();
  anchors.forEach((a, i) => {
    if (a.landmark === undefined || index.has(a.landmark)) return;
    index.set(a.landmark, i);
    base.set(a.landmark, pose[i]);
    neutral.set(a.landmark, [a.x, a.y]);
  });
  if (index.size === 0) throw new Error('no anchor sits on a face landmark: use Find face first');
  const moved = applyBlend(blend(mix), base, neutral);
  return pose.map((p, i) => {
    const id = anchors[i].landmark;
    return id !== undefined && index.get(id) === i ? moved.get(id) ?? p : p;
  });
}
