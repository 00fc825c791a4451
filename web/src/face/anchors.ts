// From 68 detected landmarks to an anchor set: the points that move in expressions
// (jaw, brows, nose, eyelids, lips) on their landmarks, plus still points on the
// forehead, the hairline and a ring around the face so hair and background stay put.

import { guessOnSecond, type AnchorDoc, type MorphDoc, type Pair, type RecipeDoc } from '../editor/document.ts';
import { MIRROR, faceFrame, fromFace, mean, toFace } from './presets.ts';

const REGION: [number, number, string][] = [
  [0, 16, 'jaw'],
  [17, 26, 'brow'],
  [27, 35, 'nose'],
  [36, 47, 'eye'],
  [48, 59, 'lips'],
  [60, 67, 'inner lips'],
];
const regionOf = (i: number) => REGION.find(([a, b]) => i >= a && i <= b)?.[2] ?? 'face';

/** Anchors never closer than this (px; the core refuses 0.5): closer pairs make the RBF system ill-conditioned. */
const MIN_SPACING = 1;
/** A closed mouth's inner lips are placed this far apart (px). */
const INNER_GAP = 1.2;

/**
 * Anchors for one face: every landmark (a closed mouth's inner lips drawn apart a little),
 * still points around it. Still points outside the photo are left out.
 */
export function landmarksToAnchors(landmarks: Pair[], width: number, height: number): AnchorDoc[] {
  if (landmarks.length !== 68) throw new Error(`expected 68 landmarks, got ${landmarks.length}`);
  const lm = new Map(landmarks.map((p, i) => [i, p] as [number, Pair]));
  const f = faceFrame(lm);
  const mouthOpen = Math.hypot(landmarks[62][0] - landmarks[66][0], landmarks[62][1] - landmarks[66][1]) > 0.08 * f.iod;
  const out: (AnchorDoc & { key: string; pairKey?: string })[] = [];
  const inside = ([x, y]: Pair) => x >= 1 && y >= 1 && x <= width - 2 && y <= height - 2;
  const tooClose = ([x, y]: Pair) => out.some((a) => Math.hypot(a.x - x, a.y - y) < MIN_SPACING);
  const push = (p: Pair, a: Omit<AnchorDoc, 'x' | 'y'> & { key: string; pairKey?: string }) => {
    if (!inside(p) || tooClose(p)) return;
    out.push({ x: Math.round(p[0] * 100) / 100, y: Math.round(p[1] * 100) / 100, ...a });
  };
  // A closed mouth's inner lips lie on each other: the upper ones go a little above their
  // meeting line and the lower ones a little below (INNER_GAP apart), so a mouth that opens
  // opens between them (the core then draws its inside: teeth and a dark gap). Its inner
  // corners (60, 64) sit on the outer ones and are left out (a sliver between them folds
  // as soon as the two move a little differently).
  const at = (i: number): Pair => {
    const partner = ({ 61: 67, 62: 66, 63: 65, 65: 63, 66: 62, 67: 61 } as Record<number, number>)[i];
    if (mouthOpen || partner === undefined) return landmarks[i];
    const [u, v] = toFace(f, landmarks[i]);
    const mid = (v + toFace(f, landmarks[partner])[1]) / 2;
    const half = INNER_GAP / 2 / f.iod;
    return fromFace(f, [u, i < 64 ? Math.min(v, mid - half) : Math.max(v, mid + half)]);
  };
  for (let i = 0; i < 68; i++) if (mouthOpen || (i !== 60 && i !== 64)) push(at(i), { landmark: i, label: `${regionOf(i)} · landmark ${i}`, key: `l${i}`, pairKey: MIRROR[i] !== i ? `l${MIRROR[i]}` : undefined });
  // Still points in the face frame (u across, v down; unit = inter-ocular distance).
  const q = (i: number) => toFace(f, landmarks[i]);
  const still = (name: string, pos: Pair, key: string, pairKey?: string) => push(fromFace(f, pos), { label: name, key, pairKey });
  const centre = toFace(f, mean(landmarks));
  // Forehead (half an eye distance above the brows) and hairline (a whole one).
  for (const [i, name] of [[17, 'outer'], [19, 'middle'], [21, 'inner']] as [number, string][]) {
    const m = MIRROR[i];
    for (const [lift, what] of [[0.5, 'forehead'], [1.05, 'hairline']] as [number, string][]) {
      const [u, v] = q(i);
      const [mu, mv] = q(m);
      still(`${what}, ${name} right`, [u, v - lift], `${what}${i}`, `${what}${m}`);
      still(`${what}, ${name} left`, [mu, mv - lift], `${what}${m}`, `${what}${i}`);
    }
  }
  for (const [lift, what] of [[0.5, 'forehead'], [1.05, 'hairline']] as [number, string][]) {
    const top = (q(21)[1] + q(22)[1]) / 2;
    still(`${what}, centre`, [0, top - lift], `${what}c`);
  }
  // A ring around the jaw line, 0.45 eye distances outside it (cheeks, neck, background);
  // under the chin (jaw points 5–11) a point for every jaw point, and a little further
  // out, so a dropping jaw compresses the neck evenly instead of pushing a V into the
  // collar below it.
  for (let j = 0; j <= 16; j++) {
    const under = j >= 5 && j <= 11;
    if (!under && j % 2 === 1) continue;
    const [u, v] = q(j);
    const d: Pair = [u - centre[0], v - centre[1]];
    const n = Math.hypot(d[0], d[1]) || 1;
    const out = under ? 0.55 : 0.45;
    const m = 16 - j;
    still(`around the face ${j + 1}`, [u + (out * d[0]) / n, v + (out * d[1]) / n], `ring${j}`, m !== j ? `ring${m}` : undefined);
  }
  // Temples, beside the outer brow ends.
  still('temple right', [q(0)[0] - 0.3, q(17)[1] - 0.1], 'templeR', 'templeL');
  still('temple left', [q(16)[0] + 0.3, q(26)[1] - 0.1], 'templeL', 'templeR');
  const byKey = new Map(out.map((a, i) => [a.key, i]));
  return out.map(({ key: _key, pairKey, ...a }) => {
    const m = pairKey !== undefined ? byKey.get(pairKey) : undefined;
    return m !== undefined ? { ...a, mirror: m } : a;
  });
}

/**
 * The anchors of a morph's second photo from the face found on it: each anchor of the first
 * photo that Find face placed takes its counterpart on the second (the same landmark, or the
 * same still point by its label); the others (placed by hand) are guessed from their nearest
 * matched neighbour (`guessOnSecond`). `matched` counts the anchors placed on the face.
 */
export function secondPhotoAnchors(doc: RecipeDoc, morph: MorphDoc, landmarks: Pair[]): { anchors: Pair[]; matched: number } {
  const found = landmarksToAnchors(landmarks, morph.image.width, morph.image.height);
  const byLandmark = new Map(found.filter((a) => a.landmark !== undefined).map((a) => [a.landmark, a]));
  const byLabel = new Map(found.filter((a) => a.landmark === undefined && a.label).map((a) => [a.label, a]));
  const placed = doc.anchors.map((a) => (a.landmark !== undefined ? byLandmark.get(a.landmark) : a.label ? byLabel.get(a.label) : undefined));
  const matched = placed.filter(Boolean).length;
  // The guesses follow the matched anchors only.
  const known: RecipeDoc = { ...doc, anchors: doc.anchors.filter((_, i) => placed[i]) };
  const knownMorph: MorphDoc = { ...morph, anchors: placed.filter((p): p is AnchorDoc => !!p).map((p) => [p.x, p.y]) };
  const anchors = doc.anchors.map((a, i): Pair => {
    const p = placed[i];
    return p ? [p.x, p.y] : guessOnSecond(known, knownMorph, [[a.x, a.y]])[0];
  });
  return { anchors, matched };
}

/**
 * Points placed by hand on the first photo, carried to the second by the faces found on
 * both: through the face frame (eye centres, inter-ocular distance: a similarity) and then
 * bent by the landmarks nearby (each landmark's leftover offset, weighted by closeness), so
 * a point beside the mouth follows that mouth. Clamped to the second photo.
 */
export function transferByFaces(points: Pair[], lmA: Pair[], lmB: Pair[], width: number, height: number): Pair[] {
  const fa = faceFrame(new Map(lmA.map((p, i) => [i, p] as [number, Pair])));
  const fb = faceFrame(new Map(lmB.map((p, i) => [i, p] as [number, Pair])));
  const rigid = (p: Pair) => fromFace(fb, toFace(fa, p));
  const rest = lmA.map((p, j): Pair => {
    const q = rigid(p);
    return [lmB[j][0] - q[0], lmB[j][1] - q[1]];
  });
  return points.map((p): Pair => {
    const q = rigid(p);
    // Inverse-distance weights (a point on a landmark follows it), fading past about a
    // third of an eye distance; far from every landmark the constant wins: the similarity.
    let ws = Math.exp(-2), dx = 0, dy = 0;
    lmA.forEach((a, j) => {
      const d2 = ((a[0] - p[0]) ** 2 + (a[1] - p[1]) ** 2) / fa.iod ** 2;
      const w = Math.exp(-d2 / (2 * 0.35 ** 2)) / (d2 + 0.05 ** 2);
      ws += w;
      dx += w * rest[j][0];
      dy += w * rest[j][1];
    });
    return [Math.min(width - 1, Math.max(0, q[0] + dx / ws)), Math.min(height - 1, Math.max(0, q[1] + dy / ws))];
  });
}
