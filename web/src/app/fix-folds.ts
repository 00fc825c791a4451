// "Fix folds": the pose pulled back just enough that it no longer folds the photo over,
// touching only the anchors that moved furthest for their place. Each anchor's movement is
// measured against the distance to its nearest neighbour (what decides whether a triangle
// flips, or a Gaussian pulls the photo through itself); movements over a cap are shortened
// to it, in their own direction, and the largest cap that does not fold is found by
// bisection against the engine's own fold count. Anchors under the cap, most of an
// expression, stay exactly where they were. DOM-free; the fold count comes from the render
// session (a full render at working size).
import type { Pair } from '../editor/document.ts';

export interface Unfolded {
  positions: Pair[];
  /** The anchors that were pulled back, furthest first. */
  pulledBack: number[];
}

/** Each point's distance to its nearest other point (Infinity when it is alone). */
export function nearestDistances(points: readonly Pair[]): number[] {
  return points.map((p, i) => {
    let best = Infinity;
    points.forEach((q, j) => {
      if (j !== i) best = Math.min(best, Math.hypot(q[0] - p[0], q[1] - p[1]));
    });
    return best;
  });
}

/** How far each anchor moves, in units of its nearest-neighbour distance. */
function reaches(neutral: readonly Pair[], pose: readonly Pair[], near: readonly number[]): number[] {
  return pose.map((p, i) => Math.hypot(p[0] - neutral[i][0], p[1] - neutral[i][1]) / Math.max(near[i], 1e-9));
}

/** `pose` with every anchor's reach shortened to at most `cap`. */
export function capped(neutral: readonly Pair[], pose: readonly Pair[], reach: readonly number[], cap: number): Pair[] {
  return pose.map((p, i) => {
    const s = reach[i] > cap ? cap / reach[i] : 1;
    return s === 1 ? [p[0], p[1]] : [neutral[i][0] + (p[0] - neutral[i][0]) * s, neutral[i][1] + (p[1] - neutral[i][1]) * s];
  });
}

/**
 * `pose` pulled back towards `neutral` just enough not to fold (`folds` counts folded
 * triangles and pixels at some positions); null if it does not fold as it is. `steps`
 * bisections of the cap; the result is on the side seen not to fold.
 */
export async function unfold(neutral: readonly Pair[], pose: readonly Pair[], folds: (p: Pair[]) => Promise<number>, steps = 8): Promise<Unfolded | null> {
  if ((await folds(pose.map((p) => [p[0], p[1]]))) === 0) return null;
  const reach = reaches(neutral, pose, nearestDistances(neutral));
  let lo = 0;
  let hi = Math.max(0, ...reach);
  for (let i = 0; i < steps; i++) {
    const mid = (lo + hi) / 2;
    if ((await folds(capped(neutral, pose, reach, mid))) === 0) lo = mid;
    else hi = mid;
  }
  const pulledBack = reach.map((r, i) => [r, i]).filter(([r]) => r > lo).sort((a, b) => b[0] - a[0]).map(([, i]) => i);
  return { positions: capped(neutral, pose, reach, lo), pulledBack };
}
