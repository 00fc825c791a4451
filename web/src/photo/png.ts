// A photo as a lossless PNG, made once per photo (autosave, the embed download) and kept
// on it.

export interface PngSource {
  width: number;
  height: number;
  data: Uint8ClampedArray<ArrayBuffer>;
  png?: Promise<Blob>;
}

export function pngOf(p: PngSource): Promise<Blob> {
  p.png ??= (async () => {
    const c = new OffscreenCanvas(p.width, p.height);
    c.getContext('2d')!.putImageData(new ImageData(p.data, p.width, p.height), 0, 0);
    return c.convertToBlob({ type: 'image/png' });
  })();
  return p.png;
}
