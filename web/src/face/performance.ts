// A recorded performance: poses with their times, simplified (a pose that the straight
// in-between of its neighbours reproduces within a tolerance is dropped) and written into
// the document's timeline as linear keyframes after the neutral pose. Pure, unit-tested.
import { MAX_KEYFRAMES } from '../core/limits.ts';
import type { KeyframeDoc, Pair, RecipeDoc } from '../editor/document.ts';

export interface TrackPose {
  /** Seconds since the recording started. */
  t: number;
  positions: Pair[];
}

/** The default tolerance (px): what a linear in-between may be off by for a pose to go. */
export const SIMPLIFY_PX = 0.5;

/** How far pose `j` is from the straight in-between of poses `a` and `b` at its time (the
 * worst anchor, px). */
function offBy(track: TrackPose[], a: number, b: number, j: number): number {
  const [pa, pb, pj] = [track[a], track[b], track[j]];
  const s = pb.t > pa.t ? (pj.t - pa.t) / (pb.t - pa.t) : 0;
  let worst = 0;
  for (let i = 0; i < pj.positions.length; i++) {
    const x = pa.positions[i][0] + s * (pb.positions[i][0] - pa.positions[i][0]);
    const y = pa.positions[i][1] + s * (pb.positions[i][1] - pa.positions[i][1]);
    worst = Math.max(worst, Math.hypot(pj.positions[i][0] - x, pj.positions[i][1] - y));
  }
  return worst;
}

/**
 * The poses to keep (indices into `track`, first and last always): Douglas–Peucker in time,
 * so every dropped pose lies within `tolerance` px (every anchor) of the linear in-between
 * of the kept poses around it.
 */
export function simplifyTrack(track: TrackPose[], tolerance = SIMPLIFY_PX): number[] {
  if (track.length <= 2) return track.map((_, i) => i);
  const keep = new Uint8Array(track.length);
  keep[0] = keep[track.length - 1] = 1;
  const stack: [number, number][] = [[0, track.length - 1]];
  while (stack.length) {
    const [a, b] = stack.pop()!;
    let worst = -1;
    let at = -1;
    for (let j = a + 1; j < b; j++) {
      const e = offBy(track, a, b, j);
      if (e > worst) [worst, at] = [e, j];
    }
    if (at >= 0 && worst > tolerance) {
      keep[at] = 1;
      stack.push([a, at], [at, b]);
    }
  }
  return [...keep.keys()].filter((i) => keep[i]);
}

/**
 * The document with `track` as its animation: the neutral pose, then one linear keyframe per
 * kept pose at its time, played as a loop. When the track needs more poses than a recipe
 * holds, the tolerance doubles until it fits (the tolerance used is returned).
 */
export function performanceDoc(doc: RecipeDoc, track: TrackPose[], name = 'performance'): { doc: RecipeDoc; kept: number; tolerance: number } {
  if (!track.length) throw new Error('nothing was recorded');
  let tolerance = SIMPLIFY_PX;
  let kept = simplifyTrack(track, tolerance);
  while (kept.length > MAX_KEYFRAMES - 1) kept = simplifyTrack(track, (tolerance *= 2));
  const round = (p: Pair): Pair => [Math.round(p[0] * 100) / 100, Math.round(p[1] * 100) / 100];
  const fps = doc.animation?.fps ?? 25;
  // The first pose follows the neutral after one frame; times are rounded to the
  // millisecond from the start (not each step, which would drift).
  const at = (j: number) => Math.round((1 / fps + track[j].t - track[0].t) * 1000) / 1000;
  const frames: KeyframeDoc[] = kept.map((j, n) => ({
    name: `${name} ${(track[j].t - track[0].t).toFixed(2)} s`,
    positions: track[j].positions.map(round),
    duration: Math.max(0.001, Math.round((at(j) - (n === 0 ? 0 : at(kept[n - 1]))) * 1000) / 1000),
    easing: 'linear',
    hold: 0,
  }));
  return {
    doc: {
      ...doc,
      keyframes: [{ ...doc.keyframes[0], name: doc.keyframes[0]?.name ?? 'neutral', positions: undefined, hold: 0 }, ...frames],
      animation: { ...doc.animation, fps, loop: 'loop', loopCount: 0, frames: undefined },
    },
    kept: kept.length,
    tolerance,
  };
}
