// A JPEG's size, from its frame header wherever it is (the segments are walked from the
// start), shared by the app's photo reader (photo/decode.ts) and the CLI (cli/image-io.js);
// and, for the CLI (the browser applies it itself), its EXIF orientation and the pixels
// turned upright by it.

/**
 * Walk the segments from absolute offset `at`, in `bytes`, which hold the file from
 * absolute offset `base`. Returns the size at the first frame header; `{ more: offset }`
 * when the walk needs the file's bytes from `offset` on; null when the file gives no size
 * (the scan or the end comes before a frame header, or the bytes are not JPEG segments).
 * @param {Uint8Array} bytes
 * @param {number} [at]
 * @param {number} [base]
 * @returns {{ width: number, height: number } | { more: number } | null}
 */
export function walkJpeg(bytes, at = 2, base = 0) {
  for (;;) {
    const i = at - base;
    if (i < 0 || i + 4 > bytes.length) return { more: at };
    if (bytes[i] !== 0xff) return null;
    const marker = bytes[i + 1];
    if (marker === 0xff) { at += 1; continue; } // a fill byte
    if (marker === 0xd8 || (marker >= 0xd0 && marker <= 0xd7) || marker === 0x01) { at += 2; continue; }
    if (marker === 0xda || marker === 0xd9) return null; // a frame header comes before the scan
    const sof = marker >= 0xc0 && marker <= 0xcf && marker !== 0xc4 && marker !== 0xc8 && marker !== 0xcc;
    if (sof) {
      if (i + 9 > bytes.length) return { more: at };
      return { width: (bytes[i + 7] << 8) | bytes[i + 8], height: (bytes[i + 5] << 8) | bytes[i + 6] };
    }
    const len = (bytes[i + 2] << 8) | bytes[i + 3];
    if (len < 2) return null;
    at += 2 + len;
  }
}

/**
 * The EXIF orientation (1–8) a JPEG states in its APP1 segment, 1 when it states none.
 * Only the segments before the scan are read.
 * @param {Uint8Array} bytes
 * @returns {number}
 */
export function jpegOrientation(bytes) {
  let at = 2;
  while (at + 4 <= bytes.length && bytes[at] === 0xff) {
    const marker = bytes[at + 1];
    if (marker === 0xff) { at += 1; continue; }
    if (marker === 0xda || marker === 0xd9) break;
    const len = (bytes[at + 2] << 8) | bytes[at + 3];
    if (len < 2) break;
    const s = at + 4;
    // APP1 "Exif\0\0", then a TIFF header (II or MM), IFD0's entries.
    if (marker === 0xe1 && len >= 16 && bytes[s] === 0x45 && bytes[s + 1] === 0x78 && bytes[s + 2] === 0x69 && bytes[s + 3] === 0x66 && bytes[s + 4] === 0 && bytes[s + 5] === 0) {
      const t = s + 6;
      const end = Math.min(bytes.length, at + 2 + len);
      const little = bytes[t] === 0x49 && bytes[t + 1] === 0x49;
      if (!little && !(bytes[t] === 0x4d && bytes[t + 1] === 0x4d)) return 1;
      const u16 = (o) => (o + 2 <= end ? (little ? bytes[o] | (bytes[o + 1] << 8) : (bytes[o] << 8) | bytes[o + 1]) : -1);
      const u32 = (o) => (o + 4 <= end ? (little ? (bytes[o] | (bytes[o + 1] << 8) | (bytes[o + 2] << 16)) + bytes[o + 3] * 2 ** 24 : bytes[o] * 2 ** 24 + ((bytes[o + 1] << 16) | (bytes[o + 2] << 8) | bytes[o + 3])) : -1);
      const ifd = t + u32(t + 4);
      const n = u16(ifd);
      for (let k = 0; k < n && n > 0; k++) {
        const e = ifd + 2 + 12 * k;
        if (u16(e) === 0x0112) {
          const v = u16(e + 8);
          return v >= 1 && v <= 8 ? v : 1;
        }
      }
      return 1;
    }
    at += 2 + len;
  }
  return 1;
}

/**
 * RGBA pixels stored under EXIF orientation `o`, turned upright (as browsers show them).
 * @param {{ width: number, height: number, data: Uint8Array }} img
 * @param {number} o
 * @returns {{ width: number, height: number, data: Uint8Array }}
 */
export function orientUpright(img, o) {
  if (o <= 1 || o > 8) return img;
  const { width: w, height: h, data } = img;
  const swap = o >= 5;
  const [W, H] = swap ? [h, w] : [w, h];
  const out = new Uint8Array(W * H * 4);
  // Where upright pixel (x, y) is stored.
  const from = [
    null, null,
    (x, y) => [w - 1 - x, y],
    (x, y) => [w - 1 - x, h - 1 - y],
    (x, y) => [x, h - 1 - y],
    (x, y) => [y, x],
    (x, y) => [y, h - 1 - x],
    (x, y) => [w - 1 - y, h - 1 - x],
    (x, y) => [w - 1 - y, x],
  ][o];
  for (let y = 0; y < H; y++) {
    for (let x = 0; x < W; x++) {
      const [sx, sy] = from(x, y);
      const i = (sy * w + sx) * 4;
      out.set(data.subarray(i, i + 4), (y * W + x) * 4);
    }
  }
  return { width: W, height: H, data: out };
}
