// Getting a photo in: recognise the format by its bytes, read its size from the header
// (refusing absurd sizes before decoding), decode with the browser's codecs honouring EXIF
// orientation, and downscale to the working size.
import { FacewarpError } from '../errors.ts';
import { walkJpeg } from './jpeg.js';

export interface Rgba {
  width: number;
  height: number;
  data: Uint8ClampedArray<ArrayBuffer>;
}

export type Format = 'png' | 'jpeg' | 'gif' | 'webp' | 'avif' | 'heic' | 'bmp' | 'svg' | 'unknown';

/** Refused before decoding: more pixels than this, or a side longer than MAX_DECODE_SIDE. */
export const MAX_DECODE_PIXELS = 100_000_000;
export const MAX_DECODE_SIDE = 30_000;
export const DEFAULT_WORKING_SIZE = 1024;
export const MAX_WORKING_SIZE = 2048;

const ascii = (b: Uint8Array, at: number, n: number) => String.fromCharCode(...b.subarray(at, at + n));

export function sniff(b: Uint8Array): Format {
  if (b.length >= 8 && b[0] === 0x89 && ascii(b, 1, 3) === 'PNG') return 'png';
  if (b.length >= 3 && b[0] === 0xff && b[1] === 0xd8 && b[2] === 0xff) return 'jpeg';
  if (b.length >= 6 && (ascii(b, 0, 6) === 'GIF87a' || ascii(b, 0, 6) === 'GIF89a')) return 'gif';
  if (b.length >= 12 && ascii(b, 0, 4) === 'RIFF' && ascii(b, 8, 4) === 'WEBP') return 'webp';
  if (b.length >= 12 && ascii(b, 4, 4) === 'ftyp') {
    const brand = ascii(b, 8, 4);
    if (brand === 'avif' || brand === 'avis') return 'avif';
    if (['heic', 'heix', 'hevc', 'heim', 'heis', 'mif1', 'msf1'].includes(brand)) return 'heic';
  }
  if (b.length >= 2 && b[0] === 0x42 && b[1] === 0x4d) return 'bmp';
  const head = new TextDecoder().decode(b.subarray(0, 512)).trimStart().toLowerCase();
  if (head.startsWith('<svg') || (head.startsWith('<?xml') && head.includes('<svg'))) return 'svg';
  return 'unknown';
}

/** Width and height from the header, where the format makes that cheap; null otherwise. */
export function headerSize(b: Uint8Array, format: Format): { width: number; height: number } | null {
  const dv = new DataView(b.buffer, b.byteOffset, b.byteLength);
  try {
    switch (format) {
      case 'png':
        return { width: dv.getUint32(16), height: dv.getUint32(20) };
      case 'gif':
        return { width: dv.getUint16(6, true), height: dv.getUint16(8, true) };
      case 'bmp':
        return { width: Math.abs(dv.getInt32(18, true)), height: Math.abs(dv.getInt32(22, true)) };
      case 'webp': {
        const chunk = ascii(b, 12, 4);
        if (chunk === 'VP8X') return { width: 1 + (b[24] | (b[25] << 8) | (b[26] << 16)), height: 1 + (b[27] | (b[28] << 8) | (b[29] << 16)) };
        if (chunk === 'VP8L') {
          const v = dv.getUint32(21, true);
          return { width: 1 + (v & 0x3fff), height: 1 + ((v >> 14) & 0x3fff) };
        }
        if (chunk === 'VP8 ') return { width: dv.getUint16(26, true) & 0x3fff, height: dv.getUint16(28, true) & 0x3fff };
        return null;
      }
      case 'jpeg': {
        // Within these bytes only (the file's head): readSize walks further.
        const r = walkJpeg(b);
        return r && 'width' in r ? r : null;
      }
      default:
        return null;
    }
  } catch {
    return null;
  }
}

/** Bytes `at`…`at + n` of a file (fewer at its end). */
async function bytesAt(file: Blob, at: number, n: number): Promise<Uint8Array> {
  return new Uint8Array(await file.slice(at, at + n).arrayBuffer());
}

/** A JPEG's size from its frame header wherever it is in the file: the head first, then
 * a window at a time from where the walk stopped. */
async function jpegSize(file: Blob, head: Uint8Array): Promise<{ width: number; height: number } | null> {
  const WINDOW = 256 * 1024;
  let r = walkJpeg(head);
  while (r && 'more' in r) {
    const at = r.more;
    if (at >= file.size) return null;
    r = walkJpeg(await bytesAt(file, at, WINDOW), at, at);
    // A window too short to go on (the file's last bytes): no size.
    if (r && 'more' in r && r.more === at) return null;
  }
  return r;
}

/** AVIF / HEIC: the largest `ispe` (image spatial extent) in the `meta` box, wherever the
 * box is in the file (top-level boxes are walked; `meta` is read, up to 4 MB). */
async function isoSize(file: Blob): Promise<{ width: number; height: number } | null> {
  let at = 0;
  for (let boxes = 0; at + 8 <= file.size && boxes < 10_000; boxes++) {
    const h = await bytesAt(file, at, 16);
    const dv = new DataView(h.buffer, h.byteOffset, h.byteLength);
    let size = dv.getUint32(0);
    const type = ascii(h, 4, 4);
    let header = 8;
    if (size === 1) {
      if (h.length < 16) return null;
      size = Number(dv.getBigUint64(8));
      header = 16;
    } else if (size === 0) size = file.size - at;
    if (size < header) return null;
    if (type === 'meta') {
      if (size > 4 * 1024 * 1024) return null;
      return ispeIn(await bytesAt(file, at + header + 4, size - header - 4));
    }
    at += size;
  }
  return null;
}

/** The largest `ispe` inside a box's children (`iprp` → `ipco` → `ispe`). */
function ispeIn(b: Uint8Array): { width: number; height: number } | null {
  const dv = new DataView(b.buffer, b.byteOffset, b.byteLength);
  let best: { width: number; height: number } | null = null;
  const walk = (from: number, to: number, depth: number) => {
    let i = from;
    while (i + 8 <= to && depth < 8) {
      const size = dv.getUint32(i);
      const type = ascii(b, i + 4, 4);
      if (size < 8 || i + size > to) return;
      if (type === 'iprp' || type === 'ipco') walk(i + 8, i + size, depth + 1);
      if (type === 'ispe' && size >= 20) {
        const s = { width: dv.getUint32(i + 12), height: dv.getUint32(i + 16) };
        if (!best || s.width * s.height > best.width * best.height) best = s;
      }
      i += size;
    }
  };
  walk(0, b.length, 0);
  return best;
}

/**
 * The photo's size, read from its header before anything is decoded: from the first bytes
 * where the format puts it there (PNG, GIF, BMP, WebP), by walking a JPEG's segments or an
 * AVIF's boxes wherever they put it. Null when the file does not say.
 */
export async function readSize(file: Blob, head: Uint8Array, format: Format): Promise<{ width: number; height: number } | null> {
  const quick = headerSize(head, format);
  if (quick) return quick;
  if (format === 'jpeg') return jpegSize(file, head);
  if (format === 'avif' || format === 'heic') return isoSize(file);
  return null;
}

export interface LoadedPhoto extends Rgba {
  name: string;
  format: Format;
  /** Size before downscaling (after EXIF orientation). */
  originalWidth: number;
  originalHeight: number;
  /** An animated GIF, WebP or PNG: only its first frame is used. */
  animated?: boolean;
  /** Some pixels are not fully opaque (kept as they are; composited only where a format has no alpha). */
  transparent?: boolean;
}

/** Whether the file holds more than one frame (GIF: a second image block; WebP: the VP8X
 * animation flag; PNG: an `acTL` chunk before the image data). */
export function isAnimated(b: Uint8Array, format: Format): boolean {
  try {
    if (format === 'webp') return ascii(b, 12, 4) === 'VP8X' && (b[20] & 0x02) !== 0;
    if (format === 'png') {
      let i = 8;
      const dv = new DataView(b.buffer, b.byteOffset, b.byteLength);
      while (i + 8 <= b.length) {
        const len = dv.getUint32(i);
        const type = ascii(b, i + 4, 4);
        if (type === 'acTL') return true;
        if (type === 'IDAT' || type === 'IEND') return false;
        i += 12 + len;
      }
      return false;
    }
    if (format === 'gif') {
      let i = 13;
      if (b[10] & 0x80) i += 3 * (1 << ((b[10] & 7) + 1));
      let images = 0;
      const skipBlocks = () => {
        while (i < b.length && b[i] !== 0) i += b[i] + 1;
        i++;
      };
      while (i < b.length) {
        const t = b[i];
        if (t === 0x3b) break;
        if (t === 0x21) {
          i += 2;
          skipBlocks();
        } else if (t === 0x2c) {
          if (++images > 1) return true;
          const packed = b[i + 9];
          i += 10;
          if (packed & 0x80) i += 3 * (1 << ((packed & 7) + 1));
          i++; // LZW minimum code size
          skipBlocks();
        } else break;
      }
      return false;
    }
  } catch {
    return false;
  }
  return false;
}

/** The size `loadPhoto` decodes a photo of `size` to: its long side at most `workingSize`
 * px (16 to MAX_WORKING_SIZE), its shape kept. */
export function fittedSize(size: { width: number; height: number }, workingSize: number): { width: number; height: number } {
  const ws = Math.max(16, Math.min(MAX_WORKING_SIZE, workingSize));
  const k = Math.min(1, ws / Math.max(size.width, size.height));
  return { width: Math.max(1, Math.round(size.width * k)), height: Math.max(1, Math.round(size.height * k)) };
}

/** What `loadPhoto` reads of a file's start (its format and size come from it). */
export const HEAD_BYTES = 256 * 1024;

/** A file's first `HEAD_BYTES`. */
export async function readHead(file: Blob): Promise<Uint8Array> {
  return new Uint8Array(await file.slice(0, HEAD_BYTES).arrayBuffer());
}

/** Decode `file` to RGBA with its long side at most `workingSize` px. `head`: the file's
 * first `HEAD_BYTES` when the caller has read them already (`readHead`). */
export async function loadPhoto(file: Blob, name: string, workingSize = DEFAULT_WORKING_SIZE, head?: Uint8Array): Promise<LoadedPhoto> {
  if (file.size === 0) throw new FacewarpError('EMPTY_FILE', `"${name}" is empty.`);
  head ??= await readHead(file);
  const format = sniff(head);
  if (format === 'svg') throw new FacewarpError('UNSUPPORTED_FORMAT', `"${name}" is an SVG drawing; facewarp needs a photo (JPEG, PNG, WebP, AVIF or GIF).`);
  if (format === 'unknown') throw new FacewarpError('NOT_AN_IMAGE', `"${name}" is not an image this app can read (JPEG, PNG, WebP, AVIF, GIF or BMP).`);
  const size = await readSize(file, head, format);
  // A file that does not say how big it is would be decoded blind (and may be huge).
  if (!size) throw new FacewarpError('DECODE_FAILED', `"${name}" could not be read: its ${format.toUpperCase()} header does not give the image's size (the file is damaged or truncated).`);
  if (size.width * size.height > MAX_DECODE_PIXELS || size.width > MAX_DECODE_SIDE || size.height > MAX_DECODE_SIDE) {
    throw new FacewarpError('IMAGE_TOO_LARGE', `"${name}" claims ${size.width}×${size.height} pixels; the limit is ${MAX_DECODE_PIXELS / 1e6} megapixels and ${MAX_DECODE_SIDE} px a side.`);
  }
  const blob = file.type ? file : new Blob([file], { type: `image/${format}` });
  // Animation is detected on the whole file for GIF (frames follow each other), else the head.
  const animated = isAnimated(format === 'gif' && file.size <= 64 * 1024 * 1024 ? new Uint8Array(await file.arrayBuffer()) : head, format);
  const ws = Math.max(16, Math.min(MAX_WORKING_SIZE, workingSize));
  // Big photos (e.g. 48 Mpix) are decoded straight to twice the working size where the
  // header gives the size, so the full-resolution pixels never sit in memory at once.
  // Only the width is given: the browser keeps the aspect ratio after EXIF orientation.
  const big = size && size.width * size.height > 16_000_000 && Math.max(size.width, size.height) > 2 * ws ? size : null;
  let bitmap: ImageBitmap;
  try {
    const opts: ImageBitmapOptions = { imageOrientation: 'from-image', colorSpaceConversion: 'default', premultiplyAlpha: 'none' };
    if (big) Object.assign(opts, { resizeWidth: Math.max(1, Math.round((big.width * 2 * ws) / Math.max(big.width, big.height))), resizeQuality: 'high' });
    bitmap = await createImageBitmap(blob, opts);
  } catch {
    const why = format === 'heic' ? 'this browser cannot decode HEIC photos; convert it to JPEG first' : 'the file is damaged or truncated';
    throw new FacewarpError('DECODE_FAILED', `"${name}" could not be decoded: ${why}.`);
  }
  // The size before downscaling: the header's for a big photo (turned if EXIF turned it).
  const turned = big !== null && bitmap.width > bitmap.height !== big.width > big.height;
  const [ow, oh] = !big ? [bitmap.width, bitmap.height] : turned ? [big.height, big.width] : [big.width, big.height];
  const { width, height } = fittedSize({ width: ow, height: oh }, ws);
  try {
    if (bitmap.width !== width || bitmap.height !== height) {
      const scaled = await createImageBitmap(bitmap, { resizeWidth: width, resizeHeight: height, resizeQuality: 'high', premultiplyAlpha: 'none' });
      bitmap.close();
      bitmap = scaled;
    }
    const canvas = new OffscreenCanvas(width, height);
    const ctx = canvas.getContext('2d', { willReadFrequently: true });
    if (!ctx) throw new FacewarpError('DECODE_FAILED', 'this browser cannot read pixels from a canvas');
    // Transparency is kept: the warp moves alpha with the colour, PNG output keeps it, and
    // GIF and video (no alpha) composite onto white when they are written.
    ctx.drawImage(bitmap, 0, 0, width, height);
    const data = ctx.getImageData(0, 0, width, height).data;
    let transparent = false;
    for (let i = 3; i < data.length; i += 4) if (data[i] !== 255) { transparent = true; break; }
    return { width, height, data, name, format, originalWidth: ow, originalHeight: oh, animated, transparent };
  } finally {
    bitmap.close();
  }
}
