// Match a photo (the paper's Figure 3: one face's expression onto another photo's control
// points), to the pixel: the face model's landmarks on both photos give a first guess, and
// each landmark is then found on the other photo by its own patch of skin (normalised
// cross-correlation, sub-pixel), which for the same person is far closer than the model
// (the model sees about half of a move, and wanders by a pixel or two). Where a patch is not
// found (a mouth that opened shows teeth where there were lips), the model's guess stays,
// scaled by what it sees. Pure functions on pixels, unit-tested in match.test.ts.
import type { Pair } from '../editor/document.ts';
import { faceFrame } from './presets.ts';
import { MODEL_SEES, STABLE, expressionDeltas } from './retarget.ts';
import { applyAffine, fitSimilarity, type Affine } from './similarity.ts';

export interface Rgba {
  width: number;
  height: number;
  data: Uint8Array | Uint8ClampedArray;
}

interface Gray {
  width: number;
  height: number;
  v: Float32Array;
}

function gray(p: Rgba): Gray {
  const v = new Float32Array(p.width * p.height);
  for (let i = 0, j = 0; j < v.length; i += 4, j++) v[j] = 0.299 * p.data[i] + 0.587 * p.data[i + 1] + 0.114 * p.data[i + 2];
  return { width: p.width, height: p.height, v };
}

/** Bilinear sample, clamped at the edges. */
function sample(g: Gray, x: number, y: number): number {
  const cx = Math.min(g.width - 1.001, Math.max(0, x));
  const cy = Math.min(g.height - 1.001, Math.max(0, y));
  const x0 = Math.floor(cx), y0 = Math.floor(cy), fx = cx - x0, fy = cy - y0;
  const i = y0 * g.width + x0;
  return (g.v[i] * (1 - fx) + g.v[i + 1] * fx) * (1 - fy) + (g.v[i + g.width] * (1 - fx) + g.v[i + g.width + 1] * fx) * fy;
}

const invert = (m: Affine): Affine => {
  const det = m[0] * m[4] - m[1] * m[3];
  const a = m[4] / det, b = -m[1] / det, d = -m[3] / det, e = m[0] / det;
  return [a, b, -(a * m[2] + b * m[5]), d, e, -(d * m[2] + e * m[5])];
};

/** A patch is found where the correlation is at least this. */
const MIN_SCORE = 0.8;

/**
 * Where the patch of `a` around `at` lies in `b`, searched within `search` px of `guess`
 * (both in a's pixels; `toB` maps a's pixels to b's). Null when no place correlates well,
 * or the best is on the search's edge, or the patch is flat (nothing to find it by).
 */
function findPatch(a: Gray, at: Pair, b: Gray, guess: Pair, toB: Affine, radius: number, search: number): Pair | null {
  const n = 2 * radius + 1;
  const tpl = new Float32Array(n * n);
  let mean = 0;
  for (let y = 0; y < n; y++) for (let x = 0; x < n; x++) mean += tpl[y * n + x] = sample(a, at[0] + x - radius, at[1] + y - radius);
  mean /= n * n;
  let norm = 0;
  for (let i = 0; i < tpl.length; i++) norm += (tpl[i] -= mean) ** 2;
  if (norm < n * n * 4) return null;
  // The patch's structure: along an edge (a brow, the jaw line, a lip's line) its place is
  // not defined, so only the move across it is taken from the patch (the aperture problem).
  let sxx = 0, sxy = 0, syy = 0;
  for (let y = 1; y < n - 1; y++) for (let x = 1; x < n - 1; x++) {
    const gx = tpl[y * n + x + 1] - tpl[y * n + x - 1];
    const gy = tpl[(y + 1) * n + x] - tpl[(y - 1) * n + x];
    sxx += gx * gx;
    sxy += gx * gy;
    syy += gy * gy;
  }
  const tr = sxx + syy;
  const disc = Math.sqrt(Math.max(0, ((sxx - syy) / 2) ** 2 + sxy * sxy));
  const [l1, l2] = [tr / 2 + disc, tr / 2 - disc];
  // The direction across the edge (the larger eigenvalue's eigenvector).
  const across: Pair = Math.abs(sxy) > 1e-9 ? norm2([l1 - syy, sxy]) : sxx >= syy ? [1, 0] : [0, 1];
  const edge = l2 < EDGE_RATIO * l1;
  // b, brought into a's frame around the guess (the window the patch slides in).
  const W = 2 * (radius + search) + 1;
  const win = new Float32Array(W * W);
  const gx = Math.round(guess[0]), gy = Math.round(guess[1]);
  for (let y = 0; y < W; y++) for (let x = 0; x < W; x++) {
    const q = applyAffine(toB, [gx + x - radius - search, gy + y - radius - search]);
    win[y * W + x] = sample(b, q[0], q[1]);
  }
  const S = 2 * search + 1;
  const score = new Float32Array(S * S);
  let best = -2, bx = 0, by = 0;
  for (let oy = 0; oy < S; oy++) for (let ox = 0; ox < S; ox++) {
    let m = 0;
    for (let y = 0; y < n; y++) for (let x = 0; x < n; x++) m += win[(oy + y) * W + ox + x];
    m /= n * n;
    let dot = 0, nn = 0;
    for (let y = 0; y < n; y++) for (let x = 0; x < n; x++) {
      const d = win[(oy + y) * W + ox + x] - m;
      dot += d * tpl[y * n + x];
      nn += d * d;
    }
    const s = nn > 0 ? dot / Math.sqrt(nn * norm) : -1;
    score[oy * S + ox] = s;
    if (s > best) [best, bx, by] = [s, ox, oy];
  }
  if (best < MIN_SCORE || bx === 0 || by === 0 || bx === S - 1 || by === S - 1) return null;
  // Sub-pixel: a parabola through the peak and its neighbours, each way.
  const peak = (l: number, c: number, r: number) => {
    const den = l - 2 * c + r;
    return den < 0 ? Math.max(-0.5, Math.min(0.5, (0.5 * (l - r)) / den)) : 0;
  };
  const dx = peak(score[by * S + bx - 1], best, score[by * S + bx + 1]);
  const dy = peak(score[(by - 1) * S + bx], best, score[(by + 1) * S + bx]);
  const hit: Pair = [gx + bx - search + dx, gy + by - search + dy];
  if (!edge) return hit;
  const k = (hit[0] - guess[0]) * across[0] + (hit[1] - guess[1]) * across[1];
  return [guess[0] + k * across[0], guess[1] + k * across[1]];
}

/**
 * The patch of `a` around `at` followed into `b` (a's frame; `toB` maps there) from `start`,
 * letting it stretch and turn as skin does (Lucas–Kanade, affine, inverse compositional),
 * with its brightness and contrast matched. Null when it does not settle, or settles on
 * something that no longer looks like it.
 */
function followPatch(a: Gray, at: Pair, b: Gray, start: Pair, toB: Affine, radius: number, reach: number): Pair | null {
  const n = 2 * radius + 1;
  const N = n * n;
  const tpl = new Float64Array(N);
  for (let y = 0; y < n; y++) for (let x = 0; x < n; x++) tpl[y * n + x] = sample(a, at[0] + x - radius, at[1] + y - radius);
  let tm = 0;
  for (const v of tpl) tm += v / N;
  let tv = 0;
  for (let i = 0; i < N; i++) tv += (tpl[i] -= tm) ** 2;
  const tsd = Math.sqrt(tv / N);
  if (tsd < 2) return null;
  // Steepest-descent images and the Hessian, once (the template's gradients).
  const sd = new Float64Array(N * 6);
  const H = new Float64Array(36);
  for (let y = 0; y < n; y++) for (let x = 0; x < n; x++) {
    const gx = (sample(a, at[0] + x - radius + 0.5, at[1] + y - radius) - sample(a, at[0] + x - radius - 0.5, at[1] + y - radius));
    const gy = (sample(a, at[0] + x - radius, at[1] + y - radius + 0.5) - sample(a, at[0] + x - radius, at[1] + y - radius - 0.5));
    const u = x - radius, v = y - radius;
    const row = [gx * u, gy * u, gx * v, gy * v, gx, gy];
    const k = (y * n + x) * 6;
    for (let i = 0; i < 6; i++) {
      sd[k + i] = row[i];
      for (let j = 0; j < 6; j++) H[i * 6 + j] += row[i] * row[j];
    }
  }
  // p: x' = (1+p0)u + p2 v + p4 + c, y' = p1 u + (1+p3) v + p5 + c (c: the start).
  const p = [0, 0, 0, 0, start[0], start[1]];
  const warped = new Float64Array(N);
  for (let it = 0; it < 30; it++) {
    let wm = 0;
    for (let y = 0; y < n; y++) for (let x = 0; x < n; x++) {
      const u = x - radius, v = y - radius;
      const q = applyAffine(toB, [(1 + p[0]) * u + p[2] * v + p[4], p[1] * u + (1 + p[3]) * v + p[5]]);
      wm += warped[y * n + x] = sample(b, q[0], q[1]);
    }
    wm /= N;
    let wv = 0;
    for (let i = 0; i < N; i++) wv += (warped[i] - wm) ** 2;
    const gain = wv > 0 ? tsd / Math.sqrt(wv / N) : 1;
    const g = new Float64Array(6);
    for (let i = 0; i < N; i++) {
      const e = (warped[i] - wm) * gain - tpl[i];
      for (let j = 0; j < 6; j++) g[j] += sd[i * 6 + j] * e;
    }
    const dp = solve6(H, g);
    if (!dp) return null;
    // W ← W ∘ W(dp)⁻¹.
    const inv = invert([1 + dp[0], dp[2], dp[4], dp[1], 1 + dp[3], dp[5]]);
    const cur: Affine = [1 + p[0], p[2], p[4], p[1], 1 + p[3], p[5]];
    const m: Affine = [
      cur[0] * inv[0] + cur[1] * inv[3], cur[0] * inv[1] + cur[1] * inv[4], cur[0] * inv[2] + cur[1] * inv[5] + cur[2],
      cur[3] * inv[0] + cur[4] * inv[3], cur[3] * inv[1] + cur[4] * inv[4], cur[3] * inv[2] + cur[4] * inv[5] + cur[5],
    ];
    [p[0], p[2], p[4], p[1], p[3], p[5]] = [m[0] - 1, m[1], m[2], m[3], m[4] - 1, m[5]];
    // A patch that stretches past 60 % (an eyelid opening wide does), or runs away, has lost its place.
    if (Math.abs(p[0]) > 0.9 || Math.abs(p[1]) > 0.9 || Math.abs(p[2]) > 0.9 || Math.abs(p[3]) > 0.9) return null;
    if (Math.hypot(p[4] - start[0], p[5] - start[1]) > reach) return null;
    if (Math.hypot(dp[4], dp[5]) < 0.005) break;
  }
  // Does it still look like itself where it settled?
  let dot = 0, ww = 0, wm = 0;
  for (let y = 0; y < n; y++) for (let x = 0; x < n; x++) {
    const u = x - radius, v = y - radius;
    const q = applyAffine(toB, [(1 + p[0]) * u + p[2] * v + p[4], p[1] * u + (1 + p[3]) * v + p[5]]);
    wm += warped[y * n + x] = sample(b, q[0], q[1]);
  }
  wm /= N;
  for (let i = 0; i < N; i++) {
    dot += (warped[i] - wm) * tpl[i];
    ww += (warped[i] - wm) ** 2;
  }
  return ww > 0 && dot / Math.sqrt(ww * tv) >= FOLLOW_SCORE ? [p[4], p[5]] : null;
}

/** A followed patch is kept when it correlates at least this well where it settled. */
const FOLLOW_SCORE = 0.9;

/** Gaussian elimination with partial pivoting on a 6×6 system; null when singular. */
function solve6(H: Float64Array, g: Float64Array): number[] | null {
  const m = Array.from({ length: 6 }, (_, i) => [...H.subarray(i * 6, i * 6 + 6), g[i]]);
  for (let c = 0; c < 6; c++) {
    let piv = c;
    for (let r = c + 1; r < 6; r++) if (Math.abs(m[r][c]) > Math.abs(m[piv][c])) piv = r;
    if (!(Math.abs(m[piv][c]) > 1e-9)) return null;
    [m[c], m[piv]] = [m[piv], m[c]];
    for (let r = c + 1; r < 6; r++) {
      const f = m[r][c] / m[c][c];
      for (let k = c; k < 7; k++) m[r][k] -= f * m[c][k];
    }
  }
  const x = new Array<number>(6).fill(0);
  for (let r = 5; r >= 0; r--) {
    let v = m[r][6];
    for (let k = r + 1; k < 6; k++) v -= m[r][k] * x[k];
    x[r] = v / m[r][r];
  }
  return x;
}

function norm2([x, y]: Pair): Pair {
  const l = Math.hypot(x, y) || 1;
  return [x / l, y / l];
}

/** A patch whose weaker direction has less than this share of the stronger is an edge. */
const EDGE_RATIO = 0;

export interface MatchResult {
  /** 68 moves in face units of `centres`' frame (what `retargetPose` takes). */
  deltas: Pair[];
  /** Which landmarks were found by their patch (the rest keep the model's guess). */
  found: boolean[];
}

/**
 * The expression of the face on photo `b` (its landmarks `lmB`, from the model) for photo
 * `a`, whose landmarks the model found at `lmA` and whose anchors sit at `centres` (68 points:
 * the landmark anchors' sources, the model's where there is no anchor).
 */
export function matchPhoto(a: Rgba, lmA: Pair[], centres: Pair[], b: Rgba, lmB: Pair[], stills: Pair[] = [], sees: readonly number[] = MODEL_SEES): MatchResult {
  const ga = gray(a);
  const gb = gray(b);
  const iod = faceFrame(new Map(lmA.map((p, i) => [i, p] as [number, Pair]))).iod;
  const radius = Math.max(5, Math.round(0.12 * iod));
  const search = Math.max(4, Math.round(0.25 * iod));
  // b's face laid onto a's by the stable points, and back.
  const bToA = fitSimilarity(lmB, lmA, STABLE);
  const aToB = invert(bToA);
  const found: boolean[] = [];
  const locate = (c: Pair, guess: Pair): Pair | null => {
    const hit = findPatch(ga, c, gb, guess, aToB, radius, search);
    // From the best rigid place, the patch is let stretch as the skin did.
    return (hit && followPatch(ga, c, gb, hit, aToB, radius + 2, search)) || null;
  };
  const q = centres.map((c, i): Pair => {
    // The model's move for this landmark, scaled by what it sees: the guess, and the fallback.
    const seen = applyAffine(bToA, lmB[i]);
    const guess: Pair = [c[0] + (seen[0] - lmA[i][0]) / sees[i], c[1] + (seen[1] - lmA[i][1]) / sees[i]];
    const fine = locate(c, guess);
    found.push(!!fine);
    return fine ?? guess;
  });
  // The head's place, turn and size on b against a: from the points an expression does not
  // move (the nose, the eye corners, and the still points around the face: hair, temples),
  // those found by their patches, less any that disagree with the rest.
  const still = stills.map((c) => locate(c, c));
  const from: Pair[] = [];
  const to: Pair[] = [];
  [27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 39, 42, 45].forEach((i) => found[i] && (from.push(q[i]), to.push(centres[i])));
  still.forEach((p, j) => p && (from.push(p), to.push(stills[j])));
  const head = steadyFit(from, to);
  const aligned = head ? q.map((p) => applyAffine(head, p)) : q;
  return { deltas: expressionDeltas(aligned, centres, null, head ? [] : STABLE), found };
}

/** The similarity taking `from` onto `to`, refitted without the points that disagree with
 * the rest (an eye corner's patch holds a bit of a lid that opened, and follows it); null
 * with fewer than four points. */
function steadyFit(from: Pair[], to: Pair[]): Affine | null {
  let use = from.map((_, i) => i);
  if (use.length < 4) return null;
  let m = fitSimilarity(from, to, use);
  for (let round = 0; round < 3; round++) {
    const res = use.map((i) => {
      const p = applyAffine(m, from[i]);
      return Math.hypot(p[0] - to[i][0], p[1] - to[i][1]);
    });
    const med = [...res].sort((x, y) => x - y)[res.length >> 1];
    const kept = use.filter((_, j) => res[j] <= Math.max(0.3, 2.5 * med));
    if (kept.length < 4 || kept.length === use.length) break;
    use = kept;
    m = fitSimilarity(from, to, use);
  }
  return m;
}
