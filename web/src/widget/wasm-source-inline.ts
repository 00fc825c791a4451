// Single-file build: the .wasm travels inside the module as base64 and is decoded here
// (no fetch of a data: URL, so a strict connect-src does not get in the way).
import wasmBase64 from '../core/pkg/wasm-inline.js';

export function defaultWasm(): string | ArrayBuffer {
  const bin = atob(wasmBase64);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
  return bytes.buffer;
}
