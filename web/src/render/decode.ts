// Photo bytes → RGBA pixels, in the browser's own decoder.

export interface Rgba {
  width: number;
  height: number;
  data: Uint8ClampedArray;
}

/** Decode an image URL (same origin) into RGBA at its natural size. */
export async function decodeUrl(url: string): Promise<Rgba> {
  const res = await fetch(url);
  if (!res.ok) throw new Error(`could not load the photo ${url} (HTTP ${res.status})`);
  const bitmap = await createImageBitmap(await res.blob(), { imageOrientation: 'from-image' });
  try {
    const canvas = new OffscreenCanvas(bitmap.width, bitmap.height);
    const ctx = canvas.getContext('2d', { willReadFrequently: true });
    if (!ctx) throw new Error('this browser cannot read pixels from a canvas');
    ctx.drawImage(bitmap, 0, 0);
    const img = ctx.getImageData(0, 0, bitmap.width, bitmap.height);
    return { width: img.width, height: img.height, data: img.data };
  } finally {
    bitmap.close();
  }
}
