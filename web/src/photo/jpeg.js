// A JPEG's size, from its frame header wherever it is: the segments are walked from the
// start. Shared by the app's photo reader (photo/decode.ts) and the CLI (cli/image-io.js).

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
