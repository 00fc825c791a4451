// Following a face from one camera frame to the next, in the face model's worker: the
// 68-landmark net runs on a crop around where the face was (its box made from the last
// landmarks, the way the detector's box sits around them), and the face detector runs only
// when there is no face yet or the landmarks no longer look like one where they were.
// Frames come as ImageBitmaps (no copy of the whole frame: the crop is drawn at 112 px).
import type { Pair } from '../editor/document.ts';
import { loadDetector } from './detect.ts';

export interface Box {
  x: number;
  y: number;
  width: number;
  height: number;
}

export interface Tracked {
  /** 68 points in the frame's pixels, or null when no face is in view. */
  landmarks: Pair[] | null;
  /** Where the face was looked for (frame pixels). */
  box: Box | null;
  /** Whether the detector ran for this frame (tracking was lost, or had not started). */
  detected: boolean;
  /** Time spent on this frame in the model (ms). */
  ms: number;
}

/** The landmark net's input side (px). */
const NET = 112;
/** The detector's input side on a lost face (px): small faces at a webcam's distance are found. */
const DETECT = 320;

/** Where the detector's box sits around its landmarks' bounding box (measured on the first
 * detection of each face, used for every frame after it): centre offsets and sizes, in
 * units of the landmarks' box. */
interface BoxFit {
  dx: number;
  dy: number;
  sw: number;
  sh: number;
}
/** Typical for face-api's tiny detector (its box reaches above the brows). */
const DEFAULT_FIT: BoxFit = { dx: 0, dy: -0.08, sw: 1.1, sh: 1.15 };

/** How far (in units of the box's width) the landmarks may wander before the crop follows. */
export const BOX_HOLD = 0.03;

/**
 * The crop for the next frame: the box made from this frame's landmarks, or the one used for
 * this frame while that is within `hold` of it (centre and size). The landmark net does not
 * give quite the same points for a face shifted a little in its crop, so a crop that followed
 * every frame's noise would walk, and a still face's landmarks with it (a slow drift no
 * smoothing takes out); held, a still face is read from the same pixels frame after frame.
 */
export function followBox(current: Box, proposed: Box, hold = BOX_HOLD): Box {
  const w = current.width;
  const moved = Math.hypot(proposed.x + proposed.width / 2 - (current.x + w / 2), proposed.y + proposed.height / 2 - (current.y + current.height / 2));
  const resized = Math.max(Math.abs(proposed.width / w - 1), Math.abs(proposed.height / current.height - 1));
  return moved <= hold * w && resized <= hold ? current : proposed;
}

function boundsOf(pts: Pair[]): Box {
  let [x0, y0, x1, y1] = [Infinity, Infinity, -Infinity, -Infinity];
  for (const [x, y] of pts) {
    x0 = Math.min(x0, x);
    y0 = Math.min(y0, y);
    x1 = Math.max(x1, x);
    y1 = Math.max(y1, y);
  }
  return { x: x0, y: y0, width: x1 - x0, height: y1 - y0 };
}

export class FaceTracker {
  private box: Box | null = null;
  private fit: BoxFit = DEFAULT_FIT;
  private last: Box | null = null;
  private canvas: OffscreenCanvas | null = null;
  private big: OffscreenCanvas | null = null;

  constructor(private readonly base: string) {}

  /** Look for the face anew on the next frame. */
  reset(): void {
    this.box = null;
    this.last = null;
  }

  async track(frame: ImageBitmap): Promise<Tracked> {
    const faceapi = await loadDetector(this.base);
    const t0 = performance.now();
    let detected = false;
    if (!this.box) {
      detected = true;
      this.box = await this.detect(faceapi, frame);
      if (!this.box) return { landmarks: null, box: null, detected, ms: performance.now() - t0 };
    }
    const box = this.box;
    const landmarks = await this.landmarks(faceapi, frame, box);
    const lb = boundsOf(landmarks);
    if (detected) {
      // How this detector's box sits around these landmarks.
      this.fit = {
        dx: (box.x + box.width / 2 - (lb.x + lb.width / 2)) / lb.width,
        dy: (box.y + box.height / 2 - (lb.y + lb.height / 2)) / lb.height,
        sw: box.width / lb.width,
        sh: box.height / lb.height,
      };
    }
    // Lost: the landmarks' box jumped in size, or slid most of the way out of the crop, or
    // the frame's edge cut most of the face away.
    const prev = this.last ?? lb;
    const grew = (lb.width * lb.height) / Math.max(1, prev.width * prev.height);
    const cx = lb.x + lb.width / 2 - (box.x + box.width / 2);
    const cy = lb.y + lb.height / 2 - (box.y + box.height / 2);
    const lost = !(grew > 0.55 && grew < 1.8) || Math.abs(cx) > 0.35 * box.width || Math.abs(cy) > 0.35 * box.height || lb.width < 12
      || lb.x + lb.width < 0 || lb.y + lb.height < 0 || lb.x > frame.width || lb.y > frame.height;
    if (lost) {
      this.reset();
      return { landmarks: null, box, detected, ms: performance.now() - t0 };
    }
    this.last = lb;
    // The next frame's box, from these landmarks.
    const f = this.fit;
    const w = lb.width * f.sw;
    const h = lb.height * f.sh;
    this.box = followBox(box, { x: lb.x + lb.width / 2 + f.dx * lb.width - w / 2, y: lb.y + lb.height / 2 + f.dy * lb.height - h / 2, width: w, height: h });
    return { landmarks, box, detected, ms: performance.now() - t0 };
  }

  /** The largest face in the frame (its box in frame pixels), or null. */
  private async detect(faceapi: Awaited<ReturnType<typeof loadDetector>>, frame: ImageBitmap): Promise<Box | null> {
    const s = Math.min(1, DETECT / Math.max(frame.width, frame.height));
    const w = Math.max(1, Math.round(frame.width * s));
    const h = Math.max(1, Math.round(frame.height * s));
    this.big ??= new OffscreenCanvas(w, h);
    if (this.big.width !== w || this.big.height !== h) [this.big.width, this.big.height] = [w, h];
    const ctx = this.big.getContext('2d', { willReadFrequently: true })!;
    ctx.drawImage(frame, 0, 0, w, h);
    const t = toTensor(faceapi, ctx.getImageData(0, 0, w, h), w, h);
    try {
      type Input = Parameters<typeof faceapi.nets.tinyFaceDetector.locateFaces>[0];
      const found = await faceapi.nets.tinyFaceDetector.locateFaces(t as unknown as Input, new faceapi.TinyFaceDetectorOptions({ inputSize: DETECT, scoreThreshold: 0.4 }));
      if (!found.length) return null;
      const b = found.reduce((a, c) => (c.box.width * c.box.height > a.box.width * a.box.height ? c : a)).box;
      return { x: b.x / s, y: b.y / s, width: b.width / s, height: b.height / s };
    } finally {
      t.dispose();
    }
  }

  /** 68 landmarks in frame pixels, from the square crop around `box` drawn at 112 px. */
  private async landmarks(faceapi: Awaited<ReturnType<typeof loadDetector>>, frame: ImageBitmap, box: Box): Promise<Pair[]> {
    const side = Math.max(box.width, box.height);
    const sx = box.x + box.width / 2 - side / 2;
    const sy = box.y + box.height / 2 - side / 2;
    this.canvas ??= new OffscreenCanvas(NET, NET);
    const ctx = this.canvas.getContext('2d', { willReadFrequently: true })!;
    // Outside the frame the crop is black, as the detector's padding is.
    ctx.fillStyle = '#000';
    ctx.fillRect(0, 0, NET, NET);
    ctx.drawImage(frame, sx, sy, side, side, 0, 0, NET, NET);
    const t = toTensor(faceapi, ctx.getImageData(0, 0, NET, NET), NET, NET);
    try {
      type Input = Parameters<typeof faceapi.nets.faceLandmark68Net.detectLandmarks>[0];
      const lm = (await faceapi.nets.faceLandmark68Net.detectLandmarks(t as unknown as Input)) as { positions: { x: number; y: number }[] };
      const k = side / NET;
      return lm.positions.map((p) => [sx + p.x * k, sy + p.y * k] as Pair);
    } finally {
      t.dispose();
    }
  }
}

function toTensor(faceapi: Awaited<ReturnType<typeof loadDetector>>, img: ImageData, w: number, h: number): { dispose(): void } {
  const rgb = new Uint8Array(w * h * 3);
  const d = img.data;
  for (let i = 0, j = 0; i < d.length; i += 4, j += 3) {
    rgb[j] = d[i];
    rgb[j + 1] = d[i + 1];
    rgb[j + 2] = d[i + 2];
  }
  const tf = faceapi.tf as unknown as { tensor3d(v: Uint8Array, shape: [number, number, number], dtype: 'int32'): { dispose(): void } };
  return tf.tensor3d(rgb, [h, w, 3], 'int32');
}
