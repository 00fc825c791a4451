// Someone else's expression on the photo: a performer's landmarks (a camera frame) or another
// photo's (Match a photo) become displacements in the face-normalised frame the presets use
// (eye centres, inter-ocular unit), and those move the photo's landmark anchors in the photo's
// own face frame. Pure functions, no DOM, unit-tested in retarget.test.ts.
//
// Head motion is ignored: each frame is first aligned to the performer's neutral by the
// similarity (Procrustes) of the stable points (the eye corners), so the head's
// position, roll and distance cancel; a small turn's sideways shift of the nose and mouth is
// taken away too. Only what moves against those points (brows, lids, lips, jaw) reaches the
// photo. A nod still moves the mouth a little up or down (there is no depth to tell it from
// an expression).
import type { AnchorDoc, Pair } from '../editor/document.ts';
import { faceFrame, fromFace, keepFaceShape, toFace, type FaceFrame } from './presets.ts';
import { applyAffine, fitSimilarity, type Affine } from './similarity.ts';

/** Points that an expression hardly moves and a head turn hardly shifts: the eye corners.
 * (The nose stands out from the face: a turn shifts it sideways, and a fit that followed it
 * would turn the whole face.) */
export const STABLE = [36, 39, 42, 45];

/** Parts of the face that stand out from the eye line, each with its midline points: a head
 * turn shifts such a part sideways as a whole, an expression hardly ever does (it changes
 * the part's shape), so each part's sideways shift along its midline is taken away. */
const PARTS: { points: number[]; midline: number[] }[] = [
  { points: range(27, 35), midline: [28, 29, 30, 33] },
  { points: range(48, 67), midline: [51, 57, 62, 66] },
];
function range(a: number, b: number): number[] {
  return Array.from({ length: b - a + 1 }, (_, i) => a + i);
}

/**
 * How much of each part's move the face model sees: face-api's 68-landmark net pulls its
 * points toward an average face, so it reports only part of how far a mouth corner or a brow
 * went. Measured on the astronaut and on Marie Curie, each warped by every named expression
 * by known amounts and cut as a webcam frames a face (the model's move along the true move,
 * over the true move's size; the two faces agreed within 0.13): mouth corners 0.43, brows 0.40,
 * jaw 0.63, outer lips 0.75, inner lips 0.69. Eyelids: 0.05 (the model hardly sees a blink; no
 * gain brings back what it does not see, so they are left as they are). Moves read from the
 * model are divided by these.
 */
export const MODEL_SEES: readonly number[] = Array.from({ length: 68 }, (_, i) => {
  if (i <= 16) return 0.63;
  if (i <= 26) return 0.4;
  if (i <= 47) return 1;
  if (i === 48 || i === 54 || i === 60 || i === 64) return 0.43;
  if (i <= 59) return 0.75;
  return 0.69;
});

const asMap = (pts: Pair[]) => new Map(pts.map((p, i) => [i, p] as [number, Pair]));

/** The mean of several sets of 68 landmarks (a neutral held over a few frames). */
export function meanLandmarks(sets: Pair[][]): Pair[] {
  if (!sets.length) throw new Error('no landmarks to average');
  return sets[0].map((_, i) => [sets.reduce((s, l) => s + l[i][0], 0) / sets.length, sets.reduce((s, l) => s + l[i][1], 0) / sets.length] as Pair);
}

/**
 * The performer's expression: each landmark's displacement from `neutral`, in the neutral's
 * face units (u across the face, v down it), after `current` is aligned to `neutral` by the
 * similarity of the stable points (position, roll and scale of the head cancel), with the
 * nose's and the mouth's sideways shift as a whole taken away (a head turn's), and each
 * move divided by how much of it the face model sees (`sees`; null for exact landmarks).
 * `stable`: the points the alignment fits (the eye corners unless said otherwise; none:
 * `current` is already aligned).
 */
export function expressionDeltas(current: Pair[], neutral: Pair[], sees: readonly number[] | null = MODEL_SEES, stable: number[] = STABLE): Pair[] {
  if (current.length !== 68 || neutral.length !== 68) throw new Error('a performance needs 68 landmarks per frame');
  const m: Affine = stable.length ? fitSimilarity(current, neutral, stable) : [1, 0, 0, 0, 1, 0];
  const f = faceFrame(asMap(neutral));
  const d = current.map((p, i): Pair => {
    const a = toFace(f, applyAffine(m, p));
    const n = toFace(f, neutral[i]);
    return [a[0] - n[0], a[1] - n[1]];
  });
  for (const part of PARTS) {
    const shift = part.midline.reduce((s, i) => s + d[i][0], 0) / part.midline.length;
    for (const i of part.points) d[i] = [d[i][0] - shift, d[i][1]];
  }
  return sees ? d.map(([u, v], i) => [u / sees[i], v / sees[i]]) : d;
}

/** The photo's face frame and its landmark anchors (landmark → anchor index, source position). */
export interface PhotoFace {
  frame: FaceFrame;
  index: Map<number, number>;
  neutral: Map<number, Pair>;
}

/** The photo's face, from the anchors Find face placed. Throws if it cannot be measured. */
export function photoFace(anchors: AnchorDoc[]): PhotoFace {
  const index = new Map<number, number>();
  const neutral = new Map<number, Pair>();
  anchors.forEach((a, i) => {
    if (a.landmark === undefined || index.has(a.landmark)) return;
    index.set(a.landmark, i);
    neutral.set(a.landmark, [a.x, a.y]);
  });
  if (index.size === 0) throw new Error('no anchor sits on a face landmark: use Find face first');
  return { frame: faceFrame(neutral), index, neutral };
}

/**
 * The photo's pose for an expression given as `deltas` (68 displacements in face units):
 * each landmark anchor moves from its place in `base` (a pose; the neutral by default) by
 * `intensity` × its delta in the photo's face frame; lids and lips keep their order; every
 * other anchor stays where `base` has it.
 */
export function retargetPose(anchors: AnchorDoc[], deltas: Pair[], intensity: number, base: Pair[] = anchors.map((a) => [a.x, a.y]), face: PhotoFace = photoFace(anchors)): Pair[] {
  const f = face.frame;
  const q = new Map<number, Pair>();
  for (const [lm, i] of face.index) {
    const b = toFace(f, base[i]);
    const d = deltas[lm] ?? [0, 0];
    q.set(lm, [b[0] + intensity * d[0], b[1] + intensity * d[1]]);
  }
  keepFaceShape(q, face.neutral, f);
  const out = base.map((p) => [p[0], p[1]] as Pair);
  for (const [lm, i] of face.index) out[i] = fromFace(f, q.get(lm)!);
  return out;
}

