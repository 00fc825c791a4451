// PNG and JPEG in, PNG out, for the CLI. The browser decodes with its own codecs; Node has
// none, so the CLI uses pngjs (MIT) and jpeg-js (BSD-3-Clause), both pure JavaScript.
import { readFileSync, writeFileSync } from 'node:fs';
import jpeg from 'jpeg-js';
import { PNG } from 'pngjs';
import { CliError } from './errors.js';


const MAX_PIXELS = 64 * 1024 * 1024;

/** Read a PNG or JPEG (by its bytes, not its name) as { width, height, data: RGBA }. */
export function readImage(path) {
  let buf;
  try {
    buf = readFileSync(path);
  } catch (e) {
    throw new CliError('FILE_NOT_FOUND', `cannot read ${path}: ${e.code === 'ENOENT' ? 'no such file' : e.message}`);
  }
  if (buf.length === 0) throw new CliError('BAD_IMAGE', `${path} is empty`);
  const isPng = buf.length > 8 && buf.readUInt32BE(0) === 0x89504e47;
  const isJpeg = buf.length > 3 && buf[0] === 0xff && buf[1] === 0xd8 && buf[2] === 0xff;
  try {
    if (isPng) {
      if (buf.length >= 24) {
        const w = buf.readUInt32BE(16);
        const h = buf.readUInt32BE(20);
        if (w * h > MAX_PIXELS) throw new CliError('BAD_IMAGE', `${path} claims ${w}×${h} pixels; the limit is 64 Mpix`);
      }
      const png = PNG.sync.read(buf);
      return { width: png.width, height: png.height, data: new Uint8Array(png.data.buffer, png.data.byteOffset, png.data.length) };
    }
    if (isJpeg) {
      const img = jpeg.decode(buf, { useTArray: true, formatAsRGBA: true, maxMemoryUsageInMB: 1024 });
      return { width: img.width, height: img.height, data: img.data };
    }
  } catch (e) {
    if (e instanceof CliError) throw e;
    throw new CliError('BAD_IMAGE', `${path} could not be decoded (${String(e.message ?? e).split('\n')[0]})`);
  }
  throw new CliError('BAD_IMAGE', `${path} is neither PNG nor JPEG`);
}

export function writePng(path, width, height, rgba) {
  const png = new PNG({ width, height });
  png.data = Buffer.from(rgba.buffer, rgba.byteOffset, rgba.length);
  writeFileSync(path, PNG.sync.write(png));
}
