// Anchors keep their distance: a moved anchor stops just outside the core's minimum distance
// (core/limits.ts) from every other anchor of its view and from the frame's pins, at the
// smallest size the project is drawn at, so a drag over or onto another anchor (or into a
// pinned corner) never makes a frame or an export the engine must refuse
// (ANCHORS_TOO_CLOSE): the anchor slides round the other one instead.
import { MIN_ANCHOR_SPACING } from '../core/limits.ts';
import type { Pair } from './document.ts';

/** A little more than the core's minimum, so no rounding brings two anchors under it. */
export const ANCHOR_GAP = MIN_ANCHOR_SPACING * 1.02;

/** The smallest long side the app draws a project at: its smallest export size (the Export
 * size menu in index.html; a test checks they agree). Kept only 0.51 px apart on a 1024²
 * photo, two anchors were 0.26 px apart in its 512 px GIF, and that export failed. */
export const SMALLEST_EXPORT_SIDE = 256;

/** The gap kept between anchors on a `width`×`height` photo: `ANCHOR_GAP` at the smallest
 * size it is drawn at (2.04 px on a 1024² photo, 0.51 on one of 256 px or less). */
export function anchorGap(width: number, height: number): number {
  return ANCHOR_GAP * Math.max(1, Math.max(width, height) / SMALLEST_EXPORT_SIDE);
}

/**
 * `moves` (anchor → new position, already on the `width`×`height` photo) with each moved
 * anchor at the nearest point to where it was taken that is `gap` or more from every
 * other anchor (`positions`: the view's positions before the move; moved anchors count where
 * they go) and pin. One boxed in tighter than that stays where it was taken (the engine then
 * says why it cannot draw it).
 */
export function keepApart(moves: Map<number, Pair>, positions: readonly Pair[], pins: readonly Pair[], width: number, height: number, gap = anchorGap(width, height)): Map<number, Pair> {
  const out = new Map(moves);
  if (!moves.size) return out;
  // Every anchor (where it goes) and pin in a grid of cells as wide as `nearestClear` looks,
  // so a move of many anchors among many (a box selection of thousands) stays linear.
  const cell = NEAR * gap;
  const grid = new Map<string, { id: number; p: Pair }[]>();
  const key = (p: Pair, dx = 0, dy = 0) => `${Math.floor(p[0] / cell) + dx},${Math.floor(p[1] / cell) + dy}`;
  const put = (id: number, p: Pair) => {
    const k = key(p);
    const list = grid.get(k);
    if (list) list.push({ id, p });
    else grid.set(k, [{ id, p }]);
  };
  pins.forEach((p) => put(-1, p));
  positions.forEach((p, i) => put(i, out.get(i) ?? p));
  for (const [id, target] of moves) {
    const others: Pair[] = [];
    for (let dy = -1; dy <= 1; dy++) for (let dx = -1; dx <= 1; dx++) for (const o of grid.get(key(target, dx, dy)) ?? []) if (o.id !== id) others.push(o.p);
    const p = nearestClear(target, others, width, height, gap);
    if (p !== target) {
      // Where it goes now, for the anchors moved after it.
      const list = grid.get(key(target))!;
      list.splice(list.findIndex((o) => o.id === id), 1);
      put(id, p);
    }
    out.set(id, p);
  }
  return out;
}

/** How far round a point `nearestClear` looks, in gaps. */
const NEAR = 4;

/**
 * The point nearest `t` on the photo whose distance to every point of `others` is at least
 * `r`: `t` itself, or on the circle round one of them (straight out from it), or
 * where two such circles cross (the nearest point outside a union of discs is one of these).
 */
function nearestClear(t: Pair, others: readonly Pair[], width: number, height: number, r: number): Pair {
  const near = others.filter((q) => dist(q, t) < NEAR * r);
  const clear = (p: Pair) => near.every((q) => dist(q, p) >= r * (1 - 1e-9));
  if (clear(t)) return t;
  const onPhoto = (p: Pair): Pair => [Math.min(width - 1, Math.max(0, p[0])), Math.min(height - 1, Math.max(0, p[1]))];
  const candidates: Pair[] = [];
  for (const q of near) {
    let [ux, uy] = [t[0] - q[0], t[1] - q[1]];
    let d = Math.hypot(ux, uy);
    if (d < 1e-9) {
      // Exactly on it: out towards the photo's centre.
      [ux, uy] = [(width - 1) / 2 - q[0], (height - 1) / 2 - q[1]];
      d = Math.hypot(ux, uy) || 1;
      if (ux === 0 && uy === 0) ux = 1;
    }
    candidates.push(onPhoto([q[0] + (ux / d) * r, q[1] + (uy / d) * r]));
    // Round the circle a quarter either way, for a point pushed against the photo's edge.
    candidates.push(onPhoto([q[0] - (uy / d) * r, q[1] + (ux / d) * r]), onPhoto([q[0] + (uy / d) * r, q[1] - (ux / d) * r]));
  }
  for (let a = 0; a < near.length; a++) {
    for (let b = a + 1; b < near.length; b++) {
      const [p, q] = [near[a], near[b]];
      const d = dist(p, q);
      if (d >= 2 * r || d < 1e-9) continue;
      const h = Math.sqrt(r * r - (d / 2) * (d / 2));
      const [mx, my] = [(p[0] + q[0]) / 2, (p[1] + q[1]) / 2];
      const [nx, ny] = [-(q[1] - p[1]) / d, (q[0] - p[0]) / d];
      candidates.push(onPhoto([mx + nx * h, my + ny * h]), onPhoto([mx - nx * h, my - ny * h]));
    }
  }
  let best: Pair | null = null;
  for (const c of candidates) if (clear(c) && (!best || dist(c, t) < dist(best, t))) best = c;
  return best ?? t;
}

function dist(a: Pair, b: Pair): number {
  return Math.hypot(a[0] - b[0], a[1] - b[1]);
}
