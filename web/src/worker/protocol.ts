// The one protocol between a page (the app, or the widgets) and the render worker: each
// request type maps to its payload and to what it answers with, so neither side casts.
// Pixels travel as transferred ArrayBuffers. Both the app and the widget speak it the same
// way: a photo, then a recipe (JSON, parsed and set up by the core in the worker), then
// poses to render, by time along the recipe or by explicit anchor positions.

import type { LoadedPhoto } from '../photo/decode.ts';

export type ExportKind = 'gif' | 'mp4' | 'webm' | 'frames' | 'sprite';

export interface ExportJob {
  kind: ExportKind;
  /** The recipe to render, as JSON (in pixels of the working-size photo). */
  recipe: string;
  /** Long side of the output in px (≤ the working size). */
  size: number;
  dither: 'none' | 'ordered';
  /** Base of the output file names. */
  name: string;
  /**
   * One part of a GIF, a zip of frames or sprite sheets made by several workers side by
   * side: part `index` of `of`, a run of the export's frames (the worker cuts them,
   * `partRange`; whole sheets, `spritePartRange`). A GIF's first part holds the header, its
   * last the trailer, and the parts put together in order are the file; each part of a zip
   * is a zip of its run (the last with the manifest), joined by `zip-join.ts` into the file
   * one worker makes; a sprite part is its sheets (the last with the layout). Absent: the
   * whole file.
   */
  part?: { index: number; of: number };
  /** When the export was asked for (ms since 1970): the date of every file in a zip, so a
   * zip's parts agree. Absent: when the worker starts it. */
  made?: number;
}

export interface ExportFile {
  name: string;
  type: string;
  /** The file: bytes (transferred), or a Blob for files made in parts (passed by reference). */
  bytes: ArrayBuffer | Blob;
}

export interface ExportResult {
  files: ExportFile[];
  width: number;
  height: number;
  frames: number;
}

/** What a page needs to play a recipe the worker parsed (a widget's page loads no wasm). */
export interface RecipeSummary {
  width: number;
  height: number;
  name: string | null;
  frameCount: number;
  fps: number;
  loopMode: 'once' | 'loop' | 'ping-pong';
  order: number[];
  times: number[];
  /** Destinations of the last keyframe (the pose an interactive visitor starts from). */
  pose: Float64Array;
  /** The anchors that move in the animation (those a visitor may drag). */
  moving: number[];
  /** How far each of `moving` travels at most in the animation (recipe pixels): which of
   * them a widget shown too small for all its points offers first. */
  travel: number[];
  /** Every anchor's label ("" where it has none): what a widget names its points by. */
  labels: string[];
}

export interface MeshInfo {
  /** Every anchor's source position, pins last. */
  allSources: Float64Array;
  triangles: Uint32Array;
  /** Effective sigma of every anchor (pins last). */
  sigmas: Float64Array;
}

/** A morph recipe's second photo as the worker holds it. */
export interface MorphInfo {
  /** Whether the second photo is there (frames render only then). */
  ready: boolean;
  /** The second photo's anchors in the first photo's frame (after alignment), when ready. */
  secondSources: Float64Array | null;
}

export interface FrameResult {
  width: number;
  height: number;
  pixels: ArrayBuffer;
  foldedTriangles: Uint32Array;
  foldPixels: number;
  condition: number;
  /** Whether the RBF system is past the condition the core warns at. */
  illConditioned: boolean;
  /** A morph: folds in the second photo's warp. */
  secondPhotoFolds: number;
  /** RBF: triangles drawn piecewise where its map folded (their folds repaired, so
   * `foldPixels` may be 0 all the same). */
  piecewiseTriangles: number;
  /** Rendered at half size (a drag preview). */
  preview: boolean;
  /** The engine's time for this frame (ms), without the copy to the page. */
  renderMs?: number;
  /** The rows of `pixels` (a whole frame's buffer) that were drawn (lo..hi), when the
   * answer is a band of the frame; absent: all. */
  rows?: [number, number];
}

/** Photos up to this many pixels (1024²) preview at full size while dragging; a larger one
 * at half size. */
export const FULL_PREVIEW_PIXELS = 1024 * 1024;

/** A pose: a time along the session's recipe (t ∈ [0, 1]), or every anchor's position (and,
 * for a morph recipe, the morph's time `t`; 0 when absent). */
export type Pose = { t: number } | { positions: Float64Array; t?: number };

/**
 * Every request: `req` is its payload (besides `id` and `type`), `res` its answer.
 * Requests that name a `session` act on that session's photo and recipe, so several
 * widgets share one worker (the app uses session 0).
 */
export interface Api {
  init: { req: { wasm: string | ArrayBuffer | WebAssembly.Module }; res: null };
  /** A photo file decoded here (off the page's thread) to at most `workingSize` px on its
   * long side: its RGBA pixels (transferred). Needs no engine. */
  decode: { req: { file: Blob; name: string; workingSize: number }; res: { photo: Omit<LoadedPhoto, 'data'>; pixels: ArrayBuffer } };
  photo: { req: { session: number; width: number; height: number; rgba: ArrayBuffer }; res: null };
  /** The second photo of a morph recipe (null: none). Sent before or after the recipe. */
  photo2: { req: { session: number; photo: { width: number; height: number; rgba: ArrayBuffer } | null }; res: null };
  /** Parse the recipe, scale it to the session's photo and set the warp up from it;
   * `method` overrides the recipe's (the widget's attribute). */
  /** `method` and `filter` override the recipe's (the widget's attributes); null keeps it. */
  recipe: { req: { session: number; recipe: string; method: string | null; filter?: string | null }; res: { summary: RecipeSummary; mesh: MeshInfo; morph: MorphInfo | null } };
  /** `rows`: draw only rows lo..hi (one worker's band of the frame; the answer then holds
   * those rows in place in a whole frame's buffer, the others unset, and says so). A frame
   * that cannot be drawn in bands comes whole. `into`: a frame's buffer the page is done
   * with (transferred), drawn into when it is the frame's size (frame-buffers.ts says why). */
  render: { req: { session: number; pose: Pose; preview: boolean; rows?: [number, number]; into?: ArrayBuffer }; res: FrameResult };
  /** Resolves to null when cancelled. Progress messages arrive meanwhile. */
  export: { req: { session: number; job: ExportJob }; res: ExportResult | null };
  cancel: { req: { target: number }; res: null };
  close: { req: { session: number }; res: null };
  /** How much memory the engine holds (for the benchmark). */
  stats: { req: Record<string, never>; res: { wasmBytes: number } };
  /** Answered at once by an idle worker: the page's heartbeat. */
  ping: { req: Record<string, never>; res: null };
  /** Fault injection for the tests: behave as if the engine had trapped. */
  'inject-crash': { req: Record<string, never>; res: null };
  /** Fault injection for the tests: the worker closes itself without a word. */
  'inject-close': { req: Record<string, never>; res: null };
}

export type Kind = keyof Api;
export type Payload<K extends Kind> = Api[K]['req'];
export type Answer<K extends Kind> = Api[K]['res'];

export type Request<K extends Kind = Kind> = { [P in K]: { id: number; type: P } & Payload<P> }[K];

export interface WireError {
  code: string;
  message: string;
  field?: string;
}

export type Reply<K extends Kind = Kind> =
  | { id: number; ok: true; value: Answer<K> }
  | { id: number; ok: false; error: WireError }
  | { id: number; progress: number };
