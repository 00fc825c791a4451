// Face and 68-landmark detection, on the device: @vladmandic/face-api's tiny face detector
// and 68-point landmark net on the tfjs wasm backend. The model code is a separate chunk,
// loaded only when someone asks for it; weights and wasm binaries are served from this
// origin (public/face/, copied from node_modules by scripts/copy-models.mjs).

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

/** Where the model files are served: `face/` beside the page. */
export function modelBase(): string {
  return new URL('face/', document.baseURI).href;
}

/** Load (once) the model code, the wasm backend and both nets. */
export function loadDetector(base = modelBase()): Promise<FaceApi> {
  loading ??= (async () => {
    const faceapi = await import('@vladmandic/face-api');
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

/** Keep the best of overlapping detections (the same face seen from two tiles). */
function suppress(faces: DetectedFace[]): DetectedFace[] {
  const out: DetectedFace[] = [];
  for (const f of [...faces].sort((a, b) => b.score - a.score)) if (out.every((g) => iou(f.box, g.box) < 0.3)) out.push(f);
  return out;
}

/** Tiles for small faces (group photos): 512 px squares, overlapping by a quarter. */
const TILE = 512;
const STEP = 384;

/**
 * Every face found in `image`, largest first. The whole photo is searched first; when that
 * finds nothing, or only small faces, in a photo wider than one tile, it is searched again
 * in overlapping tiles, enlarged, so faces of 30–120 px in a group photo are found too.
 */
export async function detectFaces(image: HTMLCanvasElement, onProgress?: (text: string) => void, base?: string): Promise<DetectedFace[]> {
  const faceapi = await loadDetector(base);
  const whole = await faceapi.detectAllFaces(image, new faceapi.TinyFaceDetectorOptions({ inputSize: 416, scoreThreshold: 0.35 })).withFaceLandmarks();
  let faces = whole.map((f) => fromDetection(f));
  const big = faces.some((f) => f.box.width > 0.15 * Math.min(image.width, image.height));
  if (!big && Math.max(image.width, image.height) > TILE * 1.2) {
    const xs: number[] = [];
    const ys: number[] = [];
    for (let x = 0; ; x += STEP) { xs.push(Math.min(x, Math.max(0, image.width - TILE))); if (x + TILE >= image.width) break; }
    for (let y = 0; ; y += STEP) { ys.push(Math.min(y, Math.max(0, image.height - TILE))); if (y + TILE >= image.height) break; }
    const tile = document.createElement('canvas');
    let done = 0;
    const total = xs.length * ys.length;
    const tileOptions = new faceapi.TinyFaceDetectorOptions({ inputSize: 608, scoreThreshold: 0.35 });
    for (const y of ys) for (const x of xs) {
      onProgress?.(`Looking for small faces: part ${++done} of ${total}…`);
      tile.width = Math.min(TILE, image.width - x);
      tile.height = Math.min(TILE, image.height - y);
      tile.getContext('2d')!.drawImage(image, x, y, tile.width, tile.height, 0, 0, tile.width, tile.height);
      const found = await faceapi.detectAllFaces(tile, tileOptions).withFaceLandmarks();
      for (const f of found) {
        const b = f.detection.box;
        // A face cut by an inner tile edge is seen whole from the neighbouring tile.
        const cut = (b.x < 2 && x > 0) || (b.y < 2 && y > 0) || (b.x + b.width > tile.width - 2 && x + tile.width < image.width) || (b.y + b.height > tile.height - 2 && y + tile.height < image.height);
        // A face filling most of a tile would have been found in the whole photo: in a
        // tile, such boxes are texture (captions, clothing), not faces.
        const huge = b.width > 0.5 * TILE || b.height > 0.5 * TILE;
        if (!cut && !huge) faces.push(fromDetection(f, x, y));
      }
    }
    faces = suppress(faces);
  }
  return faces.sort((a, b) => b.box.width * b.box.height - a.box.width * a.box.height);
}
