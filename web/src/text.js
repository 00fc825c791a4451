// Text from the bytes of a recipe or an anchor file, read the same way by the app, the
// widget and the CLI (as browsers read text): a UTF-8 byte-order mark is dropped, a UTF-16
// one (either byte order) decodes the rest as UTF-16; without one, UTF-8. UTF-16 without a
// mark, and bytes that are not text, are refused with the encoding named (BAD_TEXT).

/**
 * @param {Uint8Array} bytes
 * @param {string} what what the text is, for the message ("the recipe x.json")
 * @returns {string}
 */
export function decodeText(bytes, what) {
  if (bytes[0] === 0xef && bytes[1] === 0xbb && bytes[2] === 0xbf) return decode('utf-8', bytes.subarray(3), what);
  if (bytes[0] === 0xff && bytes[1] === 0xfe) return decode('utf-16le', bytes.subarray(2), what);
  if (bytes[0] === 0xfe && bytes[1] === 0xff) return decode('utf-16be', bytes.subarray(2), what);
  return decode('utf-8', bytes, what);
}

/** @param {string} encoding @param {Uint8Array} bytes @param {string} what */
function decode(encoding, bytes, what) {
  // UTF-16 without a mark decodes as "valid" UTF-8 full of NULs, which no JSON holds.
  if (encoding === 'utf-8' && bytes.length > 1 && (bytes[0] === 0 || bytes[1] === 0)) {
    throw textError(`${what} is not valid UTF-8 text (it looks like UTF-16 without a byte-order mark: save it as UTF-8)`);
  }
  try {
    return new TextDecoder(encoding, { fatal: true }).decode(bytes);
  } catch {
    throw textError(`${what} is not valid ${encoding.toUpperCase()} text`);
  }
}

/** Bytes that are not text; `code` as the app's and the CLI's errors have it. */
export class TextError extends Error {
  /** @param {string} message */
  constructor(message) {
    super(message);
    this.code = 'BAD_TEXT';
  }
}

/** @param {string} message */
function textError(message) {
  return new TextError(message);
}
