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

/** Every face found in `image`, largest first. */
export async function detectFaces(image: HTMLCanvasElement, base?: string): Promise<DetectedFace[]> {
  const faceapi = await loadDetector(base);
  // 416 px input: the detector's default; small faces in group photos need the larger 608.
  const size = Math.max(image.width, image.height) > 900 ? 608 : 416;
  const options = new faceapi.TinyFaceDetectorOptions({ inputSize: size, scoreThreshold: 0.35 });
  const found = await faceapi.detectAllFaces(image, options).withFaceLandmarks();
  return found
    .map((f) => ({
      box: { x: f.detection.box.x, y: f.detection.box.y, width: f.detection.box.width, height: f.detection.box.height },
      score: f.detection.score,
      landmarks: f.landmarks.positions.map((p) => [p.x, p.y] as Pair),
    }))
    .sort((a, b) => b.box.width * b.box.height - a.box.width * a.box.height);
}
