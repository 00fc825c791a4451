// The editor's document IS a recipe (public/schema/recipe.v1.json) as a plain object:
// what autosaves, what exports, what the worker renders. Edits return new documents
// (never mutate), so undo is a stack of references. Scaling to another photo size is the
// core's (`scaleDoc` in app/open.ts asks it).
import type { MethodName } from '../core/methods.ts';

export type Easing = 'linear' | 'ease-in' | 'ease-out' | 'ease-in-out' | { cubicBezier: [number, number, number, number] };
export type Pair = [number, number];

export interface AnchorDoc {
  x: number;
  y: number;
  sigma?: number;
  label?: string;
  mirror?: number;
  /** iBUG 300-W landmark index (0–67) when "Find face" placed this anchor. */
  landmark?: number;
}

export interface KeyframeDoc {
  name?: string;
  positions?: Pair[];
  duration?: number;
  hold?: number;
  easing?: Easing;
}

/** A second photo to morph into: its size, the same anchors placed on it (one per anchor,
 * in order, in its pixels), how it is aligned with the first, and the two curves. */
export interface MorphDoc {
  image: { src?: string; width: number; height: number };
  anchors: Pair[];
  align?: 'scale' | 'face';
  easing?: Easing;
  dissolve?: Easing;
}

export interface RecipeDoc {
  $schema?: string;
  format: 'facewarp-recipe';
  version: 1;
  name?: string;
  image: { src?: string; width: number; height: number };
  /** A name from the core's method list (`methods()` in core/index.ts). */
  method?: MethodName;
  pinning?: { corners?: boolean; border?: number };
  sigma?: number;
  smoothing?: number;
  /** A name from the core's filter list (`filters()`); bicubic when absent. */
  filter?: string;
  anchors: AnchorDoc[];
  keyframes: KeyframeDoc[];
  animation?: { fps?: number; frames?: number; loop?: 'once' | 'loop' | 'ping-pong'; loopCount?: number };
  morph?: MorphDoc;
}

/** An empty document for a photo: no anchors, a neutral pose and one expression pose. */
export function emptyDoc(width: number, height: number, name?: string): RecipeDoc {
  return {
    format: 'facewarp-recipe',
    version: 1,
    name,
    image: { width, height },
    method: 'piecewise',
    pinning: { corners: true, border: 2 },
    anchors: [],
    keyframes: [
      { name: 'neutral', hold: 0.3 },
      { name: 'expression', positions: [], duration: 0.8, easing: 'ease-in-out', hold: 0.4 },
    ],
    animation: { fps: 25, loop: 'ping-pong', loopCount: 0 },
  };
}

/** Destination positions of keyframe `k` (a keyframe without positions is the neutral pose). */
export function positionsOf(doc: RecipeDoc, k: number): Pair[] {
  const p = doc.keyframes[k]?.positions;
  return p ? p : doc.anchors.map((a) => [a.x, a.y] as Pair);
}

export function sources(doc: RecipeDoc): Pair[] {
  return doc.anchors.map((a) => [a.x, a.y]);
}

/** The keyframe the editor edits: the first expression pose, or the neutral one if alone. */
export function editedKeyframe(doc: RecipeDoc): number {
  return doc.keyframes.length > 1 ? 1 : 0;
}

function withKeyframePositions(doc: RecipeDoc, k: number, positions: Pair[]): RecipeDoc {
  if (k === 0 && doc.keyframes.length > 0 && !doc.keyframes[0].positions) {
    // Editing the neutral pose edits the sources.
    return { ...doc, anchors: doc.anchors.map((a, i) => ({ ...a, x: positions[i][0], y: positions[i][1] })) };
  }
  return { ...doc, keyframes: doc.keyframes.map((kf, j) => (j === k ? { ...kf, positions } : kf)) };
}

/** Materialise every keyframe's positions (so moving a source does not move the poses). */
function explicitPositions(doc: RecipeDoc): RecipeDoc {
  return { ...doc, keyframes: doc.keyframes.map((kf, k) => (k === 0 || kf.positions ? kf : { ...kf, positions: positionsOf(doc, k) })) };
}

/**
 * Where points of the first photo probably are on a morph's second photo: each follows its
 * nearest anchor pair (where that anchor sits on the second photo, plus the offset scaled
 * between the photos' sizes), or, with no pairs yet, the photo is scaled.
 */
export function guessOnSecond(doc: RecipeDoc, morph: MorphDoc, points: Pair[]): Pair[] {
  const k = Math.sqrt((morph.image.width * morph.image.height) / (doc.image.width * doc.image.height));
  const pairs = doc.anchors.map((a, i) => [[a.x, a.y], morph.anchors[i]] as const).filter(([, b]) => b !== undefined);
  return points.map(([x, y]) => {
    if (pairs.length === 0) return [((x + 0.5) * morph.image.width) / doc.image.width - 0.5, ((y + 0.5) * morph.image.height) / doc.image.height - 0.5];
    let best = pairs[0];
    for (const p of pairs) if (Math.hypot(p[0][0] - x, p[0][1] - y) < Math.hypot(best[0][0] - x, best[0][1] - y)) best = p;
    const [a, b] = best;
    const q: Pair = [b[0] + (x - a[0]) * k, b[1] + (y - a[1]) * k];
    return [Math.min(morph.image.width - 1, Math.max(0, q[0])), Math.min(morph.image.height - 1, Math.max(0, q[1]))];
  });
}

/** The morph section with anchors for `points` appended (guessed, see `guessOnSecond`). */
function morphWith(doc: RecipeDoc, points: Pair[]): MorphDoc | undefined {
  return doc.morph && { ...doc.morph, anchors: [...doc.morph.anchors, ...guessOnSecond(doc, doc.morph, points)] };
}

export function addAnchor(doc: RecipeDoc, x: number, y: number): RecipeDoc {
  const d = explicitPositions(doc);
  return {
    ...d,
    anchors: [...d.anchors, { x, y }],
    keyframes: d.keyframes.map((kf) => (kf.positions ? { ...kf, positions: [...kf.positions, [x, y] as Pair] } : kf)),
    ...(d.morph ? { morph: morphWith(d, [[x, y]]) } : {}),
  };
}

/** Start a morph into a second photo of `width`×`height` with the anchors at `anchors`
 * there (guessed from the first photo's when not given); `undefined` ends it. */
export function setMorph(doc: RecipeDoc, morph: MorphDoc | undefined): RecipeDoc {
  if (!morph) {
    const { morph: _gone, ...rest } = doc;
    return rest;
  }
  return { ...doc, morph };
}

/** Move anchors on the morph's second photo (`moves`: anchor id → [x, y] in its pixels). */
export function moveMorphAnchors(doc: RecipeDoc, moves: Map<number, Pair>): RecipeDoc {
  if (!doc.morph) return doc;
  return { ...doc, morph: { ...doc.morph, anchors: doc.morph.anchors.map((p, i) => moves.get(i) ?? p) } };
}

export function deleteAnchors(doc: RecipeDoc, ids: Iterable<number>): RecipeDoc {
  const gone = new Set(ids);
  if (gone.size === 0) return doc;
  const remap = new Map<number, number>();
  let n = 0;
  doc.anchors.forEach((_, i) => {
    if (!gone.has(i)) remap.set(i, n++);
  });
  const anchors = doc.anchors
    .filter((_, i) => !gone.has(i))
    .map((a) => {
      const { mirror, ...rest } = a;
      const m = mirror === undefined ? undefined : remap.get(mirror);
      return m === undefined ? rest : { ...rest, mirror: m };
    });
  return {
    ...doc,
    anchors,
    keyframes: doc.keyframes.map((kf) => (kf.positions ? { ...kf, positions: kf.positions.filter((_, i) => !gone.has(i)) } : kf)),
    ...(doc.morph ? { morph: { ...doc.morph, anchors: doc.morph.anchors.filter((_, i) => !gone.has(i)) } } : {}),
  };
}

export type Space = 'source' | 'destination';

/**
 * Move anchors to new positions in one space. `moves` maps anchor id → new [x, y].
 * Source moves keep the poses where they were (the anchor slides on the face).
 */
export function moveAnchors(doc: RecipeDoc, space: Space, moves: Map<number, Pair>, k = editedKeyframe(doc)): RecipeDoc {
  if (space === 'destination') {
    const pos = positionsOf(doc, k).map((p, i) => moves.get(i) ?? p);
    return withKeyframePositions(doc, k, pos);
  }
  const d = explicitPositions(doc);
  return { ...d, anchors: d.anchors.map((a, i) => { const m = moves.get(i); return m ? { ...a, x: m[0], y: m[1] } : a; }) };
}

export function setSigma(doc: RecipeDoc, ids: Iterable<number>, sigma: number | undefined): RecipeDoc {
  const set = new Set(ids);
  return {
    ...doc,
    anchors: doc.anchors.map((a, i) => {
      if (!set.has(i)) return a;
      const { sigma: _old, ...rest } = a;
      return sigma === undefined ? rest : { ...rest, sigma };
    }),
  };
}

/** Pair two anchors as mirror partners (unpairing their previous partners). */
export function pairMirror(doc: RecipeDoc, a: number, b: number): RecipeDoc {
  return {
    ...doc,
    anchors: doc.anchors.map((an, i) => {
      const { mirror, ...rest } = an;
      if (i === a) return { ...rest, mirror: b };
      if (i === b) return { ...rest, mirror: a };
      if (mirror === a || mirror === b) return rest;
      return an;
    }),
  };
}

export function unpairMirror(doc: RecipeDoc, ids: Iterable<number>): RecipeDoc {
  const set = new Set(ids);
  return {
    ...doc,
    anchors: doc.anchors.map((an, i) => {
      const { mirror, ...rest } = an;
      return set.has(i) || (mirror !== undefined && set.has(mirror)) ? rest : an;
    }),
  };
}

/**
 * Guess mirror pairs about a vertical axis: the axis is the median x of the anchors; two
 * anchors pair when each is the other's closest match to its mirror image, within
 * `tolerance` (default 6 % of the anchors' spread). Anchors on the axis stay unpaired.
 */
export function guessMirrors(doc: RecipeDoc, tolerance?: number): RecipeDoc {
  const pts = sources(doc);
  if (pts.length < 2) return doc;
  const xs = pts.map((p) => p[0]).sort((a, b) => a - b);
  const axis = xs[Math.floor(xs.length / 2)];
  const spread = Math.max(1, xs[xs.length - 1] - xs[0]);
  const tol = tolerance ?? 0.06 * spread;
  const best = pts.map((p, i) => {
    const mx = 2 * axis - p[0];
    let bi = -1;
    let bd = Infinity;
    pts.forEach((q, j) => {
      if (j === i || Math.sign(q[0] - axis) === Math.sign(p[0] - axis)) return;
      const d = Math.hypot(q[0] - mx, q[1] - p[1]);
      if (d < bd) { bd = d; bi = j; }
    });
    return { bi, bd, onAxis: Math.abs(p[0] - axis) < tol / 2 };
  });
  return {
    ...doc,
    anchors: doc.anchors.map((a, i) => {
      const { mirror: _m, ...rest } = a;
      const b = best[i];
      const ok = !b.onAxis && b.bi >= 0 && b.bd <= tol && best[b.bi].bi === i && !best[b.bi].onAxis;
      return ok ? { ...rest, mirror: b.bi } : rest;
    }),
  };
}

// ---------------------------------------------------------------- keyframes

/** Insert a copy of keyframe `k` after it (the new pose starts where `k` is). */
export function duplicateKeyframe(doc: RecipeDoc, k: number): RecipeDoc {
  const src = doc.keyframes[k];
  const copy: KeyframeDoc = {
    ...src,
    name: src.name ? `${src.name} copy` : undefined,
    positions: positionsOf(doc, k).map((p) => [p[0], p[1]] as Pair),
    duration: src.duration ?? 1,
  };
  const keyframes = [...doc.keyframes];
  keyframes.splice(k + 1, 0, copy);
  return { ...doc, keyframes };
}

/** A new pose after `k`: the neutral pose, ready to be shaped. */
export function addKeyframe(doc: RecipeDoc, k: number): RecipeDoc {
  const kf: KeyframeDoc = { name: `pose ${doc.keyframes.length}`, positions: sources(doc), duration: 0.8, easing: 'ease-in-out', hold: 0.3 };
  const keyframes = [...doc.keyframes];
  keyframes.splice(k + 1, 0, kf);
  return { ...doc, keyframes };
}

/** Remove keyframe `k` (never the last one). */
export function removeKeyframe(doc: RecipeDoc, k: number): RecipeDoc {
  if (doc.keyframes.length <= 1) return doc;
  const d = { ...doc, keyframes: doc.keyframes.map((kf, j) => (j === 0 || kf.positions ? kf : { ...kf, positions: positionsOf(doc, j) })) };
  return { ...d, keyframes: d.keyframes.filter((_, j) => j !== k) };
}

/** Move keyframe `k` one place earlier (-1) or later (+1). */
export function moveKeyframe(doc: RecipeDoc, k: number, dir: -1 | 1): RecipeDoc {
  const j = k + dir;
  if (j < 0 || j >= doc.keyframes.length) return doc;
  // Materialise positions first: an implicit neutral pose must keep its meaning when moved.
  const keyframes = doc.keyframes.map((kf, i) => (kf.positions ? kf : { ...kf, positions: positionsOf(doc, i) }));
  [keyframes[k], keyframes[j]] = [keyframes[j], keyframes[k]];
  return { ...doc, keyframes };
}

export function setKeyframe(doc: RecipeDoc, k: number, patch: Partial<Omit<KeyframeDoc, 'positions'>>): RecipeDoc {
  return { ...doc, keyframes: doc.keyframes.map((kf, j) => (j === k ? { ...kf, ...patch } : kf)) };
}

/** Start time (s) of each keyframe's pose, and the total: hold₀, duration₁, hold₁, … */
export function keyframeTimes(doc: RecipeDoc): { starts: number[]; total: number } {
  const starts: number[] = [];
  let t = 0;
  doc.keyframes.forEach((kf, k) => {
    if (k > 0) t += kf.duration ?? 1;
    starts.push(t);
    t += kf.hold ?? 0;
  });
  return { starts, total: t };
}

/**
 * Put a new set of anchors on the photo (from "Find face"). `keep` appends them to the
 * anchors already there (their mirror indices shifted); otherwise they replace them. Every
 * pose of the new anchors starts at the neutral position; the timing is kept.
 */
export function placeAnchors(doc: RecipeDoc, placed: AnchorDoc[], keep: boolean): RecipeDoc {
  // Replaced, every pose is neutral again: names that said what a pose did no longer do
  // (a pose named after an expression, a project named after its pose).
  const renamed = (kf: KeyframeDoc, k: number): KeyframeDoc => (k === 0 ? { ...kf, positions: undefined } : { ...kf, name: `pose ${k}`, positions: [] as Pair[] });
  const base = keep ? explicitPositions(doc) : { ...renameAfterPose(doc, doc.keyframes.map((kf, k) => renamed(kf, k).name)), anchors: [] as AnchorDoc[], keyframes: doc.keyframes.map(renamed) };
  const offset = base.anchors.length;
  const added = placed.map((a) => (a.mirror !== undefined ? { ...a, mirror: a.mirror + offset } : { ...a }));
  const neutral = added.map((a) => [a.x, a.y] as Pair);
  // On a morph's second photo the new anchors go where the old ones suggest (Find face on
  // that photo then puts them on its face).
  const morph = doc.morph && { ...doc.morph, anchors: [...(keep ? doc.morph.anchors : []), ...guessOnSecond(doc, doc.morph, neutral)] };
  return {
    ...base,
    anchors: [...base.anchors, ...added],
    keyframes: base.keyframes.map((kf) => (kf.positions ? { ...kf, positions: [...kf.positions, ...neutral.map((p) => [p[0], p[1]] as Pair)] } : kf)),
    ...(morph ? { morph } : {}),
  };
}

/**
 * A project named after one of its poses ("astronaut: surprised smile") follows that pose's
 * new name; `names[k]` is pose k's new name.
 */
export function renameAfterPose(doc: RecipeDoc, names: (string | undefined)[]): RecipeDoc {
  const name = doc.name;
  if (!name) return doc;
  for (const [k, kf] of doc.keyframes.entries()) {
    if (kf.name && names[k] && names[k] !== kf.name && name.endsWith(`: ${kf.name}`)) return { ...doc, name: `${name.slice(0, -kf.name.length)}${names[k]}` };
  }
  return doc;
}

/** Set every anchor's position in pose `k` at once. */
export function setPose(doc: RecipeDoc, k: number, positions: Pair[]): RecipeDoc {
  return withKeyframePositions(doc, k, positions);
}
