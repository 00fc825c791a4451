// One error shape for the whole front end, mirroring wasm-core/src/error.rs: a stable
// `code` (the same codes the core throws), a message in the project's words, and for
// recipes the `field` at fault. The core's own errors arrive as plain `Error`s carrying
// `code`; `codeOf` reads either.

/** Codes the core throws (wasm-core/src/error.rs). */
export type CoreErrorCode =
  | 'BAD_IMAGE' | 'ANCHOR_NOT_FINITE' | 'ANCHOR_OUT_OF_BOUNDS' | 'ANCHORS_TOO_CLOSE' | 'TOO_MANY_ANCHORS'
  | 'TOO_FEW_ANCHORS' | 'ANCHOR_COUNT_MISMATCH' | 'BAD_PARAMETER' | 'SINGULAR_SYSTEM' | 'UNKNOWN_METHOD' | 'BAD_RECIPE' | 'ASPECT_MISMATCH';

/** Codes of the front end: the engine and its worker, photos, the widget, the app. */
export type ErrorCode =
  | CoreErrorCode
  | 'WASM_LOAD_FAILED' | 'ENGINE_CRASHED' | 'ENGINE_RESTARTED' | 'WORKER_FAILED' | 'WORKER_ERROR' | 'NOT_INITIALISED' | 'NO_PHOTO' | 'NO_SECOND_PHOTO' | 'NO_RECIPE'
  | 'VIDEO_UNSUPPORTED'
  | 'EMPTY_FILE' | 'NOT_AN_IMAGE' | 'UNSUPPORTED_FORMAT' | 'IMAGE_TOO_LARGE' | 'DECODE_FAILED'
  | 'BAD_SRC' | 'BAD_METHOD' | 'BAD_FILTER' | 'RECIPE_LOAD_FAILED' | 'IMAGE_LOAD_FAILED' | 'CORS_BLOCKED' | 'CSP_BLOCKED'
  | 'BAD_INPUT' | 'FILE_TOO_LARGE' | 'NO_FACE' | 'EXPRESSION_FAILED' | 'STORAGE_FAILED' | 'SAMPLE_LOAD_FAILED'
  | 'CAMERA_UNSUPPORTED' | 'CAMERA_DENIED' | 'NO_CAMERA' | 'CAMERA_BUSY' | 'CAMERA_FAILED'
  | 'ERROR';

export class FacewarpError extends Error {
  constructor(readonly code: ErrorCode, message: string, readonly field?: string) {
    super(message);
    this.name = 'FacewarpError';
  }
}

/** The code of any error: ours, the core's, or none (`undefined`). */
export function codeOf(e: unknown): ErrorCode | undefined {
  const c = (e as { code?: unknown } | null)?.code;
  return typeof c === 'string' ? (c as ErrorCode) : undefined;
}

/** The message of any thrown value. */
export function messageOf(e: unknown): string {
  return e instanceof Error ? e.message : String(e);
}
