// Face and 68-landmark detection, on the device: @vladmandic/face-api's tiny face detector
// and 68-point landmark net on the tfjs wasm backend. This runs in a worker of its own
// (detect.worker.ts), so the page never waits on it; its input is RGBA pixels made into a
// tensor (no canvas). Weights and wasm binaries are served from this origin (public/face/,
// copied from node_modules by scripts/copy-models.mjs).

import type { Pair } from '../editor/document.ts';

export interface DetectedFace {
  /** Bounding box in image pixels. */
  box: { x: number; y: number; width: number; height: number };
  /** Detector confidence, 0–1. */
  score: number;
  /** 68 points in iBUG 300-W order, image pixels. */
  landmarks: Pair[];
}

type FaceApi = typeof import('@vladmandic/face-api');
interface TfExtras {
  setWasmPaths(prefix: string): void;
  setBackend(name: string): Promise<boolean>;
  ready(): Promise<void>;
  getBackend(): string;
}

let loading: Promise<FaceApi> | null = null;

/** Pixels to look in. */
export interface Pixels {
  width: number;
  height: number;
  data: Uint8ClampedArray | Uint8Array;
}

/** Load (once) the model code, the wasm backend and both nets, from `base` (a URL). */
export function loadDetector(base: string): Promise<FaceApi> {
  loading ??= (async () => {
    const faceapi = await import('@vladmandic/face-api');
    // A worker has no DOM: face-api is told it runs where canvases are OffscreenCanvases
    // (its inputs here are tensors, so it never draws).
    const env = faceapi.env as unknown as { setEnv(e: Record<string, unknown>): void };
    if (typeof document === 'undefined') {
      env.setEnv({
        Canvas: OffscreenCanvas, CanvasRenderingContext2D: OffscreenCanvasRenderingContext2D, Image: class {}, ImageData, Video: class {},
        createCanvasElement: () => new OffscreenCanvas(1, 1), createImageElement: () => ({}), createVideoElement: () => ({}),
        fetch: (url: string, init?: RequestInit) => fetch(url, init),
        readFile: () => Promise.reject(new Error('the face model reads its weights by fetch only')),
      });
    }
    const tf = faceapi.tf as unknown as TfExtras;
    tf.setWasmPaths(base);
    if (!(await tf.setBackend('wasm'))) throw new Error('the WebAssembly backend for the face model could not start');
    await tf.ready();
    await faceapi.nets.tinyFaceDetector.loadFromUri(base);
    await faceapi.nets.faceLandmark68Net.loadFromUri(base);
    return faceapi;
  })();
  // A failed load can be retried (e.g. after a network hiccup on the local server).
  loading.catch(() => {
    loading = null;
  });
  return loading;
}

function fromDetection(f: { detection: { box: { x: number; y: number; width: number; height: number }; score: number }; landmarks: { positions: { x: number; y: number }[] } }, dx = 0, dy = 0): DetectedFace {
  const b = f.detection.box;
  return {
    box: { x: b.x + dx, y: b.y + dy, width: b.width, height: b.height },
    score: f.detection.score,
    landmarks: f.landmarks.positions.map((p) => [p.x + dx, p.y + dy] as Pair),
  };
}

function iou(a: DetectedFace['box'], b: DetectedFace['box']): number {
  const w = Math.min(a.x + a.width, b.x + b.width) - Math.max(a.x, b.x);
  const h = Math.min(a.y + a.height, b.y + b.height) - Math.max(a.y, b.y);
  if (w <= 0 || h <= 0) return 0;
  const i = w * h;
  return i / (a.width * a.height + b.width * b.height - i);
}

/**
 * Whether `face`'s 68 landmarks look like a face's fit: they spread over at least half its
 * box each way. Where the detector boxed something that is not a whole face, the landmark
 * net's fit collapses: on a photo cut through the middle of a face, a 40 px box on the eye
 * got its 68 points within a quarter of it, and Find face put every anchor on the eye
 * (faces found in the fixtures spread over 0.66–0.89 of their boxes).
 */
export function plausible(face: DetectedFace): boolean {
  const span = (k: 0 | 1) => {
    const v = face.landmarks.map((p) => p[k]);
    return Math.max(...v) - Math.min(...v);
  };
  return span(0) >= 0.5 * face.box.width && span(1) >= 0.5 * face.box.height;
}

/** Keep the best of overlapping detections (the same face seen from two tiles). */
function suppress(faces: DetectedFace[]): DetectedFace[] {
  const out: DetectedFace[] = [];
  for (const f of [...faces].sort((a, b) => b.score - a.score)) if (out.every((g) => iou(f.box, g.box) < 0.3)) out.push(f);
  return out;
}

/** Tiles for small faces (group photos): 512 px squares, overlapping by a quarter. */
const TILE = 512;
const STEP = 384;

/** A way the photo is looked at again when nothing is found at first. */
export type Retry = 'margin' | 'mirror' | 'left' | 'right';

/**
 * Every face found in `image`, largest first. The whole photo is searched first; when that
 * finds nothing, or only small faces, in a photo wider than one tile, it is searched again
 * in overlapping tiles, enlarged, so faces of 30–120 px in a group photo are found too. A
 * face whose box crosses the photo's edge is found again inside a margin; with none found,
 * the photo is looked at again (`Retry`): with a margin, mirrored past its edges, turned.
 */

export async function detectFaces(image: Pixels, base: string, onProgress?: (done: number, total: number) => void, onRetry?: (r: Retry) => void): Promise<DetectedFace[]> {
  const faceapi = await loadDetector(base);
  // RGB, no alpha: the nets take 3 channels.
  const { width: w, height: h } = image;
  const rgb = new Uint8Array(w * h * 3);
  for (let i = 0, j = 0; i < image.data.length; i += 4, j += 3) {
    rgb[j] = image.data[i];
    rgb[j + 1] = image.data[i + 1];
    rgb[j + 2] = image.data[i + 2];
  }
  const found = await search(faceapi, rgb, w, h, onProgress);
  if (found.length) return found.some((f) => crosses(f, w, h)) ? lookAgainInside(faceapi, rgb, w, h, found) : found;
  // A face that fills the frame (its chin or hair cut by the edges) is not seen by the
  // detector: with a margin around it, it is.
  onRetry?.('margin');
  const m = Math.round(0.3 * Math.max(w, h));
  const padded = pad(rgb, w, h, m);
  const inMargin = await search(faceapi, padded, w + 2 * m, h + 2 * m);
  if (inMargin.length) return inMargin.map((f) => moved(f, (x, y) => [x - m, y - m]));
  // A face the photo's edge cuts through (a selfie cut at the nose): the photo mirrored
  // past its edges gives the detector a whole face, and the landmark net a face to fit
  // (the landmarks that land outside the photo are left out when anchors are placed).
  onRetry?.('mirror');
  const mirrored = await search(faceapi, pad(rgb, w, h, m, 'mirror'), w + 2 * m, h + 2 * m);
  if (mirrored.length) return mirrored.map((f) => moved(f, (x, y) => [x - m, y - m]));
  // A photo lying on its side (a phone's, without its orientation): a quarter turn each way.
  for (const turn of ['left', 'right'] as const) {
    onRetry?.(turn);
    const turned = rotate(rgb, w, h, turn);
    const faces = await search(faceapi, turned, h, w);
    // Back from the turned photo (h wide, w high) to this one.
    if (faces.length) return faces.map((f) => moved(f, turn === 'right' ? (x, y) => [y, h - 1 - x] : (x, y) => [w - 1 - y, x]));
  }
  return [];
}

/** Whether `face`'s box reaches past the edges of a `w`×`h` photo. */
const crosses = (face: DetectedFace, w: number, h: number) => face.box.x < 0 || face.box.y < 0 || face.box.x + face.box.width > w || face.box.y + face.box.height > h;

/**
 * `found` with each face whose box crosses the photo's edge found again in the photo with a
 * margin around it, so that its box lies inside. The landmark net reads the part of a box
 * inside the photo as if it were the whole box: on a selfie cut through the eyes, every
 * landmark came out a third of the face too high (its eyes above the photo, where the margin
 * puts them 2 px from where they are).
 */
async function lookAgainInside(faceapi: FaceApi, rgb: Uint8Array, w: number, h: number, found: DetectedFace[]): Promise<DetectedFace[]> {
  const over = found.filter((f) => crosses(f, w, h)).map((f) => Math.max(-f.box.x, -f.box.y, f.box.x + f.box.width - w, f.box.y + f.box.height - h) + 0.25 * Math.max(f.box.width, f.box.height));
  const m = Math.ceil(Math.max(...over));
  const again = (await search(faceapi, pad(rgb, w, h, m), w + 2 * m, h + 2 * m)).map((f) => moved(f, (x, y) => [x - m, y - m]));
  return found.map((f) => (crosses(f, w, h) ? again.filter((g) => iou(f.box, g.box) > 0.3).sort((a, b) => iou(f.box, b.box) - iou(f.box, a.box))[0] ?? f : f));
}

/** `rgb` with a border of `m` px: in the photo's mean colour, or the photo mirrored at its
 * edges (past one photo's width or height, its edge pixels repeat). */
function pad(rgb: Uint8Array, w: number, h: number, m: number, fill: 'mean' | 'mirror' = 'mean'): Uint8Array {
  const W = w + 2 * m;
  const out = new Uint8Array(W * (h + 2 * m) * 3);
  if (fill === 'mirror') {
    // Reflected about the edge pixels' outer sides: -1 → 0, w → w − 1 (clamped inside).
    const reflect = (v: number, n: number) => Math.min(n - 1, Math.max(0, v < 0 ? -v - 1 : v >= n ? 2 * n - v - 1 : v));
    for (let y = 0; y < h + 2 * m; y++) {
      const sy = reflect(y - m, h);
      for (let x = 0; x < W; x++) {
        const a = (sy * w + reflect(x - m, w)) * 3;
        out.set(rgb.subarray(a, a + 3), (y * W + x) * 3);
      }
    }
    return out;
  }
  const mean = [0, 1, 2].map((c) => {
    let s = 0;
    for (let i = c; i < rgb.length; i += 3 * 97) s += rgb[i];
    return Math.round(s / Math.max(1, Math.ceil(rgb.length / (3 * 97))));
  });
  for (let i = 0; i < out.length; i += 3) out.set(mean, i);
  for (let y = 0; y < h; y++) out.set(rgb.subarray(y * w * 3, (y + 1) * w * 3), ((y + m) * W + m) * 3);
  return out;
}

/** `rgb` turned a quarter: 'right' is clockwise (the result is h wide, w high). */
function rotate(rgb: Uint8Array, w: number, h: number, turn: 'left' | 'right'): Uint8Array {
  const out = new Uint8Array(rgb.length);
  for (let y = 0; y < h; y++) for (let x = 0; x < w; x++) {
    // Clockwise: (x, y) goes to (h − 1 − y, x); counter-clockwise: to (y, w − 1 − x).
    const [nx, ny] = turn === 'right' ? [h - 1 - y, x] : [y, w - 1 - x];
    const a = (y * w + x) * 3;
    const b = (ny * h + nx) * 3;
    out[b] = rgb[a];
    out[b + 1] = rgb[a + 1];
    out[b + 2] = rgb[a + 2];
  }
  return out;
}

/** A face with every point mapped by `f` (its box re-made around the mapped corners). */
function moved(face: DetectedFace, f: (x: number, y: number) => [number, number]): DetectedFace {
  const b = face.box;
  const corners = [f(b.x, b.y), f(b.x + b.width, b.y + b.height)];
  const xs = corners.map((c) => c[0]);
  const ys = corners.map((c) => c[1]);
  return {
    ...face,
    box: { x: Math.min(...xs), y: Math.min(...ys), width: Math.abs(xs[1] - xs[0]), height: Math.abs(ys[1] - ys[0]) },
    landmarks: face.landmarks.map(([x, y]) => f(x, y)),
  };
}

/** The whole photo, then (for small faces) in overlapping tiles, enlarged. */
async function search(faceapi: FaceApi, rgb: Uint8Array, width: number, height: number, onProgress?: (done: number, total: number) => void): Promise<DetectedFace[]> {
  const image = { width, height };
  const tf = faceapi.tf as unknown as {
    tensor3d(values: Uint8Array, shape: [number, number, number], dtype: 'int32'): { slice(begin: number[], size: number[]): unknown; dispose(): void };
  };
  const all = tf.tensor3d(rgb, [height, width, 3], 'int32');
  type Input = Parameters<typeof faceapi.detectAllFaces>[0];
  try {
    onProgress?.(0, 1);
    const whole = await faceapi.detectAllFaces(all as unknown as Input, new faceapi.TinyFaceDetectorOptions({ inputSize: 416, scoreThreshold: 0.35 })).withFaceLandmarks();
    let faces = whole.map((f) => fromDetection(f)).filter(plausible);
    const big = faces.some((f) => f.box.width > 0.15 * Math.min(image.width, image.height));
    if (!big && Math.max(image.width, image.height) > TILE * 1.2) {
      const xs: number[] = [];
      const ys: number[] = [];
      for (let x = 0; ; x += STEP) { xs.push(Math.min(x, Math.max(0, image.width - TILE))); if (x + TILE >= image.width) break; }
      for (let y = 0; ; y += STEP) { ys.push(Math.min(y, Math.max(0, image.height - TILE))); if (y + TILE >= image.height) break; }
      let done = 0;
      const total = xs.length * ys.length;
      const tileOptions = new faceapi.TinyFaceDetectorOptions({ inputSize: 608, scoreThreshold: 0.35 });
      for (const y of ys) for (const x of xs) {
        onProgress?.(++done, total);
        const tw = Math.min(TILE, image.width - x);
        const th = Math.min(TILE, image.height - y);
        const tile = all.slice([y, x, 0], [th, tw, 3]) as { dispose(): void };
        const found = await faceapi.detectAllFaces(tile as unknown as Input, tileOptions).withFaceLandmarks();
        tile.dispose();
        for (const f of found) {
          const b = f.detection.box;
          // A face cut by an inner tile edge is seen whole from the neighbouring tile.
          const cut = (b.x < 2 && x > 0) || (b.y < 2 && y > 0) || (b.x + b.width > tw - 2 && x + tw < image.width) || (b.y + b.height > th - 2 && y + th < image.height);
          // A face filling most of a tile would have been found in the whole photo: in a
          // tile, such boxes are texture (captions, clothing), not faces.
          const huge = b.width > 0.5 * TILE || b.height > 0.5 * TILE;
          const face = fromDetection(f, x, y);
          if (!cut && !huge && plausible(face)) faces.push(face);
        }
      }
      faces = suppress(faces);
    }
    return faces.sort((a, b) => b.box.width * b.box.height - a.box.width * a.box.height);
  } finally {
    all.dispose();
  }
}
