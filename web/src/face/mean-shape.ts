// The mean face: where each of the 68 landmarks (iBUG 300-W order) lies in the face frame
// (origin between the eye centres, unit the distance between them, u from the person's
// right eye to their left, v down the face). The mean of the 28 faces Find face found in
// the group fixture and the sample photo, each in its own frame, then made symmetric (each
// point averaged with its mirror's). It measures a face whose eyes the photo does not hold
// whole (a selfie cut through the brows, a face at the photo's side): `fitFrame`.
import type { Pair } from '../editor/document.ts';
import { applyAffine, fitSimilarity } from './similarity.ts';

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
 * least-squares similarity (scale, turn, shift; no mirroring) from the mean face to them
 * (`fitSimilarity`), which carries the mean face's frame into the photo. Null with fewer
 * than `MIN_FIT` landmarks, or when they lie in too small a part of the face to measure it
 * (the fit would turn and scale it on a few millimetres of lip). */
export function fitFrame(lm: ReadonlyMap<number, Pair>): { origin: Pair; u: Pair; v: Pair; iod: number } | null {
  const use = [...lm.keys()].filter((i) => Number.isInteger(i) && i >= 0 && i < 68);
  if (use.length < MIN_FIT) return null;
  const mean = Array.from({ length: 68 }, (_, i): Pair => [MEAN[2 * i], MEAN[2 * i + 1]]);
  // Points within 0.3 of an eye distance of their middle on average (the inner lips alone,
  // one eye): too small a part of the face to measure it.
  const [mx, my] = [use.reduce((s, i) => s + mean[i][0], 0) / use.length, use.reduce((s, i) => s + mean[i][1], 0) / use.length];
  if (!(use.reduce((s, i) => s + (mean[i][0] - mx) ** 2 + (mean[i][1] - my) ** 2, 0) > 0.09 * use.length)) return null;
  const photo = Array.from({ length: 68 }, (_, i): Pair => lm.get(i) ?? [0, 0]);
  const m = fitSimilarity(mean, photo, use);
  // The mean face's unit steps along its u and v, and its origin, in the photo.
  const iod = Math.hypot(m[0], m[3]);
  if (!(iod > 0)) return null;
  const u: Pair = [m[0] / iod, m[3] / iod];
  return { origin: applyAffine(m, [0, 0]), u, v: [-u[1], u[0]], iod };
}
