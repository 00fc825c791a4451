// What the CLI reads, checked as the app checks it: regular files only (a device or a pipe
// that never ends is refused before a byte is read; `-` reads stdin, bounded), sizes
// limited before reading, text with or without a byte-order mark (UTF-8, UTF-16), photos
// named by a recipe found inside the recipe's folder only, and messages that never carry a
// terminal's control characters.
import { closeSync, constants, fstatSync, openSync, readSync, realpathSync } from 'node:fs';
import { dirname, isAbsolute, relative, resolve, sep } from 'node:path';
import { decodeText as decodeBytes } from '../web/src/text.js';
import { CliError } from './errors.js';

/** Limits before reading: a recipe as in the app, anchor files, photos (their pixels are
 * checked from the header afterwards). */
export const LIMITS = { recipe: 10 * 1024 * 1024, anchors: 4 * 1024 * 1024, photo: 512 * 1024 * 1024 };

const MB = (n) => `${(n / 1024 / 1024).toFixed(n < 1024 * 1024 ? 2 : 1)} MB`;

/**
 * The bytes of `path` (`-`: stdin), at most `limit` of them.
 * @param {string} path
 * @param {string} what what the file is, for messages ("recipe", "photo", "--from file")
 * @param {number} limit
 * @returns {Buffer}
 */
export function readBounded(path, what, limit) {
  if (path === '-') return readStdin(what, limit);
  let fd;
  try {
    // Non-blocking: opening a pipe nobody writes to would otherwise wait forever.
    fd = openSync(path, constants.O_RDONLY | constants.O_NONBLOCK);
  } catch (e) {
    const why = e.code === 'ENOENT' ? 'no such file' : e.code === 'EACCES' ? 'permission denied' : e.code === 'EISDIR' ? 'it is a folder' : e.message;
    throw new CliError('FILE_NOT_FOUND', `cannot read the ${what} ${path}: ${why}`);
  }
  try {
    const st = fstatSync(fd);
    if (st.isDirectory()) throw new CliError('NOT_A_FILE', `the ${what} ${path} is a folder, not a file`);
    if (!st.isFile()) throw new CliError('NOT_A_FILE', `the ${what} ${path} is not a regular file (a device, a pipe or a socket): give a file, or - for stdin`);
    if (st.size > limit) throw new CliError('FILE_TOO_LARGE', `the ${what} ${path} is ${MB(st.size)}; the limit is ${MB(limit)}`);
    const buf = Buffer.alloc(st.size);
    let at = 0;
    while (at < st.size) {
      const n = readSync(fd, buf, at, st.size - at, at);
      if (n === 0) break;
      at += n;
    }
    return buf.subarray(0, at);
  } finally {
    closeSync(fd);
  }
}

function readStdin(what, limit) {
  const parts = [];
  let size = 0;
  const chunk = Buffer.alloc(1024 * 1024);
  for (;;) {
    let n;
    try {
      n = readSync(0, chunk, 0, chunk.length, null);
    } catch (e) {
      if (e.code === 'EAGAIN') continue;
      if (e.code === 'EOF') break;
      throw new CliError('FILE_NOT_FOUND', `cannot read the ${what} from stdin: ${e.message}`);
    }
    if (n === 0) break;
    size += n;
    if (size > limit) throw new CliError('FILE_TOO_LARGE', `the ${what} on stdin is over the limit of ${MB(limit)}`);
    parts.push(Buffer.from(chunk.subarray(0, n)));
  }
  return Buffer.concat(parts);
}

/**
 * Text from bytes, as the app reads it (web/src/text.js: byte-order marks, UTF-16).
 * @param {Buffer} buf
 * @param {string} what
 * @param {string} path
 */
export function decodeText(buf, what, path) {
  try {
    return decodeBytes(buf, `the ${what} ${path}`);
  } catch (e) {
    throw new CliError('BAD_TEXT', e.message);
  }
}

/**
 * The photo a recipe names, inside the recipe's folder only: never an absolute path, never
 * out of the folder (`..`, or a link pointing out), never a URL. Anything else needs --image.
 * @param {string} src the recipe's image.src
 * @param {string} recipePath
 */
export function photoBesideRecipe(src, recipePath) {
  const refuse = (why) => new CliError('BAD_IMAGE_SRC', `the recipe's image.src ${JSON.stringify(src.slice(0, 120))} ${why}: the CLI reads only a photo inside the recipe's folder; give the photo with --image`);
  if (/^[a-z][a-z0-9+.-]*:/i.test(src)) throw refuse('is a URL');
  if (isAbsolute(src) || src.includes('\\')) throw refuse('is an absolute path');
  const folder = resolve(dirname(recipePath));
  const p = resolve(folder, src);
  const inside = (f, q) => {
    const r = relative(f, q);
    return r !== '' && !r.startsWith(`..${sep}`) && r !== '..' && !isAbsolute(r);
  };
  if (!inside(folder, p)) throw refuse('points out of the recipe\'s folder');
  try {
    if (!inside(realpathSync(folder), realpathSync(p))) throw refuse('is a link out of the recipe\'s folder');
  } catch (e) {
    if (e instanceof CliError) throw e;
    // Missing: reading it says so.
  }
  return p;
}

/**
 * A message safe to print on a terminal: control characters (CR, escape sequences, …) from
 * a file's keys or values are shown escaped, never acted on. Newlines stay.
 * @param {string} s
 */
export function printable(s) {
  return s.replace(/[\u0000-\u0009\u000b-\u001f\u007f-\u009f\u2028\u2029]/g, (c) => {
    const n = c.charCodeAt(0);
    return n > 0xff ? `\\u${n.toString(16).padStart(4, '0')}` : `\\x${n.toString(16).padStart(2, '0')}`;
  });
}
