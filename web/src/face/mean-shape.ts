// The mean face: where each of the 68 landmarks (iBUG 300-W order) lies in the face frame
// (origin between the eye centres, unit the distance between them, u from the person's
// right eye to their left, v down the face). The mean of the 28 faces Find face found in
// the group fixture and the sample photo, each in its own frame, then made symmetric (each
// point averaged with its mirror's). It measures a face whose eyes the photo does not hold
// whole (a selfie cut through the brows, a face at the photo's side): `fitFrame`.
import type { Pair } from '../editor/document.ts';

/** x, y of each landmark in turn. */
const MEAN: readonly number[] = [
  -1.194, -0.009, -1.172, 0.302, -1.117, 0.591, -1.055, 0.850, -0.948, 1.127, -0.786, 1.350,
  -0.596, 1.502, -0.358, 1.646, 0.000, 1.731, 0.358, 1.646, 0.596, 1.502, 0.786, 1.350,
  0.948, 1.127, 1.055, 0.850, 1.117, 0.591, 1.172, 0.302, 1.194, -0.009, -0.922, -0.234,
  -0.783, -0.316, -0.594, -0.345, -0.426, -0.331, -0.276, -0.285, 0.276, -0.285, 0.426, -0.331,
  0.594, -0.345, 0.783, -0.316, 0.922, -0.234, 0.000, 0.035, 0.000, 0.248, 0.000, 0.455,
  0.000, 0.642, -0.193, 0.748, -0.105, 0.777, 0.000, 0.803, 0.105, 0.777, 0.193, 0.748,
  -0.687, -0.008, -0.581, -0.052, -0.432, -0.057, -0.304, 0.013, -0.421, 0.052, -0.573, 0.052,
  0.304, 0.013, 0.432, -0.057, 0.581, -0.052, 0.687, -0.008, 0.573, 0.052, 0.421, 0.052,
  -0.399, 1.125, -0.251, 1.076, -0.087, 1.026, 0.000, 1.048, 0.087, 1.026, 0.251, 1.076,
  0.399, 1.125, 0.252, 1.217, 0.127, 1.266, 0.000, 1.282, -0.127, 1.266, -0.252, 1.217,
  -0.365, 1.122, -0.119, 1.121, 0.000, 1.121, 0.119, 1.121, 0.365, 1.122, 0.117, 1.143,
  0.000, 1.149, -0.117, 1.143,
];

/** Landmarks a face must show at least to be measured by the mean face. */
export const MIN_FIT = 8;

/** The frame in which `MEAN` best fits the landmarks given (index → position, pixels): the
 * least-squares similarity (scale, turn, shift; no mirroring) from the mean face to them.
 * Null with fewer than `MIN_FIT` landmarks, or when they lie in too small a part of the
 * face to measure it (the fit would turn and scale it on a few millimetres of lip). */
export function fitFrame(lm: ReadonlyMap<number, Pair>): { origin: Pair; u: Pair; v: Pair; iod: number } | null {
  const pts = [...lm].filter(([i]) => Number.isInteger(i) && i >= 0 && i < 68);
  if (pts.length < MIN_FIT) return null;
  const centre = (f: (i: number, p: Pair) => number) => pts.reduce((s, [i, p]) => s + f(i, p), 0) / pts.length;
  const [mx, my] = [centre((i) => MEAN[2 * i]), centre((i) => MEAN[2 * i + 1])];
  const [px, py] = [centre((_, p) => p[0]), centre((_, p) => p[1])];
  // Umeyama in the plane: over the centred points, a = Σ m·p and b = Σ m×p; the turn is
  // atan2(b, a) and the scale √(a² + b²) / Σ|m|².
  let a = 0;
  let b = 0;
  let mm = 0;
  for (const [i, p] of pts) {
    const [ux, uy, qx, qy] = [MEAN[2 * i] - mx, MEAN[2 * i + 1] - my, p[0] - px, p[1] - py];
    a += ux * qx + uy * qy;
    b += ux * qy - uy * qx;
    mm += ux * ux + uy * uy;
  }
  // Points within 0.3 of an eye distance of their middle on average (the inner lips alone,
  // one eye): too small a part of the face to measure it.
  const r = Math.hypot(a, b);
  if (!(mm > 0.09 * pts.length) || !(r > 0)) return null;
  const s = r / mm;
  const u: Pair = [a / r, b / r];
  const v: Pair = [-u[1], u[0]];
  // The mean face's origin (0, 0) carried into the photo.
  const origin: Pair = [px - s * (mx * u[0] + my * v[0]), py - s * (mx * u[1] + my * v[1])];
  return { origin, u, v, iod: s };
}
