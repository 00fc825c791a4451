// Pixel helpers the export sinks share.

/** Whether every pixel is fully opaque. */
export function opaque(rgba: Uint8Array): boolean {
  for (let i = 3; i < rgba.length; i += 4) if (rgba[i] !== 255) return false;
  return true;
}

/** GIF and video carry no (partial) alpha: a transparent photo is composited onto white
 * there. PNG frames and sprite sheets keep the alpha as it is. Frames of an opaque photo
 * are opaque (the warp only blends its pixels), so sinks decide once, from the photo. */
export function onWhite(rgba: Uint8Array): Uint8Array {
  const out = new Uint8Array(rgba.length);
  for (let i = 0; i < rgba.length; i += 4) {
    const a = rgba[i + 3];
    const w = (255 - a) * 255;
    out[i] = ((rgba[i] * a + w + 127) / 255) | 0;
    out[i + 1] = ((rgba[i + 1] * a + w + 127) / 255) | 0;
    out[i + 2] = ((rgba[i + 2] * a + w + 127) / 255) | 0;
    out[i + 3] = 255;
  }
  return out;
}

/** A PNG of an RGBA buffer, by the browser's encoder. */
export async function pngOf(rgba: Uint8Array, w: number, h: number): Promise<Uint8Array> {
  const c = new OffscreenCanvas(w, h);
  c.getContext('2d')!.putImageData(new ImageData(new Uint8ClampedArray(rgba), w, h), 0, 0);
  return new Uint8Array(await (await c.convertToBlob({ type: 'image/png' })).arrayBuffer());
}

/** A video frame's even part: H.264 and VP9 encoders take even sides only (H.264 in
 * Chromium refused 511×384), so a frame of an odd side loses its last column or row. */
export function evenPart(width: number, height: number): { width: number; height: number } {
  return { width: width - (width % 2), height: height - (height % 2) };
}
