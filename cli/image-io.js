// PNG and JPEG in, PNG out, for the CLI. The browser decodes with its own codecs; Node has
// none, so the CLI uses pngjs (MIT) and jpeg-js (BSD-3-Clause), both pure JavaScript.
// A photo's size is read from its header and checked against the core's limits before
// anything is decoded; every file is written beside its target and renamed into place, so a
// failure (a full disk) never leaves a broken file where a good one was.
import { closeSync, openSync, renameSync, rmSync, writeSync } from 'node:fs';
import jpeg from 'jpeg-js';
import { PNG } from 'pngjs';
import { CliError } from './errors.js';
import { jpegOrientation, orientUpright, walkJpeg } from '../web/src/photo/jpeg.js';
import { LIMITS, readBounded } from './input.js';

/** A JPEG's size from its frame header, the whole file in hand. */
function jpegSizeIn(buf) {
  const r = walkJpeg(buf);
  return r && 'width' in r ? r : null;
}

/** The core's limits (wasm-core/src/image.rs). */
const MAX_SIDE = 8192;
const MAX_PIXELS = 64 * 1024 * 1024;

/** Formats the command line recognises but does not read (the app does, with the browser's codecs). */
function otherFormat(buf) {
  const ascii = (a, b) => buf.subarray(a, b).toString('latin1');
  if (buf.length >= 12 && ascii(0, 4) === 'RIFF' && ascii(8, 12) === 'WEBP') return 'a WebP image';
  if (buf.length >= 6 && /^GIF8[79]a$/.test(ascii(0, 6))) return 'a GIF';
  if (buf.length >= 2 && ascii(0, 2) === 'BM') return 'a BMP image';
  if (buf.length >= 12 && ascii(4, 8) === 'ftyp') return /^(avif|avis)/.test(ascii(8, 12)) ? 'an AVIF image' : /^(heic|heix|mif1|msf1)/.test(ascii(8, 12)) ? 'a HEIC image' : null;
  return null;
}

/** Read a PNG or JPEG (by its bytes, not its name) as { width, height, data: RGBA }, upright:
 * a JPEG's EXIF orientation is applied, as the app's browser applies it. */
export function readImage(path) {
  const buf = readBounded(path, 'photo', LIMITS.photo);
  if (buf.length === 0) throw new CliError('BAD_IMAGE', `${path} is empty`);
  const isPng = buf.length > 8 && buf.readUInt32BE(0) === 0x89504e47;
  const isJpeg = buf.length > 3 && buf[0] === 0xff && buf[1] === 0xd8 && buf[2] === 0xff;
  const other = !isPng && !isJpeg ? otherFormat(buf) : null;
  if (other) throw new CliError('UNSUPPORTED_FORMAT', `${path} is ${other}: the command line reads PNG and JPEG (the app reads it); convert it first`);
  if (!isPng && !isJpeg) throw new CliError('BAD_IMAGE', `${path} is neither PNG nor JPEG`);
  const size = isPng ? (buf.length >= 24 ? { width: buf.readUInt32BE(16), height: buf.readUInt32BE(20) } : null) : jpegSizeIn(buf);
  if (!size) throw new CliError('BAD_IMAGE', `${path} does not say how big it is (its ${isPng ? 'PNG' : 'JPEG'} header is damaged or missing)`);
  if (size.width > MAX_SIDE || size.height > MAX_SIDE || size.width * size.height > MAX_PIXELS) {
    throw new CliError('BAD_IMAGE', `${path} claims ${size.width}×${size.height} pixels; the limit is ${MAX_SIDE} px a side and 64 Mpix (checked before decoding)`);
  }
  try {
    if (isPng) {
      const png = PNG.sync.read(buf);
      return { width: png.width, height: png.height, data: new Uint8Array(png.data.buffer, png.data.byteOffset, png.data.length) };
    }
    const img = jpeg.decode(buf, { useTArray: true, formatAsRGBA: true, maxResolutionInMP: MAX_PIXELS / 1e6 + 1, maxMemoryUsageInMB: 1024 });
    return orientUpright({ width: img.width, height: img.height, data: img.data }, jpegOrientation(buf));
  } catch {
    // The decoders' own words name their internals; the person needs to know what to do.
    throw new CliError('BAD_IMAGE', `${path} could not be decoded: the ${isPng ? 'PNG' : 'JPEG'} is damaged or truncated`);
  }
}

/**
 * Write `bytes` to `path` whole or not at all: into `path.partial`, then renamed.
 * @param {string} path
 * @param {(write: (bytes: Uint8Array) => void) => void} produce calls `write` with each part
 */
export function writeAtomic(path, produce) {
  const partial = `${path}.partial`;
  let fd;
  try {
    fd = openSync(partial, 'w');
  } catch (e) {
    throw new CliError('WRITE_FAILED', `cannot write ${path}: ${e.code === 'ENOENT' ? 'no such folder' : e.code === 'EACCES' ? 'permission denied' : e.message}`);
  }
  try {
    produce((bytes) => {
      let at = 0;
      while (at < bytes.length) at += writeSync(fd, bytes, at, bytes.length - at);
    });
    closeSync(fd);
    fd = undefined;
    renameSync(partial, path);
  } catch (e) {
    if (fd !== undefined) try { closeSync(fd); } catch { /* already closed */ }
    rmSync(partial, { force: true });
    if (e instanceof CliError) throw e;
    throw new CliError('WRITE_FAILED', `cannot write ${path}: ${e.code === 'ENOSPC' ? 'the disk is full' : e.message}`);
  }
}

export function writePng(path, width, height, rgba) {
  const png = new PNG({ width, height });
  png.data = Buffer.from(rgba.buffer, rgba.byteOffset, rgba.length);
  const bytes = PNG.sync.write(png);
  writeAtomic(path, (write) => write(bytes));
}
