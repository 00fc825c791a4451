// The least-squares similarity between two sets of face points (Procrustes in closed form),
// and the affine maps it gives: aligning a performer's frames (retarget.ts), a second photo's
// face (match.ts), and the mean face to the landmarks a photo holds (mean-shape.ts).
import type { Pair } from '../editor/document.ts';

/** x' = a·x + b·y + c, y' = d·x + e·y + f. */
export type Affine = [number, number, number, number, number, number];

export const applyAffine = (m: Affine, [x, y]: Pair): Pair => [m[0] * x + m[1] * y + m[2], m[3] * x + m[4] * y + m[5]];

/** The least-squares similarity (rotation, uniform scale, translation; no reflection)
 * taking `from[i]` to `to[i]` over `use`: Procrustes in closed form. */
export function fitSimilarity(from: Pair[], to: Pair[], use: readonly number[]): Affine {
  const n = use.length;
  let fx = 0, fy = 0, tx = 0, ty = 0;
  for (const i of use) {
    fx += from[i][0] / n;
    fy += from[i][1] / n;
    tx += to[i][0] / n;
    ty += to[i][1] / n;
  }
  let sxx = 0, sxy = 0, ss = 0;
  for (const i of use) {
    const [ax, ay] = [from[i][0] - fx, from[i][1] - fy];
    const [bx, by] = [to[i][0] - tx, to[i][1] - ty];
    sxx += ax * bx + ay * by;
    sxy += ax * by - ay * bx;
    ss += ax * ax + ay * ay;
  }
  const a = ss > 0 ? sxx / ss : 1;
  const b = ss > 0 ? sxy / ss : 0;
  return [a, -b, tx - a * fx + b * fy, b, a, ty - b * fx - a * fy];
}
