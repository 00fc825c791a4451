// Hit testing in screen space, so handles are equally easy to grab at any zoom.
import type { ScreenPoint } from '../render/view.ts';

export const HANDLE_RADIUS = 9;
export const RING_TOLERANCE = 5;

export type Hit =
  | { kind: 'anchor'; id: number }
  | { kind: 'ring'; id: number }
  | { kind: 'none' };

/**
 * The nearest anchor handle within HANDLE_RADIUS of `p`, else a sigma ring within
 * RING_TOLERANCE of its circle (only for anchors in `ringsFor`), else nothing.
 * `points` and `radii` are in screen px.
 */
export function hitTest(p: ScreenPoint, points: readonly ScreenPoint[], radii: readonly number[] = [], ringsFor: ReadonlySet<number> = new Set()): Hit {
  let best = -1;
  let bestD = HANDLE_RADIUS;
  points.forEach((q, i) => {
    const d = Math.hypot(q.x - p.x, q.y - p.y);
    if (d <= bestD) {
      bestD = d;
      best = i;
    }
  });
  if (best >= 0) return { kind: 'anchor', id: best };
  let ring = -1;
  let ringD = RING_TOLERANCE;
  for (const i of ringsFor) {
    const q = points[i];
    const r = radii[i];
    if (!q || !(r > 0)) continue;
    const d = Math.abs(Math.hypot(q.x - p.x, q.y - p.y) - r);
    if (d <= ringD) {
      ringD = d;
      ring = i;
    }
  }
  return ring >= 0 ? { kind: 'ring', id: ring } : { kind: 'none' };
}

/** Anchors whose screen position lies inside the rectangle spanned by `a` and `b`. */
export function inBox(a: ScreenPoint, b: ScreenPoint, points: readonly ScreenPoint[]): number[] {
  const [x0, x1] = [Math.min(a.x, b.x), Math.max(a.x, b.x)];
  const [y0, y1] = [Math.min(a.y, b.y), Math.max(a.y, b.y)];
  const out: number[] = [];
  points.forEach((q, i) => {
    if (q.x >= x0 && q.x <= x1 && q.y >= y0 && q.y <= y1) out.push(i);
  });
  return out;
}

/**
 * The anchor an arrow key goes to from anchor `from`: the nearest one in direction
 * (dx, dy), within 45° of it first (sideways distance counts double), any ahead of it
 * otherwise; null when none lies that way.
 */
export function nextInDirection(points: readonly (readonly [number, number])[], from: number, dx: number, dy: number): number | null {
  const o = points[from];
  if (!o) return null;
  let best: number | null = null;
  let bestScore = Infinity;
  let bestInCone = false;
  points.forEach((q, i) => {
    if (i === from) return;
    const vx = q[0] - o[0], vy = q[1] - o[1];
    const along = vx * dx + vy * dy;
    if (along <= 0) return;
    const across = Math.abs(vx * dy - vy * dx);
    const inCone = across <= along;
    const score = along * along + 4 * across * across;
    if ((inCone && !bestInCone) || (inCone === bestInCone && score < bestScore)) {
      best = i;
      bestScore = score;
      bestInCone = inCone;
    }
  });
  return best;
}
