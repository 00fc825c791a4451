// Render sessions inside the worker: each holds a photo (full size; a photo past 1024² also
// at half size, for its previews while dragging), the recipe that sets its warp up, and for a morph recipe the
// second photo and the Morph over both (full size only). The app uses session 0;
// each widget has its own. The recipe → warper settings and the scaling are the core's
// (`Recipe.configure`, `Recipe.scaledTo`, `scalePositions`); nothing here restates them.
import { Recipe, scalePositions, Warper } from '../core/index.ts';
import { FacewarpError } from '../errors.ts';
import type { Handlers } from './serve.ts';
import { FULL_PREVIEW_PIXELS, type FrameResult, type MeshInfo, type MorphInfo, type Pose, type RecipeSummary } from './protocol.ts';
import { frameSource, type FrameSource } from './source.js';

export interface SessionPhoto {
  width: number;
  height: number;
  rgba: Uint8Array;
}

interface Session {
  photo: SessionPhoto | null;
  full: Warper | null;
  half: Warper | null;
  /** The recipe in pixels of the full-size photo, and its method and filter overrides. */
  recipe: Recipe | null;
  method: string | null;
  filter: string | null;
  /** Whether the half-size warper holds the recipe (anchors 0.5–1 px apart at full size
   * collide at half size; previews then render at full size). */
  halfOk: boolean;
  /** A morph recipe's second photo, and the frames over both photos once both are here. */
  photo2: SessionPhoto | null;
  morph: FrameSource | null;
}

const sessions = new Map<number, Session>();

export function sessionOf(n: number): Session {
  let s = sessions.get(n);
  if (!s) {
    s = { photo: null, full: null, half: null, recipe: null, method: null, filter: null, halfOk: false, photo2: null, morph: null };
    sessions.set(n, s);
  }
  return s;
}

/** Box-filter halving, for the drag preview of a photo past FULL_PREVIEW_PIXELS. */
function halve(src: Uint8Array, w: number, h: number): { w: number; h: number; data: Uint8Array } {
  const hw = Math.max(1, w >> 1);
  const hh = Math.max(1, h >> 1);
  const out = new Uint8Array(hw * hh * 4);
  for (let y = 0; y < hh; y++) {
    const y0 = Math.min(h - 1, 2 * y);
    const y1 = Math.min(h - 1, 2 * y + 1);
    for (let x = 0; x < hw; x++) {
      const x0 = Math.min(w - 1, 2 * x);
      const x1 = Math.min(w - 1, 2 * x + 1);
      for (let c = 0; c < 4; c++) {
        out[(y * hw + x) * 4 + c] = (src[(y0 * w + x0) * 4 + c] + src[(y0 * w + x1) * 4 + c] + src[(y1 * w + x0) * 4 + c] + src[(y1 * w + x1) * 4 + c] + 2) >> 2;
      }
    }
  }
  return { w: hw, h: hh, data: out };
}

/** Set `w` up from `r` (scaled to `w`'s size when it differs), with the overrides. */
function configure(w: Warper, r: Recipe, method: string | null, filter: string | null): void {
  if (r.width === w.width && r.height === w.height) r.configure(w);
  else {
    const scaled = r.scaledTo(w.width, w.height);
    try {
      scaled.configure(w);
    } finally {
      scaled.free();
    }
  }
  if (method !== null) w.setMethod(method);
  if (filter !== null) w.setFilter(filter);
}

/** The recipe on the half-size warper, if it fits there (see `Session.halfOk`). */
function configureHalf(s: Session): void {
  s.halfOk = false;
  if (!s.half || !s.recipe) return;
  try {
    configure(s.half, s.recipe, s.method, s.filter);
    s.halfOk = true;
  } catch {
    // Full size only, for this recipe.
  }
}

/** The Morph for a morph recipe with both photos here (else none), with the overrides.
 * Throws (and keeps none) if the second photo's anchors do not fit. */
function setUpMorph(s: Session): void {
  s.morph?.free();
  s.morph = null;
  if (!s.recipe?.isMorph || !s.photo || !s.photo2) return;
  const m = frameSource(s.recipe, s.photo.rgba, s.photo2);
  try {
    if (s.method !== null) m.setMethod(s.method);
    if (s.filter !== null) m.setFilter(s.filter);
  } catch (e) {
    m.free();
    throw e;
  }
  s.morph = m;
}

function morphInfoOf(s: Session): MorphInfo | null {
  if (!s.recipe?.isMorph) return null;
  return { ready: s.morph !== null, secondSources: s.morph ? new Float64Array(s.morph.secondSources()) : null };
}

function meshOf(w: Warper): MeshInfo {
  return { allSources: w.allSources(), triangles: w.triangles(), sigmas: w.sigmas() };
}

/** The anchors that move in recipe `r`: any keyframe takes them a quarter pixel or more from
 * their source, in the recipe's own pixels (read before it is scaled to a photo, so the same
 * anchors count as moving whatever size a widget is shown at), with how far each goes at
 * most (which a widget shown small offers first). */
function movingOf(r: Recipe): Pick<RecipeSummary, 'moving' | 'travel'> {
  const src = r.sources();
  const far = new Map<number, number>();
  for (let k = 0; k < r.keyframeCount; k++) {
    const p = r.keyframePositions(k) ?? src;
    for (let i = 0; i < src.length / 2; i++) {
      const d = Math.hypot(p[2 * i] - src[2 * i], p[2 * i + 1] - src[2 * i + 1]);
      if (d >= 0.25) far.set(i, Math.max(d, far.get(i) ?? 0));
    }
  }
  const moving = [...far.keys()].sort((a, b) => a - b);
  return { moving, travel: moving.map((i) => far.get(i)!) };
}

function summaryOf(r: Recipe, moving = movingOf(r)): RecipeSummary {
  return {
    width: r.width, height: r.height, name: r.name ?? null, frameCount: r.frameCount, fps: r.fps,
    loopMode: r.loopMode as RecipeSummary['loopMode'], order: Array.from(r.playbackOrder()),
    times: Array.from(r.frameTimes()), pose: r.positionsAt(1), ...moving, labels: r.labels(),
  };
}

/** Render one pose on `w` (a Warper, or a morph's frames at time `t`) and package the
 * pixels (transferred) with what the render found: in `into` when it is the frame's size
 * (the page's buffer, frame-buffers.ts), else in a new buffer. A band (`band`) is written in
 * place in a whole frame's buffer, unless the render drew every row all the same (an RBF
 * band that folds: its repair needs the whole frame), which is sent whole. */
function frameOf(w: Warper | FrameSource, size: { width: number; height: number }, positions: Float64Array, t: number, preview: boolean, band: [number, number] | null = null, into?: ArrayBuffer): FrameResult {
  const t0 = performance.now();
  const info = w.render(positions, t);
  const renderMs = performance.now() - t0;
  const rows = band && !info.drewWhole ? band : null;
  const bytes = size.width * size.height * 4;
  const fits = into?.byteLength === bytes;
  let pixels: ArrayBuffer;
  if (!rows && !fits) pixels = w.output().buffer as ArrayBuffer;
  else {
    pixels = fits ? into! : new ArrayBuffer(bytes);
    const view = 'view' in w ? w.view() : w.outputView();
    const [lo, hi] = rows ? [rows[0] * size.width * 4, rows[1] * size.width * 4] : [0, bytes];
    new Uint8Array(pixels, lo, hi - lo).set(view.subarray(lo, hi));
  }
  const frame = {
    ...(rows ? { rows } : {}),
    width: size.width,
    height: size.height,
    pixels,
    foldedTriangles: preview ? new Uint32Array(0) : info.foldedTriangles,
    foldPixels: info.foldPixels,
    condition: info.condition,
    illConditioned: info.illConditioned,
    secondPhotoFolds: info.secondPhotoFolds,
    piecewiseTriangles: info.piecewiseTriangles ?? 0,
    preview,
    renderMs,
  };
  info.free();
  return frame;
}

function positionsOf(s: Session, pose: Pose): Float64Array {
  if ('positions' in pose) return pose.positions;
  if (!s.recipe) throw new FacewarpError('NO_RECIPE', 'no recipe loaded');
  return s.recipe.positionsAt(pose.t);
}

/**
 * Run the first frame's code once on a tiny photo, so the engine's functions are compiled
 * (WebAssembly functions compile on their first call) while the worker waits for the real
 * photo, not after it came. Measured in Node: a fresh engine's first 512² sample frame took
 * 27–32 ms (the Warper, the recipe, the render), its next ones 1–2 ms.
 */
export function warmUp(): void {
  const rgba = new Uint8Array(16 * 16 * 4).fill(128);
  const w = new Warper(16, 16, rgba);
  const r = Recipe.parse(JSON.stringify({
    format: 'facewarp-recipe', version: 1, image: { width: 16, height: 16 }, pinning: { corners: true, border: 1 },
    anchors: [{ x: 5, y: 5 }, { x: 10, y: 6 }, { x: 8, y: 10 }],
    keyframes: [{ name: 'neutral' }, { name: 'pose', positions: [[5, 6], [10, 5], [8, 11]], duration: 1 }],
  }));
  try {
    r.configure(w);
    summaryOf(r);
    meshOf(w);
    frameOf(w, w, r.positionsAt(1), 0, false);
  } finally {
    r.free();
    w.free();
  }
}

export const sessionHandlers: Handlers = {
  photo: (req) => {
    const s = sessionOf(req.session);
    s.full?.free();
    s.half?.free();
    const rgba = new Uint8Array(req.rgba);
    s.photo = { width: req.width, height: req.height, rgba };
    s.full = new Warper(req.width, req.height, rgba);
    // Drag previews render at full size up to FULL_PREVIEW_PIXELS; a larger photo previews
    // at half size (a 2048² photo as 1024²) and only it keeps a half-size copy.
    s.half = null;
    if (req.width * req.height > FULL_PREVIEW_PIXELS) {
      const small = halve(rgba, req.width, req.height);
      s.half = new Warper(small.w, small.h, small.data);
    }
    // Anchors placed for another photo are not this one's: the page sends the new recipe.
    if (s.recipe && (s.recipe.width !== req.width || s.recipe.height !== req.height)) {
      s.recipe.free();
      s.recipe = null;
    }
    if (s.recipe) {
      configure(s.full, s.recipe, s.method, s.filter);
      configureHalf(s);
    }
    setUpMorph(s);
    return null;
  },
  photo2: (req) => {
    const s = sessionOf(req.session);
    s.photo2 = req.photo ? { width: req.photo.width, height: req.photo.height, rgba: new Uint8Array(req.photo.rgba) } : null;
    setUpMorph(s);
    return null;
  },
  recipe: (req) => {
    const s = sessionOf(req.session);
    if (!s.full || !s.photo) throw new FacewarpError('NO_PHOTO', 'no photo loaded');
    // Parse in the worker (a widget's page needs no wasm of its own), scaled to the photo.
    let r = Recipe.parse(req.recipe);
    // A photo of another shape than the recipe's: its anchors would not sit on the face.
    try {
      r.checkShape(s.photo.width, s.photo.height);
    } catch (e) {
      r.free();
      throw e;
    }
    const moving = movingOf(r);
    if (r.width !== s.photo.width || r.height !== s.photo.height) {
      const scaled = r.scaledTo(s.photo.width, s.photo.height);
      r.free();
      r = scaled;
    }
    // Set up on the full-size warper first; on error put the last good recipe back.
    try {
      configure(s.full, r, req.method, req.filter ?? null);
    } catch (e) {
      r.free();
      if (s.recipe) configure(s.full, s.recipe, s.method, s.filter);
      throw e;
    }
    const last = { recipe: s.recipe, method: s.method, filter: s.filter };
    s.recipe = r;
    s.method = req.method;
    s.filter = req.filter ?? null;
    try {
      setUpMorph(s);
    } catch (e) {
      // The second photo's anchors do not fit: the last good recipe stays.
      Object.assign(s, last);
      r.free();
      if (s.recipe) configure(s.full, s.recipe, s.method, s.filter);
      setUpMorph(s);
      throw e;
    }
    last.recipe?.free();
    configureHalf(s);
    return { summary: summaryOf(r, moving), mesh: meshOf(s.full), morph: morphInfoOf(s) };
  },
  render: (req) => {
    const s = sessionOf(req.session);
    if (!s.full || !s.photo) throw new FacewarpError('NO_PHOTO', 'no photo loaded');
    const positions = positionsOf(s, req.pose);
    const t = req.pose.t ?? 0;
    if (s.recipe?.isMorph) {
      if (!s.morph) throw new FacewarpError('NO_SECOND_PHOTO', 'this recipe morphs into a second photo, and there is none: add the second photo');
      return frameOf(s.morph, s.full, positions, t, false, null, req.into);
    }
    if (req.preview && s.half && s.halfOk) {
      try {
        return frameOf(s.half, s.half, scalePositions(positions, s.full.width, s.full.height, s.half.width, s.half.height), t, true, null, req.into);
      } catch (e) {
        // A pose that only fails at half size (two destinations within 1 px): full size.
        if (e instanceof WebAssembly.RuntimeError) throw e;
      }
    }
    // One band of the frame, for the local methods (the global ones draw every pixel).
    const band = req.rows && s.full.drawsBands ? req.rows : null;
    s.full.setRows(band ? band[0] : 0, band ? band[1] : s.full.height);
    return frameOf(s.full, s.full, positions, t, req.preview, band, req.into);
  },
  close: (req) => {
    const s = sessions.get(req.session);
    s?.recipe?.free();
    s?.morph?.free();
    s?.full?.free();
    s?.half?.free();
    sessions.delete(req.session);
    return null;
  },
};
