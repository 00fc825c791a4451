// A rough size of a GIF export, shown before it is made: a full first frame, then only
// the area the anchors move (the encoder writes changed rectangles).
import { positionsOf, type RecipeDoc } from '../editor/document.ts';

export interface GifEstimate {
  width: number;
  height: number;
  frames: number;
  bytes: number;
}

/**
 * `longSide`: the export's long side (≤ the photo's); `frames`: frames in one playback
 * cycle; `dither`: ordered dithering costs a little more per pixel.
 */
export function estimateGif(doc: RecipeDoc, photo: { width: number; height: number }, longSide: number, frames: number, dither: 'none' | 'ordered'): GifEstimate {
  const k = longSide / Math.max(photo.width, photo.height);
  const width = Math.round(photo.width * k);
  const height = Math.round(photo.height * k);
  let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
  doc.keyframes.forEach((_, kf) => positionsOf(doc, kf).forEach(([x, y], i) => {
    const a = doc.anchors[i];
    if (Math.abs(x - a.x) + Math.abs(y - a.y) < 0.01) return;
    for (const [px, py] of [[x, y], [a.x, a.y]]) {
      x0 = Math.min(x0, px); y0 = Math.min(y0, py); x1 = Math.max(x1, px); y1 = Math.max(y1, py);
    }
  }));
  const moving = Number.isFinite(x0) ? Math.min(1, ((x1 - x0) * 1.4 * (y1 - y0) * 1.4) / (photo.width * photo.height)) : 0;
  const bytesPerPx = dither === 'ordered' ? 0.8 : 0.7;
  return { width, height, frames, bytes: width * height * bytesPerPx * (1 + moving * (frames - 1)) };
}

/** "512×512, 41 frames, about 1.2 MB". */
export function estimateText(e: GifEstimate): string {
  return `${e.width}×${e.height}, ${e.frames} frames, about ${e.bytes > 1e6 ? `${(e.bytes / 1e6).toFixed(1)} MB` : `${Math.round(e.bytes / 1e3)} KB`}`;
}
